
  spinhold_gtest(test_sim_simulator LABELS unit
    SOURCES test_rng.cpp test_sensors.cpp test_thrusters.cpp test_record.cpp test_reference.cpp
    LIBS spinhold_simulator)

