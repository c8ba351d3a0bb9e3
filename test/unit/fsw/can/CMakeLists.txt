spinhold_gtest(test_fsw_can LABELS unit
  SOURCES test_crc8_e2e.cpp test_signal.cpp test_dictionary.cpp test_candump.cpp test_dbc_sync.cpp
  LIBS spinhold_fsw_can)
target_compile_definitions(test_fsw_can PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
