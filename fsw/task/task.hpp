#pragma once
// The flight task: one deterministic cycle from decoded, E2E-checked inputs to the torque
// command and telemetry. Requirements TSK-xx in docs/sdd/task.md; overview in docs/fsw.md.
//
//   init(state, config, design)            once, before the first cycle
//   receive(state, frames, n) -> Inputs    E2E check + decode of this cycle's frames
//   step(state, inputs) -> Outputs         the algorithm (pure in (state, inputs))
//   transmit(state, outputs, tx)           encode + E2E-protect the outgoing frames
//   cycle(...)                             all of it in order: receive, step, the torque
//                                          frame, the telemetry frames
//
// A caller that sends frames as they are made (spinhold-fsw) puts the torque command on the
// bus right after step and encodes the telemetry before it waits again: the same calls in
// the same order as cycle, so the same numbers (TSK-21).
//
// Bit-identical: the same (state, inputs) always give the same outputs and next state; no
// clock, no OS, no heap, no hidden globals.
#include <array>
#include <cstdint>

#include "fsw/calibration/calibration.hpp"
#include "fsw/can/dictionary.hpp"
#include "fsw/checkpoint/checkpoint.hpp"
#include "fsw/estimator/capture.hpp"
#include "fsw/estimator/estimator.hpp"
#include "fsw/hinf/controller.hpp"
#include "fsw/modes/faults.hpp"
#include "fsw/modes/freshness.hpp"
#include "fsw/modes/modes.hpp"
#include "fsw/reference/torque_free.hpp"
#include "fsw/task/config.hpp"

