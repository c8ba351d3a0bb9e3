spinhold_gtest(test_fsw_calibration LABELS unit SOURCES test_calibration.cpp
  LIBS spinhold_fsw_calibration)
