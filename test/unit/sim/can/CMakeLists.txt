spinhold_gtest(test_sim_can LABELS unit SOURCES test_candump.cpp LIBS spinhold_candump spinhold_fsw_can)
