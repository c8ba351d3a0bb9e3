spinhold_gtest(test_fsw_checkpoint LABELS unit SOURCES test_checkpoint.cpp
  LIBS spinhold_fsw_checkpoint)
