// Real-time session: the impact model driven tick by tick (docs/model.md §10), for VR,
// haptics and co-simulation.
//
// Driven (the host supplies the robot, e.g. a VR controller or a haptic device):
//
//   hrimpact::RealtimeConfig cfg{.params = hrimpact::ModelParams(hrimpact::ModelKind::kPmla),
//                                .contact = hrimpact::Contact::kUnilateral,
//                                .haptic_scale = 0.5, .force_max = 20.0};
//   hrimpact::RealtimeSession session(cfg);           // throws InputError if invalid
//   for (;;) {                                          // e.g. at 1 kHz
//     const hrimpact::TickResult& r = session.Step(t, s, v);
//     if (r.status == hrimpact::TickStatus::kOk) device.Render(r.render_force);
//   }
//
// Built-in motion (cfg.motion: decel, reactive or profile), advanced over communication
// steps with its events located inside them; the state at t equals Simulate() at t:
//
//   const hrimpact::TickResult& r = session.AdvanceTo(0.010);
//
// Step() and AdvanceTo() never allocate and cost at most cfg.max_steps_per_tick
// integration steps. A tick is a total function of its input: it advances the state, or
// it is refused with a status, leaves the state unchanged and answers with the figures of
// the latest accepted tick.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <string_view>

#include "hrimpact/core/motion.hpp"
#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact {

/// Everything a session is built from.
struct RealtimeConfig {
  ModelParams params{ModelKind::kPmla};
  Contact contact = Contact::kBilateral;  ///< unilateral: the session may start at s < 0
  /// Tolerances (rtol, atol_scale, max_step, event_tol, max_switches); the sampling and
  /// step-budget fields are not used.
  SimOptions options{};
  double haptic_scale = 1.0;  ///< κ in (0, 1]: render force = min(F_max, max(0, κ F))
  double force_max = std::numeric_limits<double>::infinity();  ///< device limit F_max [N]
  long max_steps_per_tick = 2000;  ///< step budget of one Step()/AdvanceTo() call
  RobotMotion motion{};            ///< the built-in motion of AdvanceTo()
};

/// The bounds of a driven tick's input (the physical check every tick passes before it
/// reaches the model): finite, |t| <= kMaxTickTime, |s| <= kMaxStopDepth, |v| <= kMaxSpeed
/// (motion.hpp), and ticks at least kMinTickInterval apart. kMaxTickTime (317 years)
/// admits a host's clock of any origin in seconds (a Unix time); a larger t is a unit
/// slip (milli- or nanoseconds). The session counts time from its first tick and moves
/// that origin along, so a session may run for any time at any clock.
inline constexpr double kMaxTickTime = 1e10;      ///< [s]
inline constexpr double kMinTickInterval = 1e-6;  ///< [s]
/// Longest text of one tick for the `rt` bridge (a stdin line or a UDP datagram) [bytes].
inline constexpr std::size_t kMaxTickTextBytes = 1024;

/// Outcome of one tick. Every refusal (all but kOk and kFirst) leaves the state unchanged
/// and answers with the figures of the latest accepted tick.
enum class TickStatus : std::uint8_t {
  kOk,          ///< integrated over the tick
  kFirst,       ///< first tick: defines t_0, nothing integrated
  kLate,        ///< refused: t < the previous tick's t + kMinTickInterval
  kNonFinite,   ///< refused: t, s or v not finite (`field` names it)
  kBadStart,    ///< refused: bilateral contact must start at s = 0
  kWrongMode,   ///< refused: Step() on a session advanced by AdvanceTo() or vice versa
  kOverBudget,  ///< refused: the step budget ran out inside the tick
  kFailed,      ///< refused: numerical failure (status in `sim_status`)
  kOutOfRange,  ///< refused: |s| or |v| beyond its bound, or a gap too long (`field`)
};
std::string_view TickStatusName(TickStatus s);

/// The input of a tick a refusal names.
enum class TickField : std::uint8_t { kNone, kT, kS, kV };
/// "" / "t" / "s" / "v".
std::string_view TickFieldName(TickField f);

