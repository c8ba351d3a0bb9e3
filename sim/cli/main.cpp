// spinhold: the ground command line. Each subcommand lives in its own file and registers
// itself here with one line. Exit status: 0 success, 2 bad input (what, where, why on
// stderr), 1 other.
#include "sim/cli/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"spinhold: ground tools for the asteroid spin-hold controller"};
  app.set_version_flag("--version", "spinhold " SPINHOLD_VERSION);
  spinhold::cli::register_massprops(app);
  spinhold::cli::register_synth(app);
  spinhold::cli::register_sim(app);
  spinhold::cli::register_replay(app);
  spinhold::cli::register_campaign(app);
  return spinhold::cli::run(app, argc, argv);
}
