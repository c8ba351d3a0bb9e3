spinhold_gtest(test_fsw_estimator LABELS unit SOURCES test_estimator.cpp test_capture.cpp
  LIBS spinhold_fsw_estimator spinhold_profiles)
