#include "fsw/task/config_parser.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace spinhold::task {
namespace {

enum class Kind : std::uint8_t { kReal, kInt, kBool, kVec3, kMat3 };

struct Entry {
  const char* key;
  Kind kind;
  void* target;
  bool required;
};

constexpr int kMaxEntries = 96;
constexpr int kBoxFields = 3;

struct Table {
  Entry entries[kMaxEntries]{};
  int line_of[kMaxEntries]{};  // 0: not seen
  int count{0};
  void add(const char* key, Kind kind, void* target, bool required) {
    if (count < kMaxEntries) entries[count++] = Entry{key, kind, target, required};
  }
};

struct Text {
  const char* p;
  std::size_t n;
};

void copy_bounded(char* dst, std::size_t cap, const char* src, std::size_t n) {
  const std::size_t k = n < cap - 1 ? n : cap - 1;
  std::memcpy(dst, src, k);
  dst[k] = '\0';
}

bool fail(ConfigError& err, int line, Text key, const char* reason) {
  err.line = line;
  copy_bounded(err.key, sizeof err.key, key.p, key.n);
  copy_bounded(err.reason, sizeof err.reason, reason, std::strlen(reason));
  return false;
}

bool fail_key(ConfigError& err, int line, const char* key, const char* reason) {
  return fail(err, line, Text{key, std::strlen(key)}, reason);
}

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

Text trim(Text t) {
  std::size_t b = 0, e = t.n;
  while (b < e && blank(t.p[b])) ++b;
  while (e > b && blank(t.p[e - 1])) --e;
  return Text{t.p + b, e - b};
}

bool equals(Text t, const char* s) {
  const std::size_t n = std::strlen(s);
  return n == t.n && std::memcmp(t.p, s, n) == 0;
}

// Splits `value` into at most `max` blank-separated tokens; returns how many there were
// (max + 1 if there were more).
int tokens(Text value, Text* out, int max) {
  int count = 0;
  std::size_t i = 0;
  while (i < value.n) {
    while (i < value.n && blank(value.p[i])) ++i;
    if (i >= value.n) break;
    const std::size_t start = i;
    while (i < value.n && !blank(value.p[i])) ++i;
    if (count == max) return max + 1;
    out[count++] = Text{value.p + start, i - start};
  }
  return count;
}

bool parse_real(Text t, double& v) {
  const char* end = t.p + t.n;
  const char* b = t.p;
  if (b < end && *b == '+') ++b;  // from_chars does not accept a leading '+'
  const auto r = std::from_chars(b, end, v, std::chars_format::general);
  return r.ec == std::errc{} && r.ptr == end && std::isfinite(v);
}

bool parse_int(Text t, int& v) {
  const char* end = t.p + t.n;
  const auto r = std::from_chars(t.p, end, v);
  return r.ec == std::errc{} && r.ptr == end;
}

bool parse_value(Kind kind, void* target, Text value, const char*& why) {
  Text tok[10];
  const int want = kind == Kind::kVec3 ? 3 : kind == Kind::kMat3 ? 9 : 1;
  const int got = tokens(value, tok, 9);
  if (got != want) {
    why = want == 1   ? "expected exactly one number"
          : want == 3 ? "expected exactly 3 numbers (x y z)"
                      : "expected exactly 9 numbers (3x3 matrix, row-major)";
    return false;
  }
  if (kind == Kind::kInt || kind == Kind::kBool) {
    int v = 0;
    if (!parse_int(tok[0], v)) {
      why = "not an integer";
      return false;
    }
    if (kind == Kind::kBool) {
      if (v != 0 && v != 1) {
        why = "must be 0 (off) or 1 (on)";
        return false;
      }
      *static_cast<bool*>(target) = v == 1;
      return true;
    }
    *static_cast<int*>(target) = v;
    return true;
  }
  double v[9] = {};
  for (int i = 0; i < want; ++i) {
    if (!parse_real(tok[i], v[i])) {
      why = "not a finite decimal number";
      return false;
    }
  }
  if (kind == Kind::kReal) {
    *static_cast<double*>(target) = v[0];
  } else if (kind == Kind::kVec3) {
    *static_cast<Vec3*>(target) = Vec3{v[0], v[1], v[2]};
  } else {
    Mat3& m = *static_cast<Mat3*>(target);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m(r, c) = v[3 * r + c];
  }
  return true;
}

void build_table(Table& t, FswConfig& c) {
  t.add("sample_time_s", Kind::kReal, &c.sample_time_s, false);
  t.add("limits.torque_limit_Nm", Kind::kVec3, &c.limits.torque_limit_Nm, false);
  t.add("limits.rate_max_radps", Kind::kReal, &c.limits.rate_max_radps, false);
  t.add("limits.core_rate_max_mps", Kind::kReal, &c.limits.core_rate_max_mps, false);
  t.add("limits.core_position_margin_m", Kind::kReal, &c.limits.core_position_margin_m, false);
  t.add("limits.mass_margin_fraction", Kind::kReal, &c.limits.mass_margin_fraction, false);
  t.add("limits.extraction_start_m", Kind::kReal, &c.limits.extraction_start_m, false);
  t.add("faults.rate_stale_cycles", Kind::kInt, &c.faults.rate_stale_cycles, false);
  t.add("faults.drill_stale_cycles", Kind::kInt, &c.faults.drill_stale_cycles, false);
  t.add("faults.overrun_cycles_to_safe", Kind::kInt, &c.faults.overrun_cycles_to_safe, false);
  t.add("faults.rate_max_age_s", Kind::kReal, &c.faults.rate_max_age_s, false);
  t.add("faults.drill_max_age_s", Kind::kReal, &c.faults.drill_max_age_s, false);
  t.add("modes.recovery_cycles", Kind::kInt, &c.modes.recovery_cycles, false);
  t.add("actuator.gyro_noise_radps", Kind::kReal, &c.actuator.gyro_noise_radps, false);
  t.add("actuator.filter_cycles", Kind::kInt, &c.actuator.filter_cycles, false);
  t.add("actuator.threshold_sigmas", Kind::kReal, &c.actuator.threshold_sigmas, false);
  t.add("actuator.gain_tolerance", Kind::kReal, &c.actuator.gain_tolerance, false);
  t.add("actuator.floor_Nm", Kind::kReal, &c.actuator.floor_Nm, false);
  t.add("actuator.usable_gain_min", Kind::kReal, &c.actuator.usable_gain_min, false);
  t.add("actuator.settle_cycles", Kind::kInt, &c.actuator.settle_cycles, false);
  estimator::Config& e = c.estimator;
  t.add("estimator.density_common_sigma", Kind::kReal, &e.density_common_sigma, false);
  t.add("estimator.density_zone_sigma", Kind::kReal, &e.density_zone_sigma, false);
  t.add("estimator.load_cell_sigma_kg", Kind::kReal, &e.load_cell_sigma_kg, false);
  t.add("estimator.model_sigma_fraction", Kind::kReal, &e.model_sigma_fraction, false);
  t.add("estimator.consistency_sigmas", Kind::kReal, &e.consistency_sigmas, false);
  t.add("estimator.stored_fraction0", Kind::kReal, &e.stored_fraction0, false);
  t.add("estimator.accel_baseline_cycles", Kind::kInt, &e.accel_baseline_cycles, false);
  t.add("estimator.split_baseline_cycles", Kind::kInt, &e.split_baseline_cycles, false);
  t.add("estimator.capture_gain", Kind::kReal, &e.capture_gain, false);
  t.add("estimator.capture_cycles", Kind::kInt, &e.capture_cycles, false);
  t.add("estimator.gyro_bias_radps", Kind::kVec3, &e.gyro_bias_radps, false);
  t.add("estimator.spin_test_sigmas", Kind::kReal, &e.spin_test_sigmas, false);
  t.add("estimator.gyro_bias_walk_radps_per_sqrts", Kind::kReal,
        &e.gyro_bias_walk_radps_per_sqrts, false);
  calibration::Config& k = c.calibration;
  t.add("calibration.enabled", Kind::kBool, &k.enabled, false);
  t.add("calibration.torque_Nm", Kind::kReal, &k.torque_Nm, false);
  t.add("calibration.excursion_fraction", Kind::kReal, &k.excursion_fraction, false);
  t.add("calibration.quiet_s", Kind::kReal, &k.quiet_s, false);
  t.add("calibration.settle_s", Kind::kReal, &k.settle_s, false);
  t.add("calibration.residual_sigmas", Kind::kReal, &k.residual_sigmas, false);
  t.add("calibration.bias_prior_sigma_radps", Kind::kReal, &k.bias_prior_sigma_radps, false);
  t.add("calibration.thruster_scale_sigma", Kind::kReal, &k.thruster_scale_sigma, false);
  t.add("calibration.thruster_misalignment_sigma_rad", Kind::kReal,
        &k.thruster_misalignment_sigma_rad, false);
  feedforward::AnticipationConfig& n = c.anticipation;
  t.add("anticipation.torque_fraction", Kind::kReal, &n.torque_fraction, false);
  t.add("anticipation.min_ramp_s", Kind::kReal, &n.min_ramp_s, false);
  t.add("anticipation.jump_window_s", Kind::kReal, &n.jump_window_s, false);
  massprops::Config& p = c.prior;
  t.add("lander.mass_kg", Kind::kReal, &p.lander.mass_kg, true);
  t.add("lander.center_m", Kind::kVec3, &p.lander.center_m, true);
  t.add("lander.inertia_kgm2", Kind::kMat3, &p.lander.inertia_about_center_kgm2, true);
  t.add("drill.radius_m", Kind::kReal, &p.drill.radius_m, true);
  t.add("drill.bottom_z_m", Kind::kReal, &p.drill.bottom_z_m, true);
  t.add("transfer.store_m", Kind::kVec3, &p.transfer.store_m, true);
  t.add("transfer.discard_m", Kind::kVec3, &p.transfer.discard_m, true);
  t.add("transfer.transit_time_s", Kind::kReal, &p.transfer.transit_time_s, true);
}

// "body.box.<i>.<field>": returns the box index and field (0 min_m, 1 max_m, 2 density), or
// false if the key does not have that shape.
bool box_key(Text key, int& index, int& field, bool& bad_index) {
  static const char kPrefix[] = "body.box.";
  const std::size_t np = sizeof kPrefix - 1;
  bad_index = false;
  if (key.n <= np || std::memcmp(key.p, kPrefix, np) != 0) return false;
  std::size_t i = np;
  const std::size_t digits_start = i;
  while (i < key.n && key.p[i] >= '0' && key.p[i] <= '9') ++i;
  if (i == digits_start || i - digits_start > 2 || i >= key.n || key.p[i] != '.') return false;
  index = 0;
  for (std::size_t d = digits_start; d < i; ++d) index = 10 * index + (key.p[d] - '0');
  const Text field_name{key.p + i + 1, key.n - i - 1};
  if (equals(field_name, "min_m")) field = 0;
  else if (equals(field_name, "max_m")) field = 1;
  else if (equals(field_name, "density_kgpm3")) field = 2;
  else return false;
  if (index >= massprops::kMaxBoxes) bad_index = true;
  return true;
}

// Writes "body.box.<index>.<field>" into k (index < 100).
void box_key_name(char* k, std::size_t cap, int index, const char* field) {
  char buf[40] = "body.box.";
  std::size_t n = 9;
  if (index >= 10) buf[n++] = static_cast<char>('0' + index / 10);
  buf[n++] = static_cast<char>('0' + index % 10);
  buf[n++] = '.';
  const std::size_t f = std::strlen(field);
  copy_bounded(buf + n, sizeof buf - n, field, f);
  copy_bounded(k, cap, buf, std::strlen(buf));
}

bool check_range(ConfigError& err, const Table& t, const char* key, bool ok, const char* why) {
  if (ok) return true;
  int line = 0;
  for (int i = 0; i < t.count; ++i)
    if (std::strcmp(t.entries[i].key, key) == 0) line = t.line_of[i];
  return fail_key(err, line, key, why);
}

bool validate(const FswConfig& c, const Table& t, ConfigError& err) {
  const auto& l = c.limits;
  const auto& e = c.estimator;
  const auto& k = c.calibration;
  const auto& a = c.actuator;
  const auto& n = c.anticipation;
  const bool torque_ok = l.torque_limit_Nm.minCoeff() > 0.0 && l.torque_limit_Nm.maxCoeff() <= 1e4;
  const double transit_cycles = c.prior.transfer.transit_time_s / c.sample_time_s;
  return check_range(err, t, "sample_time_s", c.sample_time_s > 0.0 && c.sample_time_s <= 10.0,
                     "must be in (0, 10] s") &&
         check_range(err, t, "limits.torque_limit_Nm", torque_ok,
                     "each axis must be in (0, 1e4] N m (the torque frame's range)") &&
         check_range(err, t, "limits.rate_max_radps", l.rate_max_radps > 0.0 && l.rate_max_radps <= 1.0,
                     "must be in (0, 1] rad/s") &&
         check_range(err, t, "limits.core_rate_max_mps", l.core_rate_max_mps > 0.0,
                     "must be > 0") &&
         check_range(err, t, "limits.core_position_margin_m", l.core_position_margin_m >= 0.0,
                     "must be >= 0") &&
         check_range(err, t, "limits.mass_margin_fraction", l.mass_margin_fraction >= 0.0,
                     "must be >= 0") &&
         check_range(err, t, "limits.extraction_start_m", l.extraction_start_m > 0.0,
                     "must be > 0") &&
         check_range(err, t, "faults.rate_max_age_s",
                     c.faults.rate_max_age_s > 0.0 && c.faults.rate_max_age_s <= 60.0,
                     "must be in (0, 60] s") &&
         check_range(err, t, "faults.drill_max_age_s",
                     c.faults.drill_max_age_s > 0.0 && c.faults.drill_max_age_s <= 60.0,
                     "must be in (0, 60] s") &&
         check_range(err, t, "faults.rate_stale_cycles", modes::valid(c.faults),
                     "fault cycle counts must be in [1, 1000]") &&
         check_range(err, t, "modes.recovery_cycles", modes::valid(c.modes),
                     "must be in [1, 10]") &&
         check_range(err, t, "actuator.gyro_noise_radps",
                     a.gyro_noise_radps > 0.0 && a.gyro_noise_radps < 1e-3,
                     "must be in (0, 1e-3) rad/s") &&
         check_range(err, t, "actuator.filter_cycles",
                     a.filter_cycles >= 1 && a.filter_cycles <= 100, "must be in [1, 100]") &&
         check_range(err, t, "actuator.threshold_sigmas",
                     a.threshold_sigmas >= 3.0 && a.threshold_sigmas <= 100.0,
                     "must be in [3, 100]") &&
         check_range(err, t, "actuator.gain_tolerance",
                     a.gain_tolerance >= 0.0 && a.gain_tolerance < 1.0, "must be in [0, 1)") &&
         check_range(err, t, "actuator.floor_Nm", a.floor_Nm >= 0.0, "must be >= 0") &&
         check_range(err, t, "actuator.usable_gain_min",
                     a.usable_gain_min > 0.0 && a.usable_gain_min < 1.0, "must be in (0, 1)") &&
         check_range(err, t, "actuator.settle_cycles",
                     a.settle_cycles >= 0 && a.settle_cycles <= 10000, "must be in [0, 10000]") &&
         check_range(err, t, "estimator.density_common_sigma", e.density_common_sigma >= 0.0,
                     "must be >= 0") &&
         check_range(err, t, "estimator.density_zone_sigma", e.density_zone_sigma > 0.0,
                     "must be > 0") &&
         check_range(err, t, "estimator.load_cell_sigma_kg", e.load_cell_sigma_kg > 0.0,
                     "must be > 0") &&
         check_range(err, t, "estimator.model_sigma_fraction", e.model_sigma_fraction >= 0.0,
                     "must be >= 0") &&
         check_range(err, t, "estimator.consistency_sigmas", e.consistency_sigmas > 0.0,
                     "must be > 0") &&
         check_range(err, t, "estimator.stored_fraction0",
                     e.stored_fraction0 >= 0.0 && e.stored_fraction0 <= 1.0, "must be in [0, 1]") &&
         check_range(err, t, "estimator.accel_baseline_cycles",
                     e.accel_baseline_cycles >= 1 && e.accel_baseline_cycles <= 100,
                     "must be in [1, 100]") &&
         check_range(err, t, "estimator.split_baseline_cycles",
                     e.split_baseline_cycles >= 1 && e.split_baseline_cycles <= 100,
                     "must be in [1, 100]") &&
         check_range(err, t, "estimator.capture_gain", e.capture_gain > 0.0 && e.capture_gain <= 1.0,
                     "must be in (0, 1]") &&
         check_range(err, t, "estimator.capture_cycles",
                     e.capture_cycles >= 1 && e.capture_cycles <= 1000000, "must be in [1, 1e6]") &&
         check_range(err, t, "estimator.spin_test_sigmas",
                     e.spin_test_sigmas >= 0.0 && e.spin_test_sigmas <= 10.0,
                     "must be in [0, 10] (0: no identification)") &&
         check_range(err, t, "estimator.gyro_bias_walk_radps_per_sqrts",
                     e.gyro_bias_walk_radps_per_sqrts >= 0.0 &&
                         e.gyro_bias_walk_radps_per_sqrts < 1e-3,
                     "must be in [0, 1e-3)") &&
         check_range(err, t, "calibration.torque_Nm",
                     k.torque_Nm > 0.0 && k.torque_Nm <= l.torque_limit_Nm.minCoeff(),
                     "must be in (0, the smallest limits.torque_limit_Nm]") &&
         check_range(err, t, "calibration.excursion_fraction",
                     k.excursion_fraction > 0.0 && k.excursion_fraction <= 0.1,
                     "must be in (0, 0.1]") &&
         check_range(err, t, "calibration.quiet_s",
                     k.quiet_s >= calibration::kMinWindowSamples * c.sample_time_s &&
                         k.quiet_s <= calibration::kMaxWindowCycles * c.sample_time_s,
                     "must be 10 to 6000 sample periods") &&
         check_range(err, t, "calibration.settle_s",
                     k.settle_s >= 0.0 && k.settle_s <= 60.0, "must be in [0, 60] s") &&
         check_range(err, t, "calibration.residual_sigmas", k.residual_sigmas > 0.0,
                     "must be > 0") &&
         check_range(err, t, "calibration.bias_prior_sigma_radps",
                     k.bias_prior_sigma_radps > 0.0 && k.bias_prior_sigma_radps < 1e-3,
                     "must be in (0, 1e-3)") &&
         check_range(err, t, "calibration.thruster_scale_sigma",
                     k.thruster_scale_sigma >= 0.0 && k.thruster_scale_sigma <= 0.5,
                     "must be in [0, 0.5]") &&
         check_range(err, t, "calibration.thruster_misalignment_sigma_rad",
                     k.thruster_misalignment_sigma_rad >= 0.0 &&
                         k.thruster_misalignment_sigma_rad <= 0.2,
                     "must be in [0, 0.2] rad") &&
         check_range(err, t, "anticipation.torque_fraction",
                     n.torque_fraction > 0.0 && n.torque_fraction <= 1.0, "must be in (0, 1]") &&
         check_range(err, t, "anticipation.min_ramp_s",
                     n.min_ramp_s >= 0.1 && n.min_ramp_s <= 600.0, "must be in [0.1, 600] s") &&
         check_range(err, t, "anticipation.jump_window_s",
                     n.jump_window_s >= 0.0 && n.jump_window_s <= 10.0, "must be in [0, 10] s") &&
         check_range(err, t, "transfer.transit_time_s",
                     c.prior.transfer.transit_time_s >= 0.0 &&
                         transit_cycles <= static_cast<double>(estimator::kMaxHistory - 2),
                     "must be >= 0 and at most 1022 sample periods (estimator history)");
}

}  // namespace

