// Cost of the frame codec with E2E, per frame: what one flight cycle pays for each message it
// sends (encode + protect) and receives (check + decode). Figures: docs/sdd/can.md.
#include <benchmark/benchmark.h>

#include <array>

#include "sim/can/candump.hpp"
#include "fsw/can/dictionary.hpp"

namespace {

using namespace spinhold;
using namespace spinhold::can;

void BM_EncodeProtectTorqueCommand(benchmark::State& st) {
  E2eP01ProtectState ps;
  TorqueCommand t;
  t.torque_Nm = Vec3(1.5, -2.25, 300.125);
  CanFrame f;
  for (auto _ : st) {
    ++t.cycle;
    CodecResult r = encode_protected(t, ps, f);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_EncodeProtectTorqueCommand);

void BM_ReceiveRateTelemetry(benchmark::State& st) {
  E2eP01ProtectState ps;
  RateTelemetry m;
  m.rate_radps = Vec3(8.6e-4, 1e-5, -3e-6);
  std::array<CanFrame, 15> frames{};  // one counter cycle, so every check is OK
  for (std::size_t i = 0; i < frames.size(); ++i) {
    m.sample = static_cast<std::uint32_t>(i);
    if (!encode_protected(m, ps, frames[i]).ok()) st.SkipWithError("encode failed");
  }
  E2eP01CheckState cs;
  RateTelemetry out;
  std::size_t i = 0;
  for (auto _ : st) {
    RxResult r = receive(&frames[i], cs, out);
    i = (i + 1) % frames.size();
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_ReceiveRateTelemetry);

void BM_CandumpFormatParse(benchmark::State& st) {
  E2eP01ProtectState ps;
  CanFrame f;
  if (!encode_protected(DrillTelemetry{}, ps, f).ok()) st.SkipWithError("encode failed");
  char line[kMaxCandumpLine + 1];
  CandumpRecord r;
  for (auto _ : st) {
    const std::size_t n = format_candump_line(f, 1'700'000'000'000'000'000, "vcan0", line, sizeof line);
    CandumpParse p = parse_candump_line(line, n, r);
    benchmark::DoNotOptimize(p);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_CandumpFormatParse);

}  // namespace
