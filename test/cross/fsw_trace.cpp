// spinhold_fsw_trace: a deterministic trace of flight computations, printed on one machine and
// compared on another (docs/sdd/cross.md XC-10). The cross build runs the host's trace tool and
// its own (under qemu-user) and checks that every value agrees within a stated tolerance.
//
//   spinhold_fsw_trace                      print the trace, one "name value" line per value
//   spinhold_fsw_trace --compare FILE [--rel-tol X]
//                                           compare with a trace printed elsewhere
//
// Values are printed as C99 hex floats (%a), so a trace carries every bit of every double.
// This is test code (heap and exceptions allowed); the traced functions are flight code.
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "fsw/common/linalg.hpp"

namespace {

struct Entry {
  std::string name;  // "<signal>[<index>]"
  double value;
};

class Trace {
 public:
  void put(const std::string& signal, int index, double value) {
    entries_.push_back({signal + "[" + std::to_string(index) + "]", value});
  }
  void put(const std::string& signal, int index, const spinhold::Vec3& v) {
    for (int k = 0; k < 3; ++k) put(signal + "." + "xyz"[k], index, v[k]);
  }
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::vector<Entry> entries_;
};

// --- traced sections -------------------------------------------------------------------------

// Rigid-body spin with the shared linear-algebra types: Euler's equations with a small body
// torque, RK4 at the flight sample time. Exercises Eigen's fixed-size products, the 3x3 inverse
// and libm (sin, cos) on the target.
void trace_linalg(Trace& t) {
  using spinhold::Mat3;
  using spinhold::Vec3;
  Mat3 inertia_kgm2;
  inertia_kgm2 << 4.2e9, 1.0e7, -3.0e6,
                  1.0e7, 5.1e9, 2.0e6,
                  -3.0e6, 2.0e6, 6.3e9;
  const Mat3 inverse = inertia_kgm2.inverse();
  const auto omega_dot = [&](const Vec3& w, double time_s) {
    const Vec3 torque_Nm{50.0 * std::sin(0.01 * time_s), -20.0 * std::cos(0.02 * time_s), 5.0};
    return Vec3{inverse * (torque_Nm - spinhold::skew(w) * (inertia_kgm2 * w))};
  };
  Vec3 w_radps{1.0e-4, -2.0e-5, 3.5e-4};
  const double dt_s = 0.1;
  for (int step = 0; step <= 2000; ++step) {
    const double time_s = dt_s * step;
    if (step % 200 == 0) {
      t.put("linalg.omega_radps", step, w_radps);
      t.put("linalg.h_Nms", step, Vec3{inertia_kgm2 * w_radps});
      t.put("linalg.energy_J", step, 0.5 * w_radps.dot(inertia_kgm2 * w_radps));
    }
    const Vec3 k1 = omega_dot(w_radps, time_s);
    const Vec3 k2 = omega_dot(w_radps + 0.5 * dt_s * k1, time_s + 0.5 * dt_s);
    const Vec3 k3 = omega_dot(w_radps + 0.5 * dt_s * k2, time_s + 0.5 * dt_s);
    const Vec3 k4 = omega_dot(w_radps + dt_s * k3, time_s + dt_s);
    w_radps += dt_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
}

Trace make_trace() {
  Trace t;
  trace_linalg(t);
  return t;
}

// --- compare ---------------------------------------------------------------------------------

std::string signal_of(const std::string& name) { return name.substr(0, name.find('[')); }

// Distance in units in the last place between two finite doubles of any sign.
std::uint64_t ulp_distance(double a, double b) {
  const auto ordered = [](double x) {
    std::int64_t i;
    std::memcpy(&i, &x, sizeof i);
    return i < 0 ? INT64_MIN - i : i;
  };
  const std::int64_t ia = ordered(a);
  const std::int64_t ib = ordered(b);
  return ia > ib ? static_cast<std::uint64_t>(ia) - static_cast<std::uint64_t>(ib)
                 : static_cast<std::uint64_t>(ib) - static_cast<std::uint64_t>(ia);
}

bool read_trace(const char* path, std::vector<Entry>& out) {
  FILE* f = std::fopen(path, "r");
  if (f == nullptr) {
    std::fprintf(stderr, "spinhold_fsw_trace: cannot open reference trace %s: %s\n", path,
                 std::strerror(errno));
    return false;
  }
  char name[256];
  char number[64];
  int line = 0;
  bool ok = true;
  while (ok) {
    const int n = std::fscanf(f, "%255s %63s", name, number);
    if (n == EOF) break;
    ++line;
    char* end = nullptr;
    const double v = (n == 2) ? std::strtod(number, &end) : 0.0;
    if (n != 2 || end == number || *end != '\0') {
      std::fprintf(stderr, "spinhold_fsw_trace: %s line %d: expected 'name value'\n", path, line);
      ok = false;
    } else {
      out.push_back({name, v});
    }
  }
  std::fclose(f);
  return ok;
}

int compare(const std::vector<Entry>& mine, const char* path, double rel_tol) {
  std::vector<Entry> ref;
  if (!read_trace(path, ref)) return 2;
  if (ref.size() != mine.size()) {
    std::fprintf(stderr, "FAIL: reference %s has %zu values, this build %zu\n", path, ref.size(),
                 mine.size());
    return 1;
  }
  std::map<std::string, double> scale;  // per signal: the largest |reference value|
  for (const Entry& e : ref) {
    double& s = scale[signal_of(e.name)];
    s = std::fmax(s, std::fabs(e.value));
  }
  std::size_t identical = 0;
  std::uint64_t max_ulp = 0;
  double worst = 0.0;
  std::string worst_name = "-";
  int failures = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const Entry& r = ref[i];
    const Entry& m = mine[i];
    if (r.name != m.name) {
      std::fprintf(stderr, "FAIL: value %zu is %s here but %s in the reference\n", i,
                   m.name.c_str(), r.name.c_str());
      return 1;
    }
    if (!std::isfinite(m.value) || !std::isfinite(r.value)) {
      std::fprintf(stderr, "FAIL: %s not finite (here %a, reference %a)\n", m.name.c_str(),
                   m.value, r.value);
      ++failures;
      continue;
    }
    if (std::memcmp(&r.value, &m.value, sizeof(double)) == 0) ++identical;
    const std::uint64_t ulp = ulp_distance(r.value, m.value);
    if (ulp > max_ulp) max_ulp = ulp;
    const double s = scale[signal_of(r.name)];
    const double d = (s > 0.0) ? std::fabs(m.value - r.value) / s : 0.0;
    if (d > worst) {
      worst = d;
      worst_name = r.name;
    }
    if (d > rel_tol) {
      std::fprintf(stderr, "FAIL: %s here %.17g, reference %.17g: |diff|/scale %.3g > %.3g\n",
                   r.name.c_str(), m.value, r.value, d, rel_tol);
      ++failures;
    }
  }
  std::printf("compared %zu values with %s: %zu bit-identical, max %" PRIu64
              " ulp, max |diff|/signal scale %.3g (%s), tolerance %.3g\n",
              ref.size(), path, identical, max_ulp, worst, worst_name.c_str(), rel_tol);
  return failures == 0 ? 0 : 1;
}

int usage() {
  std::fprintf(stderr, "usage: spinhold_fsw_trace [--compare FILE [--rel-tol X]]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const char* reference = nullptr;
  double rel_tol = 1e-12;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--compare") == 0 && i + 1 < argc) {
      reference = argv[++i];
    } else if (std::strcmp(argv[i], "--rel-tol") == 0 && i + 1 < argc) {
      char* end = nullptr;
      rel_tol = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(rel_tol >= 0.0)) {
        std::fprintf(stderr, "spinhold_fsw_trace: --rel-tol '%s' is not a number >= 0\n",
                     argv[i]);
        return 2;
      }
    } else {
      return usage();
    }
  }
  const Trace trace = make_trace();
  if (reference != nullptr) return compare(trace.entries(), reference, rel_tol);
  for (const Entry& e : trace.entries()) std::printf("%s %a\n", e.name.c_str(), e.value);
  return 0;
}
