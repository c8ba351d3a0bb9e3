spinhold_gtest(test_fsw_can LABELS unit
  SOURCES test_crc8_e2e.cpp test_signal.cpp test_dictionary.cpp test_dbc_sync.cpp
  LIBS spinhold_fsw_can)
target_compile_definitions(test_fsw_can PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# CAN-01 by a second, independent DBC reader: canmatrix (Debian python3-canmatrix). Host only:
# the dumper runs natively.
if(SPINHOLD_GROUND)
  add_executable(dump_dictionary dump_dictionary.cpp)
  target_link_libraries(dump_dictionary PRIVATE spinhold_fsw_can)
  spinhold_warnings(dump_dictionary)
  find_program(SPINHOLD_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
  add_test(NAME dbc_canmatrix_sync
           COMMAND ${SPINHOLD_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_dbc_canmatrix.py
                   ${PROJECT_SOURCE_DIR}/docs/can/spinhold.dbc $<TARGET_FILE:dump_dictionary>)
  set_tests_properties(dbc_canmatrix_sync PROPERTIES LABELS unit)
endif()
