# libFuzzer harnesses (docs/reliability.md): clang with -fsanitize=fuzzer,address,undefined, in
# the `fuzz` preset, which builds the project's libraries with -fsanitize=fuzzer-no-link,
# address,undefined so that they are instrumented too. Label fuzz: each harness runs for a
# bounded time from its committed corpus (corpus/<harness>/; new inputs go to the build
# folder), and each corpus file is replayed once on its own.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SPINHOLD_FUZZ needs clang (libFuzzer): use the host-asan preset")
endif()
set(SPINHOLD_FUZZ_SECONDS 30 CACHE STRING "seconds each fuzz harness runs under ctest -L fuzz")

add_custom_target(fuzz_harnesses)
function(spinhold_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  spinhold_warnings(${name})
  add_dependencies(fuzz_harnesses ${name})
  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  file(MAKE_DIRECTORY ${work})
  # -timeout: one input taking longer is a finding (a hang such as B9's standby loop).
  add_test(NAME ${name} COMMAND ${name} -max_total_time=${SPINHOLD_FUZZ_SECONDS} -timeout=10
           -rss_limit_mb=2048 -print_final_stats=1 ${work} ${seeds})
  add_test(NAME ${name}_corpus COMMAND ${name} -runs=0 ${seeds})
  set_tests_properties(${name} ${name}_corpus PROPERTIES LABELS fuzz)
endfunction()

spinhold_fuzzer(fuzz_receive LIBS spinhold_fsw_can)
spinhold_fuzzer(fuzz_task_cycle LIBS spinhold_fsw_task)
spinhold_fuzzer(fuzz_config LIBS spinhold_fsw_task)
spinhold_fuzzer(fuzz_candump LIBS spinhold_candump)
spinhold_fuzzer(fuzz_scenario LIBS spinhold_scenario)
spinhold_fuzzer(fuzz_design LIBS spinhold_synth)
spinhold_fuzzer(fuzz_campaign LIBS spinhold_campaign)
spinhold_fuzzer(fuzz_checkpoint LIBS spinhold_fsw_checkpoint)
