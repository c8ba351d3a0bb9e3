cmake_minimum_required(VERSION 3.25)
project(spinhold VERSION 0.1.0 LANGUAGES CXX)

# spinhold: keeps an asteroid's spin as if a core had never been drilled out of it.
#   fsw/  flight code (pure, fixed-size, no heap after init, no exceptions/RTTI)
#   bsp/  the only door to the operating system (SocketCAN, clocks, real-time setup)
#   sim/  ground tools: the `spinhold` command line, truth plant, scenarios, designs
#   test/ unit, integration, hil, bench (mirrors the tree)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(SPINHOLD_CCACHE ccache)
if(SPINHOLD_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SPINHOLD_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/toolchain/cmake")
include(SpinholdTargets)

# Ground tools need SLICOT, LAPACK, toml++, CLI11 and nlohmann-json, which exist only on the
# host. A cross build (CMAKE_CROSSCOMPILING) builds flight code, board support, the flight task
# and their unit tests, and says so.
if(CMAKE_CROSSCOMPILING)
  set(_ground_default OFF)
else()
  set(_ground_default ON)
endif()
option(SPINHOLD_GROUND "Build the ground tools (sim/, synthesis, simulator)" ${_ground_default})
option(SPINHOLD_TESTS "Build the tests" ON)
option(SPINHOLD_BENCH "Build the benchmarks (Google Benchmark)" ${_ground_default})
option(SPINHOLD_FUZZ "Build the libFuzzer harnesses of test/fuzz (clang; the host-asan preset)" OFF)
option(SPINHOLD_STATIC_FSW "Link the flight task spinhold-fsw statically (no shared libraries)" OFF)
if(NOT SPINHOLD_GROUND)
  message(STATUS "spinhold: ground tools (sim/) not built for this target: flight code only")
endif()
if(CMAKE_CROSSCOMPILING)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " _emu)
  message(STATUS "spinhold: cross build for ${CMAKE_SYSTEM_PROCESSOR} (${CMAKE_CXX_COMPILER}), "
    "tests run under: ${_emu}")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

if(SPINHOLD_TESTS)
  enable_testing()
  include(SpinholdGTest)
endif()

add_subdirectory(fsw)
add_subdirectory(bsp)
# Ground libraries of plain C++ that the flight and HIL tests use in every build (cross too).
add_subdirectory(sim/profiles)
add_subdirectory(sim/can)
if(SPINHOLD_GROUND)
  add_subdirectory(sim)
endif()
if(SPINHOLD_TESTS)
  add_subdirectory(test)
endif()
if(SPINHOLD_FUZZ)
  enable_testing()
  add_subdirectory(test/fuzz)
endif()

# Static flight task (docs/flight-build.md): applied here so the task's own CMakeLists stays plain.
if(SPINHOLD_STATIC_FSW)
  if(NOT TARGET spinhold-fsw)
    message(FATAL_ERROR "SPINHOLD_STATIC_FSW=ON but this tree has no spinhold-fsw target yet")
  endif()
  target_link_options(spinhold-fsw PRIVATE -static)
endif()
