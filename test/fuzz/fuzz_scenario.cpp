// REL-03: the scenario loader (sim/scenario) on arbitrary text, through toml++ with the
// project's hooks (sim/toml/toml.hpp). Only ScenarioError may come out.
#include "sim/scenario/error.hpp"
#include "sim/scenario/scenario.hpp"
#include "test/fuzz/fuzz_toml_loaders.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return spinhold::fuzz::load_or_error<spinhold::scenario::ScenarioError>(
      data, size, [](const std::string& t) { (void)spinhold::scenario::parse_scenario(t, "fuzz.toml"); });
}
