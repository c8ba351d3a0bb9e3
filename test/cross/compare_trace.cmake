# ctest driver for XC-10 (docs/sdd/cross.md): print the host build's trace, then compare the
# target build's trace (run under the emulator) with it.
#   cmake -DHOST_TOOL=... -DTARGET_CMD="emulator;args;tool" -DOUT=file -P compare_trace.cmake
if(NOT EXISTS "${HOST_TOOL}")
  # Matched by the test's SKIP_REGULAR_EXPRESSION: reported as skipped, with this reason.
  message("SKIPPED: host trace tool ${HOST_TOOL} not built "
    "(cmake --preset host-release && cmake --build --preset host-release --target spinhold_fsw_trace)")
  return()
endif()
execute_process(COMMAND "${HOST_TOOL}" OUTPUT_FILE "${OUT}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "host trace tool ${HOST_TOOL} failed: ${rc}")
endif()
execute_process(COMMAND ${TARGET_CMD} --compare "${OUT}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "target trace differs from the host's (exit ${rc})")
endif()
