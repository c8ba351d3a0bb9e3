// REL-03: the design-file loader of `spinhold synth` (sim/synth/design_file.cpp) on arbitrary
// text, named as if next to the shipped design (its relative paths resolve). Only SynthError
// may come out.
#include "sim/synth/design.hpp"
#include "test/fuzz/fuzz_toml_loaders.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return spinhold::fuzz::load_or_error<spinhold::synth::SynthError>(
      data, size, [](const std::string& t) { (void)spinhold::synth::parse_design_text(t, SPINHOLD_SOURCE_DIR "/sim/design/fuzz.toml"); });
}