/// The result of one tick (docs/model.md §10), all at t_k unless said otherwise.
struct TickResult {
  static constexpr std::size_t kMaxEvents = 16;
  double t = 0;             ///< t_k [s] (a refusal: the latest accepted tick's)
  double s = 0;             ///< robot position [m]
  double force = 0;         ///< F(t_k) [N]
  double render_force = 0;  ///< min(F_max, max(0, κ F(t_k))) [N]
  double peak_force = 0;    ///< max F inside the tick, located on the dense output [N]
  double x = 0;             ///< tissue compression [m]
  double disp = 0;          ///< impact point displacement [m]
  double vel = 0;           ///< its velocity [m/s]
  double phi1 = 0, omega1 = 0, phi2 = 0, omega2 = 0;  ///< as in Sample
  int mode1 = 0, mode2 = 0;                           ///< as in Sample
  std::array<Event, kMaxEvents> events{};             ///< the events located inside the tick
  std::size_t n_events = 0;
  bool events_truncated = false;  ///< more than kMaxEvents in one tick (the rest dropped)
  long steps =
      0;  ///< integration steps taken in the tick (0 when refused; they add up to metrics().steps)
  TickStatus status = TickStatus::kOk;
  SimStatus sim_status = SimStatus::kOk;  ///< the integrator's status when kFailed
  TickField field = TickField::kNone;     ///< the input refused (kNonFinite, kOutOfRange)
};

/// One tick's text `t,s[,v]` (SI units; cells may be padded with spaces or tabs; one
/// trailing "\n" or "\r\n"). Any other control byte, more than kMaxTickTextBytes bytes
/// or a cell that is not a number refuses it: returns the reason (one line, control bytes
/// escaped), else "" with the values (v = 0 and has_v false without a third cell).
struct TickText {
  double t = 0, s = 0, v = 0;
  bool has_v = false;
};
std::string ParseTickText(std::string_view text, TickText& out);

/// A session's complete state, for rollback (an FMU's get/set state) and serialization:
/// trivially copyable; valid only for the session (same configuration) it came from.
struct SessionState {
  static constexpr std::size_t kBytes = 2048;  ///< holds the integrator's step in progress
  std::uint64_t tag = 0;                       ///< identifies the configuration it belongs to
  alignas(8) std::array<unsigned char, kBytes> bytes{};
};

/// One model driven tick by tick. Not thread-safe; one per thread.
class RealtimeSession {
 public:
  /// Validates the configuration; throws InputError naming the field.
  explicit RealtimeSession(const RealtimeConfig& config);
  ~RealtimeSession();
  RealtimeSession(RealtimeSession&&) noexcept;
  RealtimeSession& operator=(RealtimeSession&&) noexcept;

  /// Driven tick k: the robot at (t, s, v). Over [t_{k-1}, t_k] the motion is the cubic
  /// Hermite through the two latest ticks. The first tick defines t_0 (status kFirst).
  /// A tick of a held robot (s_{k-1} = s_k, v_{k-1} = v_k = 0) is accepted after any
  /// gap: once the joints stick nothing changes. Another tick longer than
  /// max_steps_per_tick * options.max_step cannot be integrated within the step budget
  /// and is refused (kOutOfRange, field t).
  TickResult Step(double t, double s, double v);
  /// Built-in motion: advances cfg.motion from t = 0 (or the current time) to t.
  /// AdvanceTo(0) gives the state at contact.
  TickResult AdvanceTo(double t);
  /// Back to rest, before the first tick.
  void Reset();

  /// Metrics of the solution since Reset() (peaks over all ticks, the motion's t_detect,
  /// t_react, t_stop, stop_depth, switches, steps); final_* are those at the latest tick.
  const Metrics& metrics() const;
  /// Time of the latest tick (NaN before the first).
  double time() const;

  /// Why the tick (t, s, v) that got `r` was refused, as one line ("v = 1e+308 m/s is
  /// out of range (|v| <= 10 m/s)"); call it right after the refusal.
  std::string RefusalReason(const TickResult& r, double t, double s, double v) const;

  SessionState GetState() const;
  /// False (state unchanged) when `state` came from a differently configured session.
  bool SetState(const SessionState& state);

  const RealtimeConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hrimpact
