// Hybrid simulation of one impact: scenario, options, per-thread data, result
// (docs/model.md §1–§4, §7).
//
// Usage (allocation-free in a loop once the SimData has grown to size):
//
//   const hrimpact::Model model(params);  // validated once; throws InputError
//   hrimpact::SimData data;               // one per thread
//   hrimpact::Scenario sc{.robot = {.depth = 0.02, .decel = 3.0}};
//   const hrimpact::SimResult& res = hrimpact::Simulate(model, sc, {}, data);
//   if (res.status == hrimpact::SimStatus::kOk) use(res.metrics.peak_force);
//
// Samples: SimOptions::sampling is Sampling::Grid(dt) (the default, 1 ms), At(times)
// (e.g. measured times) or None() (metrics only, the fastest).
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hrimpact/core/model.hpp"
#include "hrimpact/core/motion.hpp"
#include "hrimpact/core/params.hpp"

namespace hrimpact {

/// Tissue contact law (docs/model.md §2).
enum class Contact {
  kBilateral,   ///< F = Kr x + br x' always (the paper's: "they remain in contact")
  kUnilateral,  ///< F = max(0, Kr x + br x') while x > 0, F = 0 while x <= 0
};
std::string_view ContactName(Contact c);
std::optional<Contact> ParseContact(std::string_view name);

/// What is simulated: the robot's motion, the contact law and the time span.
struct Scenario {
  RobotMotion robot{};  ///< decel (default), reactive or profile (motion.hpp)
  Contact contact = Contact::kBilateral;
  double t_end = 0.5;  ///< end time [s], > 0
};

/// Which output samples a simulation stores: one option, three kinds.
struct Sampling {
  enum class Kind : std::uint8_t {
    kGrid,   ///< t = 0, dt, 2 dt, ... <= t_end, and t_end
    kTimes,  ///< the given times
    kNone,   ///< metrics only (the fastest)
  };
  Kind kind = Kind::kGrid;
  double dt = 1e-3;  ///< kGrid: the spacing [s], finite and > 0
  /// kTimes: sorted ascending, <= t_end; times < 0 give the pre-contact rest state (the
  /// robot approaching at v_init). Not owned: must outlive the Simulate() call.
  std::span<const double> times{};

