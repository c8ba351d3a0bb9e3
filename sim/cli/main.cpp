// spinhold: the ground command line. Each subcommand lives in its own file and registers
// itself here. Exit status: 0 success, 2 bad input (what, where, why on stderr), 1 other.
#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"spinhold: ground tools for the asteroid spin-hold controller"};
  app.require_subcommand(1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return 0;
}
