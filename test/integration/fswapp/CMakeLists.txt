if(NOT TARGET spinhold-fsw)
  return()
endif()
add_test(NAME fsw_app_command_line
  COMMAND ${CMAKE_COMMAND} -DFSW=$<TARGET_FILE:spinhold-fsw> -DROOT=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.cmake)
set_tests_properties(fsw_app_command_line PROPERTIES LABELS integration)
