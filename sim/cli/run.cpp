#include <exception>
#include <iostream>
#include <string>

#include "sim/cli/commands.hpp"
#include "sim/scenario/error.hpp"

namespace spinhold::cli {

namespace {
std::string chosen(const CLI::App& app) {
  const auto subs = app.get_subcommands();
  return subs.empty() ? std::string("spinhold") : "spinhold " + subs.front()->get_name();
}
}  // namespace

int run(CLI::App& app, int argc, const char* const* argv) {
  app.require_subcommand(1);
  // CLI11 would only say "A subcommand is required" for a misspelt one.
  if (argc >= 2 && argv[1][0] != '-') {
    const auto all = app.get_subcommands([](CLI::App*) { return true; });
    std::string names;
    bool known = false;
    for (const CLI::App* sub : all) {
      known = known || sub->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "spinhold: unknown subcommand '" << argv[1] << "' (expected one of: " << names
                << ")\nRun with --help for more information.\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {  // a subcommand's own result, e.g. replay: a difference
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints help, or the error with a usage hint
    return rc == 0 ? 0 : 2;
  } catch (const scenario::ScenarioError& e) {
    std::cerr << e.what() << '\n';
    return 2;
  } catch (const InputError& e) {
    std::cerr << chosen(app) << ": " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << chosen(app) << ": internal error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}

}  // namespace spinhold::cli
