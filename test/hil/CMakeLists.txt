# HIL tests (label hil): real SocketCAN on vcan0. toolchain/test.sh runs `ctest -L hil` through
# test/hil/vm/run-in-vm.sh, inside a QEMU VM when the host kernel has no CAN (docs/hil.md).
add_subdirectory(can_echo_rtt)

# HIL-09: the scheduling-latency baseline (cyclictest) of this machine or VM, for the real-time
# HIL tests to report beside. Tests needing its figures: FIXTURES_REQUIRED hil_rt_baseline,
# then read ${SPINHOLD_HIL_CYCLICTEST_JSON}.
set(SPINHOLD_HIL_CYCLICTEST_JSON ${CMAKE_CURRENT_BINARY_DIR}/cyclictest.json
    CACHE INTERNAL "cyclictest baseline figures of the hil run")
add_test(NAME hil_cyclictest_baseline
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm/cyclictest-baseline.sh
                 ${SPINHOLD_HIL_CYCLICTEST_JSON} 10)
set_tests_properties(hil_cyclictest_baseline PROPERTIES
  LABELS hil RUN_SERIAL TRUE SKIP_RETURN_CODE 77 FIXTURES_SETUP hil_rt_baseline)
# The same at the flight task's period (100 ms): in this VM a wake-up after a long idle costs
# more than one after 1 ms, so the flight task's cycle-start latency is compared with both.
set(SPINHOLD_HIL_CYCLICTEST_TASK_JSON ${CMAKE_CURRENT_BINARY_DIR}/cyclictest_100ms.json
    CACHE INTERNAL "cyclictest baseline at the flight task's period")
add_test(NAME hil_cyclictest_baseline_task_period
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm/cyclictest-baseline.sh
                 ${SPINHOLD_HIL_CYCLICTEST_TASK_JSON} 20 100000)
set_tests_properties(hil_cyclictest_baseline_task_period PROPERTIES
  LABELS hil RUN_SERIAL TRUE SKIP_RETURN_CODE 77 FIXTURES_SETUP hil_rt_baseline)

# HIL-03, HIL-08: what a command sees inside the VM (skipped outside it).
add_test(NAME hil_vm_guest COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm/test-guest.sh ${CMAKE_BINARY_DIR})
set_tests_properties(hil_vm_guest PROPERTIES LABELS hil SKIP_RETURN_CODE 77)
# HIL-04: the harness's command line and prerequisite failure; boots no VM, so label unit.
add_test(NAME hil_harness_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm/test-harness-cli.sh)
set_tests_properties(hil_harness_cli PROPERTIES LABELS unit)
add_subdirectory(bsp)
add_subdirectory(sim)
add_subdirectory(target)  # HIL-12: label hil-target
