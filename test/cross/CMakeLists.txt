# Host-versus-target agreement of flight computations (docs/sdd/cross.md XC-10).
# The same trace tool is built in every build; a cross build compares its own trace, run under
# qemu-user, with the one printed by the host build's tool.
add_executable(spinhold_fsw_trace fsw_trace.cpp)
target_include_directories(spinhold_fsw_trace PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(spinhold_fsw_trace PRIVATE spinhold_fsw_estimator spinhold_fsw_feedforward
  spinhold_fsw_reference spinhold_fsw_massprops spinhold_fsw_hinf spinhold_profiles)
spinhold_warnings(spinhold_fsw_trace)
if(TARGET spinhold_fsw_task)  # the flight task exists only once fsw/hinf is present
  target_link_libraries(spinhold_fsw_trace PRIVATE spinhold_fsw_task)
  target_compile_definitions(spinhold_fsw_trace PRIVATE SPINHOLD_TRACE_TASK
    SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

if(CMAKE_CROSSCOMPILING)
  set(SPINHOLD_HOST_TRACE_TOOL
      ${PROJECT_SOURCE_DIR}/build/host-release/test/cross/spinhold_fsw_trace
      CACHE FILEPATH "the host build's spinhold_fsw_trace, whose trace the target must match")
  add_test(NAME cross.trace_matches_host
    COMMAND ${CMAKE_COMMAND}
      -DHOST_TOOL=${SPINHOLD_HOST_TRACE_TOOL}
      "-DTARGET_CMD=${CMAKE_CROSSCOMPILING_EMULATOR};$<TARGET_FILE:spinhold_fsw_trace>"
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/host_trace.txt
      -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_trace.cmake)
  set_tests_properties(cross.trace_matches_host PROPERTIES
    LABELS "unit;cross" SKIP_REGULAR_EXPRESSION "SKIPPED: host trace tool")

  add_test(NAME cross.no_host_paths
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
      -DHOST_TRIPLE=${CMAKE_HOST_SYSTEM_PROCESSOR}-linux-gnu
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_host_paths.cmake)
  set_tests_properties(cross.no_host_paths PROPERTIES LABELS "unit;cross")
else()
  # On the host: two runs of the trace print the same bits (deterministic flight computations).
  add_test(NAME trace.deterministic
    COMMAND sh -c
      "\"$1\" > \"$2\" && \"$1\" --compare \"$2\" --rel-tol 0" sh
      $<TARGET_FILE:spinhold_fsw_trace> ${CMAKE_CURRENT_BINARY_DIR}/trace_a.txt)
  set_tests_properties(trace.deterministic PROPERTIES LABELS unit)
endif()

# XC-14: the flight task fed with a recorded lockstep bus log; writes the bus log it would have
# produced (fsw_replay.cpp). A cross build's output must equal the host's log byte for byte.
if(TARGET spinhold_fsw_task)
  add_executable(spinhold_fsw_replay fsw_replay.cpp)
  target_include_directories(spinhold_fsw_replay PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(spinhold_fsw_replay PRIVATE spinhold_fsw_task spinhold_candump)
  spinhold_warnings(spinhold_fsw_replay)
  if(CMAKE_CROSSCOMPILING)
    set(SPINHOLD_HOST_SPINHOLD ${PROJECT_SOURCE_DIR}/build/host-release/sim/spinhold
        CACHE FILEPATH "the host build's spinhold (simulator), whose bus log the target must reproduce")
    add_test(NAME cross.bus_log_matches_host
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/replay_matches_host.sh ${SPINHOLD_HOST_SPINHOLD}
        ${PROJECT_SOURCE_DIR}/sim/scenarios/reference.toml ${PROJECT_SOURCE_DIR}/sim/fsw-config/reference.cfg
        ${CMAKE_CURRENT_BINARY_DIR}/replay ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:spinhold_fsw_replay>)
    set_tests_properties(cross.bus_log_matches_host PROPERTIES
      LABELS "unit;cross" SKIP_RETURN_CODE 77 TIMEOUT 600)
  endif()
endif()
