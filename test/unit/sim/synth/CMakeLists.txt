spinhold_gtest(test_sim_synth LABELS unit
  SOURCES test_anchors.cpp test_design.cpp test_runtime_vs_ground.cpp test_report.cpp
  LIBS spinhold_synth spinhold_fsw_hinf)
target_compile_definitions(test_sim_synth PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
