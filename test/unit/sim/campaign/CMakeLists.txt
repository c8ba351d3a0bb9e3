spinhold_gtest(test_sim_campaign LABELS unit SOURCES test_campaign_spec.cpp test_bus_faults.cpp
  test_events.cpp test_campaign_goals.cpp
  LIBS spinhold_campaign)
target_compile_definitions(test_sim_campaign PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
