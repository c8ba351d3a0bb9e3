# Ground tools (host only): the `spinhold` command line and what it runs.
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)

# toml++ with the project's hooks (sim/toml/toml.hpp); scenario files and the `spinhold`
# command line (sim/cli/CMakeLists.txt builds the binary).
add_subdirectory(toml)
add_subdirectory(scenario)
add_subdirectory(cli)

# Truth plant: rotational dynamics about G with angular momentum as the state (docs/sdd/plant.md).
add_library(spinhold_plant STATIC plant/plant.cpp)
target_include_directories(spinhold_plant PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(spinhold_plant PUBLIC spinhold_profiles Eigen3::Eigen)
spinhold_warnings(spinhold_plant)
add_subdirectory(simulator)
# Robustness campaigns: `spinhold campaign` (docs/campaign.md, docs/sdd/campaign.md).
add_subdirectory(campaign)

# synth: H∞ loop-shaping synthesis, `spinhold synth` (engineer synth)
add_subdirectory(synth)
target_sources(spinhold_cli PRIVATE cli/cmd_synth.cpp)
target_link_libraries(spinhold_cli PUBLIC spinhold_synth)
