spinhold_gtest(test_fsw_massprops LABELS unit
  SOURCES test_geometry.cpp test_model.cpp test_model_long_double.cpp
  LIBS spinhold_fsw_massprops spinhold_profiles)
