spinhold_gtest(test_integration_synth LABELS integration SOURCES test_synth_cli.cpp)
target_compile_definitions(test_integration_synth PRIVATE
  SPINHOLD_BIN="$<TARGET_FILE:spinhold>" SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_integration_synth spinhold)
find_package(nlohmann_json 3.11 REQUIRED)
target_link_libraries(test_integration_synth PRIVATE nlohmann_json::nlohmann_json)
