spinhold_gtest(test_integration_massprops LABELS integration
  SOURCES test_reference_spin.cpp
  LIBS spinhold_plant)
