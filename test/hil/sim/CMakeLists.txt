# SIM-15: the reference scenario closed loop as two processes (spinhold sim + spinhold-fsw)
# over real SocketCAN, lockstep and real time (closed_loop.sh; docs/hil.md).
if(SPINHOLD_GROUND AND TARGET spinhold-fsw)
  set(_sim_hil $<TARGET_FILE:spinhold> $<TARGET_FILE:spinhold-fsw> ${PROJECT_SOURCE_DIR}/sim/scenarios/reference.toml
      ${PROJECT_SOURCE_DIR}/sim/fsw-config/reference.cfg)
  add_test(NAME hil_sim_lockstep_closed_loop
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop.sh lockstep ${_sim_hil}
                   ${CMAKE_CURRENT_BINARY_DIR}/lockstep
                   ${CMAKE_BINARY_DIR}/test/hil/can_echo_rtt/can_echo_rtt_fd_process.json
                   ${CMAKE_BINARY_DIR}/test/hil/can_echo_rtt/can_echo_rtt_fd.json)  # FD, like ours
  set_tests_properties(hil_sim_lockstep_closed_loop PROPERTIES
    LABELS hil RUN_SERIAL TRUE SKIP_RETURN_CODE 77 TIMEOUT 900
    FIXTURES_REQUIRED hil_echo_baseline)
  add_test(NAME hil_sim_realtime_60s
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop.sh realtime ${_sim_hil}
                   ${CMAKE_CURRENT_BINARY_DIR}/realtime ${SPINHOLD_HIL_CYCLICTEST_JSON}
                   ${SPINHOLD_HIL_CYCLICTEST_TASK_JSON})
  set_tests_properties(hil_sim_realtime_60s PROPERTIES
    LABELS hil RUN_SERIAL TRUE SKIP_RETURN_CODE 77 TIMEOUT 300
    FIXTURES_REQUIRED hil_rt_baseline)
  # SIM-17: the same bus faults in process and over CAN (bus_faults.sh).
  add_test(NAME hil_sim_bus_faults_inproc_equals_can
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bus_faults.sh $<TARGET_FILE:spinhold>
                   $<TARGET_FILE:spinhold-fsw> ${PROJECT_SOURCE_DIR}/sim/campaigns/faults.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/bus_faults)
  set_tests_properties(hil_sim_bus_faults_inproc_equals_can PROPERTIES
    LABELS hil RUN_SERIAL TRUE SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()
