spinhold_gtest(test_sim_plant LABELS unit SOURCES test_plant.cpp LIBS spinhold_plant)
