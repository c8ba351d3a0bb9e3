# Benchmarks (Google Benchmark), built with SPINHOLD_BENCH. Run from the host-release build:
#   build/host-release/test/bench/<name> --benchmark_repetitions=5
# Figures go into docs/ with the command that produced them; they are never asserted by tests.
find_package(benchmark REQUIRED)

function(spinhold_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark benchmark::benchmark_main)
  spinhold_warnings(${name})
endfunction()

spinhold_benchmark(bench_massprops SOURCES bench_massprops.cpp LIBS spinhold_profiles)
if(SPINHOLD_GROUND)
  spinhold_benchmark(bench_plant SOURCES bench_plant.cpp LIBS spinhold_plant)
endif()

# The history behind `spinhold massprops` (CLI-20 in docs/sdd/cli.md).
if(SPINHOLD_GROUND)
  spinhold_benchmark(bench_massprops_history SOURCES bench_massprops_history.cpp
                     LIBS spinhold_scenario)
  target_compile_definitions(bench_massprops_history PRIVATE
    SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Frame codec with E2E and candump lines, per frame (docs/sdd/can.md).
spinhold_benchmark(bench_can SOURCES bench_can.cpp LIBS spinhold_fsw_can spinhold_candump)
# One full flight-task cycle (docs/performance.md); the driver is for callgrind.
if(SPINHOLD_GROUND AND TARGET spinhold_fsw_task)
  spinhold_benchmark(bench_cycle SOURCES bench_cycle.cpp LIBS spinhold_fsw_task spinhold_plant)
  target_compile_definitions(bench_cycle PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_executable(bench_cycle_driver bench_cycle.cpp)
  target_include_directories(bench_cycle_driver PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(bench_cycle_driver PRIVATE spinhold_fsw_task spinhold_plant)
  target_compile_definitions(bench_cycle_driver PRIVATE SPINHOLD_CYCLE_DRIVER
    SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  spinhold_warnings(bench_cycle_driver)
endif()

# H∞ loop-shaping synthesis and verification of the reference design (SYN-15, docs/sdd/synth.md).
if(SPINHOLD_GROUND)
  spinhold_benchmark(bench_synth SOURCES bench_synth.cpp LIBS spinhold_synth)
  target_compile_definitions(bench_synth PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
# The in-process closed loop of the reference extraction (docs/performance.md, simulator).
if(SPINHOLD_GROUND AND TARGET spinhold_simulator)
  spinhold_benchmark(bench_sim_inproc SOURCES bench_sim_inproc.cpp LIBS spinhold_simulator)
  target_compile_definitions(bench_sim_inproc PRIVATE SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
