spinhold_gtest(test_sim_simulator LABELS unit
  SOURCES test_rng.cpp test_sensors.cpp test_thrusters.cpp test_record.cpp test_reference.cpp
          test_scenario_keys.cpp test_truth.cpp test_link.cpp
  LIBS spinhold_simulator)
target_compile_definitions(test_sim_simulator PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
