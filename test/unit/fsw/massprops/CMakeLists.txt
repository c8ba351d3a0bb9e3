spinhold_gtest(test_fsw_massprops LABELS unit
  SOURCES test_geometry.cpp test_model.cpp test_model_bits.cpp
  LIBS spinhold_fsw_massprops spinhold_profiles)
