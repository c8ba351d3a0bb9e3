spinhold_gtest(test_fsw_modes LABELS unit SOURCES test_actuator.cpp test_faults.cpp test_freshness.cpp test_modes.cpp LIBS spinhold_fsw_modes)
