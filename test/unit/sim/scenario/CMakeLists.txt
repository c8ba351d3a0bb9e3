spinhold_gtest(test_sim_scenario LABELS unit
  SOURCES test_parse.cpp test_shipped.cpp test_history.cpp test_mutations.cpp
  LIBS spinhold_scenario)
target_compile_definitions(test_sim_scenario PRIVATE
  SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
