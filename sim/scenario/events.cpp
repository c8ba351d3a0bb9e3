// [[event]] tables of a scenario (docs/scenario.md "Events"). Each kind reads only the keys it
// uses, so a key another kind needs (axis on gyro_frozen) is reported as unknown.
#include "sim/scenario/events.hpp"

#include <cmath>
#include <string>

namespace spinhold::scenario {
namespace {

using simulator::EventKind;

struct KindName {
  const char* name;
  EventKind kind;
};
constexpr KindName kKinds[] = {
    {"gyro_frozen", EventKind::kGyroFrozen},
    {"gyro_saturated", EventKind::kGyroSaturated},
    {"drill_stuck", EventKind::kDrillStuck},
    {"load_cell_step", EventKind::kLoadCellStep},
    {"thruster_degraded", EventKind::kThrusterDegraded},
    {"thruster_stuck", EventKind::kThrusterStuck},
    {"thruster_misaligned", EventKind::kThrusterMisaligned},
    {"fsw_restart", EventKind::kFswRestart},
};

std::string kind_list() {
  std::string s;
  for (const auto& k : kKinds) s += std::string(s.empty() ? "" : ", ") + '"' + k.name + '"';
  return s;
}

// Thruster axis: 0, 1 or 2; absent: every axis (-1).
void read_axis(TableReader& t, simulator::Event& e) {
  e.axis = -1;
  if (!t.has("axis")) return;
  if (auto v = t.number("axis"))
    if (t.check(*v == 0.0 || *v == 1.0 || *v == 2.0, "axis",
                "must be 0, 1 or 2 (x, y, z; leave it out for every axis; got " +
                    format_number(*v) + ")"))
      e.axis = static_cast<int>(*v);
}

}  // namespace

void read_events(TableReader& root, const simulator::GyroParams& gyro,
                 std::vector<simulator::Event>& events) {
  auto tables = root.tables("event", false);
  if (static_cast<int>(tables.size()) > kMaxEvents)
    root.fail("event", "at most " + std::to_string(kMaxEvents) + " events (got " +
                           std::to_string(tables.size()) + ")");
  for (auto& t : tables) {
    simulator::Event e;
    bool kind_ok = false;
    if (auto name = t.string("kind")) {
      for (const auto& k : kKinds)
        if (*name == k.name) {
          e.kind = k.kind;
          kind_ok = true;
        }
      if (!kind_ok) t.fail("kind", "must be one of " + kind_list() + " (got \"" + *name + "\")");
    }
    // Scenario time, as [bus].start_s; the range keeps end_s - start_s finite.
    const Range time{1e12, 0.0, "s"};
    if (auto v = t.number("start_s", time)) e.start_s = *v;
    if (auto v = t.number_or("end_s", e.end_s, time)) {
      e.end_s = *v;
      if (t.has("end_s")) t.check(e.end_s > e.start_s, "end_s", "the event must end after it starts");
    }
    if (kind_ok) {
      switch (e.kind) {
        case EventKind::kGyroFrozen:
        case EventKind::kDrillStuck: break;
        case EventKind::kFswRestart:
          if (auto v = t.string("checkpoint", std::string("kept"))) {
            if (*v == "none")
              e.checkpoint = simulator::RestartCheckpoint::kNone;
            else if (*v == "corrupted")
              e.checkpoint = simulator::RestartCheckpoint::kCorrupted;
            else
              t.check(*v == "kept", "checkpoint",
                      "must be one of \"kept\", \"none\", \"corrupted\" (got \"" + *v + "\")");
          }
          break;
        case EventKind::kGyroSaturated: {
          const double range = gyro.range_radps > 0.0 ? gyro.range_radps : 0.01;
          if (auto v = t.number_or("value", range, Range{1e3, 0.0, "rad/s"}))
            if (t.check(*v > 0.0, "value", "the saturation limit must be positive (rad/s; got " +
                                               format_number(*v) + ")"))
              e.value = *v;
          break;
        }
        case EventKind::kLoadCellStep:
          if (auto v = t.number("value", Range{1e9, 0.0, "kg"})) e.value = *v;
          break;
        case EventKind::kThrusterDegraded:
          read_axis(t, e);
          if (auto v = t.number("value"))
            if (t.check(*v >= 0.0 && *v <= 1.0, "value",
                        "the gain factor must be in [0, 1] (0: dead; got " + format_number(*v) + ")"))
              e.value = *v;
          break;
        case EventKind::kThrusterStuck: read_axis(t, e); break;
        case EventKind::kThrusterMisaligned:
          read_axis(t, e);
          if (auto v = t.number("value", Range{0.5, 0.0, "rad"})) e.value = *v;
          break;
      }
    }
    t.finish();
    events.push_back(e);
  }
}

}  // namespace spinhold::scenario
