spinhold_gtest(test_sim_profiles LABELS unit SOURCES test_profiles.cpp LIBS spinhold_profiles)
