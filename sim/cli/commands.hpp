#pragma once
// The subcommands of `spinhold`, each in its own cmd_<name>.cpp, and the shared runner.
// To add one: write register_<name>(CLI::App&) in cmd_<name>.cpp, declare it here, call it
// from main.cpp.
#include <stdexcept>

#include <CLI/CLI.hpp>

namespace spinhold::cli {

/// Bad input on the command line or in a file it names. The runner prints
/// "spinhold <subcommand>: <message>" and exits with status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses the command line and runs the chosen subcommand. Returns the exit status:
/// 0 success (or --help), 2 bad input (message on stderr), 1 anything else.
int run(CLI::App& app, int argc, const char* const* argv);

void register_massprops(CLI::App& app);  // spinhold massprops SCENARIO [--dt S] [--format F]
void register_synth(CLI::App& app);      // spinhold synth DESIGN.toml --out DIR
void register_sim(CLI::App& app);        // spinhold sim SCENARIO [--can IFACE] ... (docs/sim.md)
void register_replay(CLI::App& app);     // spinhold replay LOG [--fsw-config FILE]
void register_campaign(CLI::App& app);   // spinhold campaign FILE [--runs N] ... (docs/campaign.md)

}  // namespace spinhold::cli
