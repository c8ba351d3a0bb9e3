spinhold_gtest(test_integration_massprops LABELS integration
  SOURCES test_voxel_validation.cpp test_transit.cpp test_reference_spin.cpp
  LIBS spinhold_plant)