  static Sampling Grid(double dt) { return {Kind::kGrid, dt, {}}; }
  static Sampling At(std::span<const double> times) { return {Kind::kTimes, 0.0, times}; }
  static Sampling None() { return {Kind::kNone, 0.0, {}}; }
};

/// The integrator under the hybrid driver (docs/numerics.md).
enum class Method : std::uint8_t {
  kDopri5,  ///< Dormand–Prince 5(4), 4th-order dense output
  kDop853,  ///< Dormand–Prince 8(5,3) (Hairer's DOP853), 7th-order dense output
};
std::string_view MethodName(Method m);
std::optional<Method> ParseMethod(std::string_view name);
/// ParseMethod for a front-end's field: throws InputError "FIELD: unknown integrator
/// 'NAME' (expected dopri5 or dop853)", FIELD being the front-end's spelling.
Method MethodNamed(std::string_view name, std::string_view field);

/// How it is simulated.
struct SimOptions {
  Method method = Method::kDopri5;  ///< the stepper
  double rtol = 1e-8;               ///< relative tolerance of the stepper's error control
  double atol_scale = 1e-2;         ///< absolute tolerance = rtol * atol_scale [rad, rad/s]
  Sampling sampling{};              ///< the samples stored: a 1 ms grid unless set
  double max_step = 5e-3;           ///< largest integration step [s] (bounds missed events)
  double event_tol = 1e-12;         ///< event time tolerance [s] (spec: <= 1e-9 s)
  long max_steps = 200000;          ///< step budget before giving up
  int max_switches = 10000;         ///< chattering guard: mode switches allowed
  /// Extra quadrature states for the PMLA energy balance (tests, diagnostics).
  bool track_energy = false;
};

/// The smallest rtol double precision can meet: a session, which must not fail mid-run,
/// refuses a smaller one up front.
inline constexpr double kMinMeetableRtol = 1e-13;

/// The one check of SimOptions' tolerances, for the batch and the real-time paths: empty
/// when rtol is in [rtol_min, 1) (in (0, 1) for rtol_min = 0) and atol_scale, max_step and
/// event_tol are > 0; otherwise a one-line reason naming the option.
std::string ValidateTolerances(const SimOptions& o, double rtol_min = 0);

/// Outcome of a simulation; anything but kOk means the metrics are incomplete.
enum class SimStatus {
  kOk,
  kTooManySteps,     ///< max_steps exceeded
  kStepUnderflow,    ///< step size fell below the resolution of t
  kNonFinite,        ///< the state became NaN/inf
  kTooManySwitches,  ///< chattering guard tripped
  kInvalidInput,     ///< parameters or scenario invalid (see message)
};
std::string_view SimStatusName(SimStatus s);

/// One output sample. For the PMLA phi1/omega1 are the elbow's phi/omega and
/// phi2 = omega2 = 0, mode2 = 0.
struct Sample {
  double t;       ///< time since contact [s]
  double s;       ///< robot position [m]
  double force;   ///< contact force F [N]
  double x;       ///< tissue compression [m]
  double phi1;    ///< PMLA: elbow angle; human: shoulder angle [rad]
  double omega1;  ///< [rad/s]
  double phi2;    ///< human: elbow angle [rad]
  double omega2;  ///< [rad/s]
  double disp;    ///< displacement of the impact point, away from the robot [m]
  double vel;     ///< its velocity [m/s]
  int mode1;      ///< 0 stick, +1/-1 slip direction (PMLA elbow / human shoulder)
  int mode2;      ///< human elbow
  double sdot;    ///< robot speed s' [m/s]
};

/// Metrics on the continuous solution (docs/model.md §7): extrema are located on the dense
/// output by root finding on their time derivative, not read off the samples.
struct Metrics {
  double v_init = 0;            ///< contact speed [m/s]
  double t_imp = 0;             ///< robot stop time [s] (decel t_imp, reactive t_s, profile t_n)
  double peak_force = 0;        ///< max F [N]
  double t_peak_force = 0;      ///< its time [s]
  double peak_vel = 0;          ///< max |vel| [m/s]
  double t_peak_vel = 0;        ///< [s]
  double max_disp = 0;          ///< max disp [m]
  double t_max_disp = 0;        ///< [s]
  double final_force = 0;       ///< F(t_end) [N]
  double final_disp = 0;        ///< disp(t_end) [m]
  double final_force_rate = 0;  ///< dF/dt at t_end [N/s] (> 0: F still rising)
  double max_rotation = 0;      ///< max |joint angle| over the joints [rad]
  // The motion's figures (docs/model.md §9.2): nullopt when not reached in [0, t_end].
  std::optional<double> t_detect;  ///< reactive: detection time t_det [s]
  std::optional<double> t_react;   ///< reaction (braking) start t_r [s]; decel: 0
  std::optional<double> t_stop;    ///< the robot at rest: t_imp, t_s, last knot [s]
  double stop_depth = 0;           ///< max s over [0, t_end]: the depth reached [m]; a
                                   ///< robot with finite mass: s_s (the deepest s if it
                                   ///< never stopped)
  // A robot with finite mass (docs/model.md §11):
  double robot_mass = std::numeric_limits<double>::infinity();  ///< m_R [kg]; inf: prescribed
  double reached_depth = 0;        ///< max s over [0, t_end] [m] (prescribed: = stop_depth)
  double robot_speed_at_peak = 0;  ///< s' at t_peak_force [m/s]
  int switches = 0;    ///< mode switches (stick/slip, contact, robot stop, detection, braking)
  long steps = 0;      ///< accepted integration steps
  long rhs_evals = 0;  ///< right-hand-side evaluations
  // Energy bookkeeping (PMLA, when SimOptions::track_energy) [J]:
  double work_robot = 0;           ///< ∫ r F ω dt
  double kinetic = 0;              ///< ½ J ω² at t_end
  double dissipated_damper = 0;    ///< ∫ b ω² dt
  double dissipated_friction = 0;  ///< ∫ N ω dt
  // ... and of a robot with finite mass (PMLA, track_energy) [J]:
  double work_contact = 0;     ///< ∫ F ds: the robot's work on the arm
  double work_controller = 0;  ///< ∫ F_c ds: the controller's work on the robot
  double robot_kinetic = 0;    ///< ½ m_R s'² at t_end
};

/// A mode switch located during the simulation.
struct Event {
  enum class Kind : std::uint8_t {
    kRobotStop,
    kStickToSlip,
    kSlipToStick,
    kReversal,
    kContactLost,
    kContactRegained,
    kDetect,       ///< reactive: F reached F_det
    kBrakeStart,   ///< reactive: braking starts (t_r)
    kRetractFull,  ///< reactive retract: full retract speed reached (t_v)
    kKnot,         ///< profile: a knot (break point) passed
  };
  double t;  ///< [s]
  Kind kind;
  int joint;  ///< 0 (PMLA elbow / human shoulder) or 1 (human elbow); -1 for robot/contact
};
std::string_view EventKindName(Event::Kind k);

/// Result of Simulate(); lives in the SimData and is overwritten by the next call.
struct SimResult {
  SimStatus status = SimStatus::kOk;
  std::string message;  ///< empty when kOk; otherwise the cause and the time
  Metrics metrics;
  std::vector<Sample> samples;  ///< as SimOptions::sampling says
  std::vector<Event> events;    ///< every located switch, in time order
};

/// Per-thread data of a simulation (MuJoCo's mjData beside the shared mjModel): the result
/// with its sample and event buffers, which keep their capacity so that repeated
/// simulations do not allocate. The integrator's state lives on the stack during a call,
/// next to the model's constants, where the right-hand side reads it fastest. Not
/// shareable between threads; cheap to create.
class SimData {
 public:
  SimResult result;
  /// Results of batches (SimulateBatch) that a caller keeps here, with their buffers, for
  /// its next batch: a sweep's blocks of rows.
  std::vector<SimResult> batch;
};

/// Simulates one impact of `model` in `scenario`: the entry point. Never throws: a
/// numerical failure is a status, an invalid scenario or option gives kInvalidInput.
const SimResult& Simulate(const Model& model, const Scenario& scenario, const SimOptions& options,
                          SimData& data);

/// Simulate() of each scenarios[i] into results[i] (sizes equal), several scenarios at a
/// time: on one core the steps of up to four scenarios run interleaved, which uses the
/// core's parallelism one simulation's chain of stages leaves idle (a sweep's rows run
/// ≈ 1.2x faster). Each result is Simulate()'s bit for bit; the results keep their
/// buffers' capacity for the next call. Throws InputError when the two sizes differ;
/// otherwise never throws (a failed scenario is its result's status).
void SimulateBatch(const Model& model, std::span<const Scenario> scenarios,
                   const SimOptions& options, std::span<SimResult> results);

/// The same for parameters that change at every call (a fit's evaluations, a sweep over
/// parameters): builds the Model and maps its InputError to kInvalidInput, so that such
/// callers treat a rejected point as a status, as they treat a numerical failure.
const SimResult& Simulate(const ModelParams& params, const Scenario& scenario,
                          const SimOptions& options, SimData& data);

/// The one check of a robot motion, for every command that takes one (simulate, sweep
/// axes, synth, assess, limit): stop depth h in (0, kMaxStopDepth] m, deceleration a in
/// [kMinDeceleration, kMaxDeceleration] m/s^2, and the derived contact speed sqrt(2 a h)
/// and stop time sqrt(2 h / a) finite, the stop within kMaxEndTime. Empty when valid,
/// otherwise a one-line reason.
inline constexpr double kMinDeceleration = 1e-3;  ///< [m/s^2]
std::string ValidateDepthDecel(double depth, double decel);

/// Checks a scenario; empty string when valid, otherwise a one-line reason.
std::string ValidateScenario(const Scenario& scenario);

/// Simulate() with Sampling::At(times) (any other sampling in `options` is replaced),
/// the samples handed to `out` (swapped with the SimData's buffer, not copied; the
/// result's own samples are left empty): the form of callers that keep their own sample
/// buffer (fits, synthetic campaigns, co-simulation). `out` is cleared on failure.
const SimResult& SimulateAt(const ModelParams& params, const Scenario& scenario,
                            const SimOptions& options, SimData& data, std::span<const double> times,
                            std::vector<Sample>& out);

}  // namespace hrimpact
