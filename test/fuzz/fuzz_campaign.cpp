// REL-03: the campaign-file loader of `spinhold campaign` (sim/campaign/spec.cpp) on arbitrary
// text; its scenario and FSW configuration default to the shipped ones next to the source
// name. Only ScenarioError may come out.
#include "sim/campaign/spec.hpp"
#include "sim/scenario/error.hpp"
#include "test/fuzz/fuzz_toml_loaders.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return spinhold::fuzz::load_or_error<spinhold::scenario::ScenarioError>(
      data, size, [](const std::string& t) {
        (void)spinhold::campaign::parse_campaign(t, SPINHOLD_SOURCE_DIR "/sim/campaigns/fuzz.toml");
      });
}
