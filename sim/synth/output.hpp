#pragma once
// What `spinhold synth` writes: the flight header (deterministic, %.17g) and the report.
#include <string>

#include <nlohmann/json.hpp>

#include "sim/synth/design.hpp"
#include "sim/synth/parallel.hpp"
#include "sim/synth/plotter.hpp"

namespace spinhold::synth {

/// File name of the generated header for a design: "<name>_controller.hpp".
std::string header_file_name(const SynthResult& r);
/// The generated C++ header text. Byte-for-byte a function of the design (SYN-10).
std::string generate_header(const SynthResult& r);

/// Margins of one loop broken at the plant input or output.
struct LoopMargins {
  /// Loop gain factors k (in dB, signed) at which k·L first reaches −1 below and above k = 1:
  /// lower ≤ 0 (a reduction, −∞ if none: e.g. open-loop stable), upper ≥ 0 (+∞ if none).
  /// An open-loop-unstable loop is stable only between the two.
  double gain_margin_lower_db{0.0};
  double gain_margin_upper_db{0.0};
  double phase_margin_deg{0.0};
  double crossover_radps{0.0};
  double disk_alpha{0.0};          ///< symmetric (σ = 0) disk margin α
  double disk_gain_margin_db{0.0};
  double disk_phase_margin_deg{0.0};
};
struct MarginReport {
  LoopMargins input[3], output[3];   ///< loop-at-a-time (other loops closed)
  double multiloop_disk_alpha_input{0.0};   ///< 1/‖S − T‖∞·2, σ-based (conservative)
  double multiloop_disk_alpha_output{0.0};
};
/// Margins of the physical loop (plant G with controller K, positive feedback u = K y), both
/// 3 × 3. Evaluated on `threads` threads; the result does not depend on their number.
MarginReport margins(const StateSpace& g, const StateSpace& k, unsigned threads = default_threads());

/// JSON report (machines).
nlohmann::json report_json(const SynthResult& r);
/// The plots' file format. SVG (the default): vector curves of a few hundred points, exact at
/// any zoom and about a sixth of PNG's cost to draw (PNG's deflate is most of gnuplot's time);
/// PNG through cairo for viewers without SVG.
enum class PlotFormat { kSvg, kPng };
/// "svg" or "png": the file extension and the --plot-format value.
const char* extension(PlotFormat format);

/// Starts the run's gnuplot process with the settings of the synthesis plots; call it before
/// synthesize() so that gnuplot's start-up overlaps the synthesis.
Plotter start_plots(PlotFormat format = PlotFormat::kSvg);
/// Writes <dir>/report.json, <dir>/report.md, the plots sv_*.<extension(format)> (through
/// `plotter`, started with the same format, fed first so that gnuplot draws while the report is
/// computed) and the header; waits for gnuplot. Throws on I/O error or when gnuplot fails.
void write_outputs(const SynthResult& r, const std::string& dir, Plotter& plotter,
                   PlotFormat format = PlotFormat::kSvg);
/// The same with a gnuplot process of its own.
void write_outputs(const SynthResult& r, const std::string& dir, PlotFormat format = PlotFormat::kSvg);

}  // namespace spinhold::synth
