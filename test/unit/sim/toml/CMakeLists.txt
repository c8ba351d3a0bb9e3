spinhold_gtest(test_sim_toml LABELS unit SOURCES test_toml_inputs.cpp
  LIBS spinhold_scenario spinhold_campaign spinhold_synth)
target_compile_definitions(test_sim_toml PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
