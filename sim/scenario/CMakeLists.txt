# Scenario files (TOML, schema in docs/scenario.md): parsing, validation, and the
# mass-property history of a scenario.
add_library(spinhold_scenario STATIC reader.cpp scenario.cpp validate.cpp history.cpp sim_sections.cpp events.cpp)
target_include_directories(spinhold_scenario PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(spinhold_scenario PUBLIC spinhold_profiles spinhold_toml)
spinhold_warnings(spinhold_scenario)
