# The `spinhold` binary on good and bad files and arguments (docs/sdd/cli.md).
spinhold_gtest(test_integration_cli LABELS integration
  SOURCES test_cli.cpp test_massprops_output.cpp test_cli_surface.cpp test_cli_hardening.cpp
  LIBS spinhold_cli)
target_compile_definitions(test_integration_cli PRIVATE
  SPINHOLD_BIN="$<TARGET_FILE:spinhold>"
  SPINHOLD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SPINHOLD_VERSION="${PROJECT_VERSION}")
add_dependencies(test_integration_cli spinhold)