namespace spinhold::task {

/// Most frames one cycle consumes (more are dropped and counted).
inline constexpr int kMaxRxFrames = 32;
/// Frames one cycle sends: torque command, status, mass properties A and B.
inline constexpr int kTxFrames = 4;

/// One message's reception this cycle.
template <class M>
struct Received {
  can::RxResult rx{};  ///< E2E status and codec result of the last frame of this identifier
  bool checked{false}; ///< a frame of this identifier went through its E2E check this cycle
  bool usable{false};  ///< msg holds a frame that passed E2E and decoding and, for a sensor,
                       ///< whose sample number is not older than the last one used
  bool fresh{false};   ///< ... and a sensor's sample number advanced: new data
  bool e2e_error{false};  ///< a frame failed E2E (CRC, sequence) or had a wrong length
  bool range_error{false};  ///< a frame passed E2E but carried a value beyond its range
  bool sequence_error{false};  ///< a sensor frame's sample number was out of sequence
  double age_s{0.0};   ///< fresh sensor sample: its age now, from the sensor's sample clock
  M msg{};             ///< content of the newest usable frame (valid if usable)
};

/// Everything a cycle consumes, already decoded.
struct Inputs {
  std::uint32_t cycle{0};          ///< cycle number (lockstep: the tick's step)
  std::uint32_t missed_cycles{0};  ///< rate-group releases skipped before this cycle
  bool bus_off{false};             ///< CAN controller reports bus-off
  Received<can::RateTelemetry> rate{};
  Received<can::DrillTelemetry> drill{};
  Received<can::GroundCommand> ground{};
};

struct Telemetry {
  Vec3 rate_meas_radps{Vec3::Zero()};  ///< bias-corrected gyro rate used this cycle
  Vec3 rate_ref_radps{Vec3::Zero()};   ///< reference rate (zero before engagement)
  Vec3 torque_ff_Nm{Vec3::Zero()};
  Vec3 torque_fb_Nm{Vec3::Zero()};
  double mass_kg{0.0};
  Vec3 barycenter_m{Vec3::Zero()};
  Mat3 inertia_G_kgm2{Mat3::Zero()};
  double density_scale{1.0};           ///< crossed zones, estimated / prior
  double innovation_kg{0.0};
  double stored_fraction{0.0};
};

struct Outputs {
  std::uint32_t cycle{0};
  modes::Mode mode{modes::Mode::kStandby};
  Vec3 torque_Nm{Vec3::Zero()};        ///< command: finite, |axis| <= limit, zero unless active
                                       ///< or calibrating (the manoeuvre's pulses)
  std::uint8_t saturated_axes{0};
  std::uint32_t faults_active{0};
  std::uint32_t faults_latched{0};
  std::uint32_t overruns{0};           ///< cycles with skipped releases, since start
  checkpoint::Status checkpoint{checkpoint::Status::kNone};  ///< the start-up checkpoint's fate
  calibration::Outcome calibration{calibration::Outcome::kOff};
  Telemetry telemetry{};
};

struct RxState {
  can::E2eP01CheckState rate{}, drill{}, ground{};
  modes::SampleTrack rate_sample{}, drill_sample{};  ///< the sensors' sample numbers
  modes::SampleClock rate_clock{}, drill_clock{};    ///< their sample instants
  double time_s{0.0};  ///< FSW time axis: elapsed time since init, at this cycle
  std::uint32_t dropped_frames{0};  ///< beyond kMaxRxFrames in a cycle
  std::uint32_t foreign_frames{0};  ///< identifiers the task does not consume
};

struct TxState {
  can::E2eP01ProtectState torque{}, status{}, mass_a{}, mass_b{};
  std::uint32_t encode_errors{0};
};

struct State {
  FswConfig config{};
  const hinf::Design* design{nullptr};
  bool initialised{false};
  estimator::Estimator estimator{};
  estimator::SpinCapture capture{};
  bool capture_frozen{false};  ///< the calibration has moved the spin: the capture only
                               ///< propagates what it saw before (TSK-41)
  calibration::Calibration calibration{};
  double calibration_t0_s{0.0};  ///< FSW time of the manoeuvre's start
  reference::TorqueFree reference{};
  std::uint32_t reference_revision{0};  ///< estimator correction the reference was built on
  feedforward::Anticipation anticipation{};  ///< zero-transit jump plan (FF-10..FF-14)
  hinf::State controller{};
  Vec3 torque_fb_Nm{Vec3::Zero()};      ///< last feedback torque (held over a missing sample)
  modes::FaultState faults{};
  modes::ActuatorMonitor actuator{};
  modes::ModeState mode{};
  bool command_invalid_pending{false};  ///< last cycle's command was non-finite
  bool drill_seen{false};     ///< a new drill sample has arrived since init
  bool warm_started{false};   ///< it showed the extraction under way: engage without a capture
  std::uint32_t fingerprint{0};  ///< of config and design (checkpoints carry it)
  checkpoint::Status checkpoint_status{checkpoint::Status::kNone};
  checkpoint::Record checkpoint{};  ///< offered at start-up; used while kPending
  std::uint32_t cycles{0};              ///< cycles run
  std::uint32_t overruns{0};
  RxState rx{};
  TxState tx{};
};

enum class InitStatus : std::uint8_t { kOk = 0, kBadDesign, kBadPrior, kPeriodMismatch, kBadTuning };

struct InitResult {
  InitStatus status{InitStatus::kOk};
  massprops::InitResult prior{};  ///< details when kBadPrior
};

/// Prepares a state from a parsed configuration and a controller design (which must outlive
/// the state). The design's sample time must equal config.sample_time_s.
InitResult init(State& state, const FswConfig& config, const hinf::Design& design);

/// CRC-32 over the configuration's prior, period and the design: what a checkpoint's learned
/// state belongs to (CKP-04).
std::uint32_t fingerprint(const FswConfig& config, const hinf::Design& design);

/// Offers a checkpoint read at start-up (after init, before the first cycle; TSK-27). It is
/// decoded and checked at once (checkpoint::decode); a valid one waits for the first new drill
/// sample, which applies it if the warm start shows the extraction under way and the record is
/// not ahead of the sample. Returns the status (kPending, or why it was rejected: the task then
/// warm-starts from the telemetry alone).
checkpoint::Status offer_checkpoint(State& state, const std::uint8_t* data, std::size_t n);

/// Encodes the learned state into out (after a cycle, never inside it). False if the state is
/// not initialised or has not yet seen the drill (nothing learned to keep).
bool save_checkpoint(const State& state, checkpoint::Bytes& out);

/// E2E-checks and decodes this cycle's frames (in arrival order). Frames of identifiers the
/// task does not consume are counted and ignored; for each consumed identifier every frame
/// goes through its E2E check and the last usable one is kept.
Inputs receive(State& state, const can::CanFrame* frames, int count, std::uint32_t cycle,
               std::uint32_t missed_cycles, bool bus_off);

/// One cycle of the algorithm: faults, modes, estimator, reference, feed-forward, controller.
Outputs step(State& state, const Inputs& in);

/// Encodes and protects the cycle's outgoing frames: torque command, FSW status, mass
/// properties A and B (same cycle number). Returns how many frames were written to tx.
int transmit(State& state, const Outputs& out, std::array<can::CanFrame, kTxFrames>& tx);
/// The first of them alone: the torque command into tx[0]. Returns 1, or 0 (encode error,
/// counted).
int transmit_command(State& state, const Outputs& out, can::CanFrame* tx);
/// The other three, status and mass properties A and B, into tx[0..3). Returns how many.
int transmit_telemetry(State& state, const Outputs& out, can::CanFrame* tx);

/// receive, step, transmit_command, transmit_telemetry: tx[0..tx_count) holds
/// the frames in transmit's order.
Outputs cycle(State& state, const can::CanFrame* frames, int count, std::uint32_t cycle,
              std::uint32_t missed_cycles, bool bus_off, std::array<can::CanFrame, kTxFrames>& tx,
              int& tx_count);

}  // namespace spinhold::task
