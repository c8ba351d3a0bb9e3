if(NOT TARGET spinhold-fsw)
  return()
endif()
# In a cross build the binary runs under the emulator (CMAKE_CROSSCOMPILING_EMULATOR).
set(_fsw $<TARGET_FILE:spinhold-fsw>)
if(CMAKE_CROSSCOMPILING_EMULATOR)
  set(_fsw "${CMAKE_CROSSCOMPILING_EMULATOR};${_fsw}")
endif()
add_test(NAME fsw_app_command_line
  COMMAND ${CMAKE_COMMAND} "-DFSW=${_fsw}" -DROOT=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.cmake)
set_tests_properties(fsw_app_command_line PROPERTIES LABELS integration)
