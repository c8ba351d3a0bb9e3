// spinhold synth DESIGN.toml --out DIR
// Glover–McFarlane H∞ loop-shaping synthesis (docs/sdd/synth.md): report and flight header.
// Bad input or an infeasible design is an InputError (exit status 2, message naming the
// problem); the header is written only after every check of the design has passed.
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include "sim/cli/commands.hpp"
#include "sim/synth/design.hpp"
#include "sim/synth/output.hpp"

namespace spinhold::cli {

void register_synth(CLI::App& app) {
  auto design = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand(
      "synth", "Glover-McFarlane H-infinity loop-shaping design: report and flight header");
  sub->add_option("design", *design, "design file (TOML, docs/sdd/synth.md)")->required();
  sub->add_option("--out", *out, "output directory (report.json, report.md, plots, header)")
      ->required();
  auto format = std::make_shared<synth::PlotFormat>(synth::PlotFormat::kSvg);
  sub->add_option("--plot-format", *format, "file format of the five singular-value plots: svg or png")
      ->transform(CLI::CheckedTransformer(std::map<std::string, synth::PlotFormat>{{"svg", synth::PlotFormat::kSvg},
                                                                                    {"png", synth::PlotFormat::kPng}}))
      ->default_str("svg");
  sub->callback([design, out, format]() {
    synth::Plotter plots = synth::start_plots(*format);  // gnuplot starts up while the design runs
    synth::SynthResult r;
    try {
      r = synth::synthesize(synth::parse_design_file(*design));
    } catch (const synth::SynthError& e) {
      throw InputError(e.what());
    }
    synth::write_outputs(r, *out, plots, *format);
    std::cout << "synth: " << r.spec.name << ": discrete gamma_min = " << r.disc.gamma_min
              << ", epsilon_max = " << r.disc.eps_max << ", ||N||inf = " << r.disc.n_norm.norm
              << "; wrote " << *out << "\n";
  });
}

}  // namespace spinhold::cli