bool parse_config(const char* text, std::size_t length, FswConfig& out, ConfigError& err) {
  err = ConfigError{};
  out = FswConfig{};
  if (text == nullptr) return fail_key(err, 0, "", "no configuration text");
  if (length > kMaxConfigBytes) return fail_key(err, 0, "", "file larger than 65536 bytes");
  Table table;
  build_table(table, out);
  int box_line[massprops::kMaxBoxes][kBoxFields] = {};

  int line = 0;
  std::size_t pos = 0;
  while (pos < length) {  // bounded: pos strictly increases, length <= kMaxConfigBytes
    ++line;
    std::size_t end = pos;
    while (end < length && text[end] != '\n') ++end;
    Text raw{text + pos, end - pos};
    pos = end + 1;
    if (raw.n > kMaxConfigLineLength) return fail_key(err, line, "", "line longer than 512 characters");
    for (std::size_t i = 0; i < raw.n; ++i) {
      if (raw.p[i] == '#') {
        raw.n = i;
        break;
      }
      if (raw.p[i] == '\0') return fail_key(err, line, "", "NUL byte in the file");
    }
    const Text content = trim(raw);
    if (content.n == 0) continue;
    std::size_t eq = 0;
    while (eq < content.n && content.p[eq] != '=') ++eq;
    if (eq == content.n) return fail(err, line, content, "expected `key = value`");
    const Text key = trim(Text{content.p, eq});
    const Text value = trim(Text{content.p + eq + 1, content.n - eq - 1});
    if (key.n == 0) return fail_key(err, line, "", "empty key before `=`");
    if (value.n == 0) return fail(err, line, key, "no value after `=`");
    const char* why = "";

    int box = 0, field = 0;
    bool bad_index = false;
    if (box_key(key, box, field, bad_index)) {
      if (bad_index) return fail(err, line, key, "box index beyond 15 (at most 16 boxes)");
      if (box_line[box][field] != 0) return fail(err, line, key, "duplicate key");
      massprops::Box& b = out.prior.body.boxes[static_cast<std::size_t>(box)];
      void* target = field == 0 ? static_cast<void*>(&b.min_m)
                     : field == 1 ? static_cast<void*>(&b.max_m)
                                  : static_cast<void*>(&b.density_kgpm3);
      if (!parse_value(field == 2 ? Kind::kReal : Kind::kVec3, target, value, why))
        return fail(err, line, key, why);
      box_line[box][field] = line;
      continue;
    }
    int found = -1;
    for (int i = 0; i < table.count; ++i)
      if (equals(key, table.entries[i].key)) found = i;
    if (found < 0) return fail(err, line, key, "unknown key");
    if (table.line_of[found] != 0) return fail(err, line, key, "duplicate key");
    if (!parse_value(table.entries[found].kind, table.entries[found].target, value, why))
      return fail(err, line, key, why);
    table.line_of[found] = line;
  }

  for (int i = 0; i < table.count; ++i)
    if (table.entries[i].required && table.line_of[i] == 0)
      return fail_key(err, 0, table.entries[i].key, "required key missing");

  // Boxes: indices 0..n-1 each complete, none beyond.
  static const char* const kField[kBoxFields] = {"min_m", "max_m", "density_kgpm3"};
  int count = 0;
  for (int b = 0; b < massprops::kMaxBoxes; ++b) {
    const int first_line = box_line[b][0] | box_line[b][1] | box_line[b][2];
    if (first_line == 0) continue;
    char k[40];
    if (b != count) {
      box_key_name(k, sizeof k, count, "min_m");
      return fail_key(err, 0, k, "boxes must be numbered 0, 1, 2, ... without gaps; this one is missing");
    }
    for (int f = 0; f < kBoxFields; ++f) {
      if (box_line[b][f] == 0) {
        box_key_name(k, sizeof k, b, kField[f]);
        return fail_key(err, 0, k, "required key missing (every box needs min_m, max_m, density_kgpm3)");
      }
    }
    ++count;
  }
  if (count == 0) return fail_key(err, 0, "body.box.0.min_m", "required key missing (no body boxes)");
  out.prior.body.box_count = count;
  return validate(out, table, err);
}

}  // namespace spinhold::task
