#pragma once
// A campaign file (TOML, schema in docs/campaign.md; requirements CMP-xx in
// docs/sdd/campaign.md): a base scenario and FSW configuration, a seed, a run count, and the
// dispersions drawn for each run.
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/toml/toml.hpp"

namespace spinhold::campaign {

enum class DistKind { kFixed, kUniform, kNormal, kLogUniform, kUniformInt };

/// One axis's distribution. fixed: a; uniform, log-uniform, uniform-int: [a, b] (int:
/// inclusive whole numbers); normal: mean a, standard deviation b, truncated to [lo, hi].
struct Distribution {
  DistKind kind{DistKind::kFixed};
  double a{0.0}, b{0.0};
  double lo{-std::numeric_limits<double>::infinity()};
  double hi{std::numeric_limits<double>::infinity()};
};

/// How a draw changes the base value: replaces it, multiplies it, or is added to it.
enum class Apply { kSet, kScale, kOffset };

/// Which file a dispersion changes.
enum class Target { kScenario, kFsw };

/// The shape of the value a dispersion changes. A vector takes one draw per axis; a matrix
/// (a lander's inertia) one draw for all its elements (scale: the tensor stays positive).
enum class Shape { kScalar, kVector, kMatrix };

struct Dispersion {
  std::string name;  ///< column name (default: the path)
  Target target{Target::kScenario};
  /// Scenario: the key's path as in scenario errors, "body.box[0].density_kgpm3".
  /// FSW: the configuration key, "body.box.0.density_kgpm3".
  std::string path;
  Apply apply{Apply::kSet};
  Shape shape{Shape::kScalar};
  std::array<Distribution, 3> axis{};  ///< [0] only unless a vector
  int line{0};                         ///< where it is in the campaign file
};

/// Monte Carlo: runs over the dispersions. Fault matrix: one run per named case, each the base
/// scenario with the case's patch (one fault at a time, e.g. a [bus] window), no draws.
enum class Kind { kMonteCarlo, kFaultMatrix };

/// What a fault-matrix case must show (CMP-18, sim/campaign/acceptance.hpp): detected within
/// the budget, tolerated within the peak error, or either.
enum class Expect { kEither, kDetect, kTolerate };

struct FaultCase {
  std::string name;
  toml::table scenario_patch;  ///< merged into the base scenario ([case.scenario])
  Expect expect{Expect::kEither};
  /// False for a fault that stands until a ground reset by design (an actuator fault): its
  /// recovery is not judged.
  bool recovers{true};
  /// The detection budget [cycles] (`detect_within_cycles`, default 3): a case whose fault
  /// cannot be seen within 3 cycles at the gyro's noise and the FDI's allowance states the
  /// detection time derived in docs/sdd/modes.md (MOD-34).
  int detect_within_cycles{3};
};

/// Monte Carlo goals ([goals], CMP-25; checked in sim/campaign/goals.hpp). Each is optional; a
/// campaign without [goals] has none and always meets them.
struct Goals {
  std::optional<double> peak_error_rel_p99;  ///< p99 of peak |w - w_ref| / |w0| at most this
  std::optional<double> peak_error_rel_max;  ///< every run's peak error at most this
  std::optional<double> impulse_ratio_p99;   ///< p99 of the impulse ratio at most this
  std::optional<double> safe_s_max;          ///< every run's time in SAFE at most this [s]
  std::optional<double> stable_fraction;     ///< at least this fraction of the runs stable
  bool any() const {
    return peak_error_rel_p99 || peak_error_rel_max || impulse_ratio_p99 || safe_s_max ||
           stable_fraction;
  }
};
struct Campaign {
  std::string file;  ///< where it was read from
  std::string name;
  Kind kind{Kind::kMonteCarlo};
  std::uint64_t seed{1};
  int runs{1};                  ///< the run count
  std::string scenario_file;    ///< resolved against the campaign file's folder
  std::string fsw_config_file;  ///< idem; empty: the scenario's [sim].fsw_config
  double duration_s{0.0};       ///< > 0: overrides the scenario's [run].duration_s
  bool open_loop{false};
  double stable_peak_rel{0.1};  ///< a run is stable when its peak error stays below this
  /// The base scenario (after [patch.scenario]) as a TOML tree, and the base FSW
  /// configuration (after [patch.fsw]) as its lines: key, value text.
  toml::table base_scenario;
  std::vector<std::pair<std::string, std::string>> base_fsw;
  std::vector<Dispersion> dispersions;
  std::vector<FaultCase> cases;  ///< fault matrix: runs = cases.size()
  Goals goals;                   ///< Monte Carlo: [goals]
};

/// Deep merge of TOML tables: tables merge key by key, anything else (arrays too) replaces.
void merge_tables(toml::table& into, const toml::table& patch);

/// Reads and checks a campaign file, and the base scenario and FSW configuration it names.
/// Throws scenario::ScenarioError listing every problem as file:line:column: key: why (the
/// command line exits 2 on it).
Campaign load_campaign(const std::string& path);
/// As load_campaign, from text; `source_name` names the text and is the folder relative paths
/// are read from.
Campaign parse_campaign(std::string_view toml_text, const std::string& source_name);

/// The FSW configuration's `key = value` lines without comments (fsw/task/config_parser.hpp's
/// format). Throws scenario::ScenarioError for a line without '='.
std::vector<std::pair<std::string, std::string>> read_fsw_lines(std::string_view text,
                                                                const std::string& file);
/// Appends `word` to `line`, a space between (the configuration's vectors).
inline void append_word(std::string& line, const std::string& word) {
  if (!line.empty()) line += ' ';
  line += word;
}

/// The lines back as a configuration file.
std::string format_fsw_lines(const std::vector<std::pair<std::string, std::string>>& lines);

}  // namespace spinhold::campaign
