# The `spinhold` command line. main.cpp is a registry: each subcommand lives in its own
# cmd_<name>.cpp in this library and is registered in main.cpp with one line.
add_library(spinhold_cli STATIC run.cpp cmd_massprops.cpp massprops_output.cpp)
target_include_directories(spinhold_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(spinhold_cli PUBLIC CLI11::CLI11 nlohmann_json::nlohmann_json
                      spinhold_scenario)
spinhold_warnings(spinhold_cli)
target_sources(spinhold_cli PRIVATE cmd_sim.cpp cmd_replay.cpp)  # sim, replay (docs/sim.md)
target_link_libraries(spinhold_cli PUBLIC spinhold_simulator)
# replay's last-resort default configuration (docs/sim.md)
set_source_files_properties(cmd_replay.cpp PROPERTIES
  COMPILE_DEFINITIONS SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(spinhold main.cpp)
target_compile_definitions(spinhold PRIVATE SPINHOLD_VERSION="${PROJECT_VERSION}")
target_link_libraries(spinhold PRIVATE spinhold_cli)
# Keep the binary at build/<preset>/sim/spinhold, where the scripts and docs expect it.
set_target_properties(spinhold PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/sim)
spinhold_warnings(spinhold)
