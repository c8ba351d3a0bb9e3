# Campaign engine: runs in process, determinism, open loop; the command line end to end
# (smoke campaign, job/shard/MPI byte comparison, bad files).
spinhold_gtest(test_campaign_runs LABELS integration campaign SOURCES test_campaign_runs.cpp
  LIBS spinhold_campaign)
target_compile_definitions(test_campaign_runs PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_test(NAME campaign_cli
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/campaign_cli.sh $<TARGET_FILE:spinhold>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-out)
set_tests_properties(campaign_cli PROPERTIES LABELS "integration;campaign" TIMEOUT 240)
add_test(NAME campaign_slurm_array
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array.sh $<TARGET_FILE:spinhold>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/slurm)
set_tests_properties(campaign_slurm_array PROPERTIES LABELS "integration;campaign" TIMEOUT 180
  SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
# The fault matrix as acceptance (CMP-18..CMP-20): every case of sim/campaigns/faults.toml meets
# its criteria (exit 0); and the verdicts and exit codes on a small matrix.
add_test(NAME campaign_fault_matrix
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fault_matrix.sh $<TARGET_FILE:spinhold>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fault-matrix)
set_tests_properties(campaign_fault_matrix PROPERTIES LABELS "integration;campaign" TIMEOUT 120)
add_test(NAME campaign_fault_verdicts
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fault_matrix.sh $<TARGET_FILE:spinhold>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fault-verdicts verdicts)
set_tests_properties(campaign_fault_verdicts PROPERTIES LABELS "integration;campaign" TIMEOUT 120)
