// Robot end-effector motions (docs/model.md §1, §9): `decel` (the paper's), `reactive`
// (approach, detect at a force threshold, latency, brake, hold or retract) and `profile`
// (cubic Hermite through logged knots). The engine asks a motion for s, s', s'' on its
// current cubic piece and for its break points (where s'' jumps: the integrator restarts
// there); only `reactive` depends on the arm, through its detection event.
//
//   hrimpact::Scenario sc{.robot = {.depth = 0.02, .decel = 3.0}};          // decel
//   sc.robot = hrimpact::RobotMotion::Reactive({.speed = 0.25, .detect_force = 50,
//                                               .latency = 0.01, .brake = 5.0});
//   sc.robot = hrimpact::RobotMotion::Profile(hrimpact::LoadProfileCsv("log.csv"));
//
// A decel or reactive motion may carry a finite robot effective mass (docs/model.md §11):
// then s and s' are states, the arm slows the robot and the track gives the controller's
// force instead of s(t):
//
//   sc.robot.robot_mass = 10.0;  // [kg]; +inf (the default): the prescribed motion
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hrimpact {

/// Plausibility limits of a scenario: beyond them an input is a mistake (a unit slip),
/// not an impact on a forearm. The models are validated only to 30 mm and 5 m/s².
inline constexpr double kMaxStopDepth = 1.0;       ///< [m]
inline constexpr double kMaxDeceleration = 1.0e4;  ///< [m/s^2] (1000 g)
inline constexpr double kMaxEndTime = 100.0;       ///< [s]
inline constexpr double kMaxSpeed = 10.0;          ///< [m/s] contact / retract speed
inline constexpr double kMaxDetectForce = 1.0e5;   ///< [N]
inline constexpr double kMaxLatency = 10.0;        ///< [s]
inline constexpr double kMinKnotSpacing = 1e-6;    ///< [s] between a profile's knots
inline constexpr double kMaxRobotMass = 1.0e12;    ///< [kg] (1e9 kg: the prescribed limit)

enum class MotionKind : std::uint8_t { kDecel, kReactive, kProfile };
/// "decel" / "reactive" / "profile".
std::string_view MotionKindName(MotionKind k);
std::optional<MotionKind> ParseMotionKind(std::string_view name);

/// What a `reactive` robot does once braked to rest.
enum class AfterStop : std::uint8_t { kHold, kRetract };
/// "hold" / "retract".
std::string_view AfterStopName(AfterStop a);
std::optional<AfterStop> ParseAfterStop(std::string_view name);

/// Parameters of the `reactive` motion (docs/model.md §9.2).
struct ReactiveParams {
  double speed = 0.25;         ///< contact speed v [m/s], > 0
  double detect_force = 50.0;  ///< detection threshold F_det [N], > 0
  double latency = 0.0;        ///< t_lat [s], >= 0
  double brake = 3.0;          ///< braking deceleration a_b [m/s^2], > 0
  AfterStop after = AfterStop::kHold;
  double retract_speed = 0.1;  ///< v_ret [m/s], > 0 (used by kRetract)
};

/// The knots of a `profile` motion (docs/model.md §9.3), validated: t strictly
/// increasing from t_0 = 0, s_0 = 0, at least 2 knots; `v` holds the knot speeds (the
/// file's column, or §9.3's finite differences when it had none).
struct ProfileKnots {
  std::vector<double> t, s, v;
  bool v_given = false;  ///< the speeds came from a `v` column
};

/// Builds validated knots; `v` empty: §9.3's finite-difference speeds. Throws InputError
/// "<what>: row N: reason" (what names the source) on fewer than 2 knots, t_0 != 0,
/// s_0 != 0, non-increasing t, non-finite values or mismatched lengths, and on knots no
/// robot can follow: |s| > kMaxStopDepth, |v| > kMaxSpeed (given, or between two knots),
/// knots closer than kMinKnotSpacing, t beyond kMaxEndTime.
ProfileKnots MakeProfileKnots(std::vector<double> t, std::vector<double> s,
                              std::vector<double> v = {}, std::string_view what = "profile");

/// The first problem of knots built otherwise than by MakeProfileKnots, as "row N:
/// reason" (the same checks); empty when none.
std::string ProfileKnotsProblem(const ProfileKnots& knots);

/// How a profile CSV's columns map onto t, s, v (like a campaign's channels): the column
/// names and the factors to SI (e.g. s in mm: s_scale = 1e-3). v_column empty: look for
/// a column "v" and use it when present.
struct ProfileColumns {
  std::string t_column = "t", s_column = "s", v_column;
  double t_scale = 1.0, s_scale = 1.0, v_scale = 1.0;
};

/// Reads a profile CSV (header row naming the columns). Throws InputError
/// "FILE:LINE:COL: reason" on a missing column, a malformed or non-finite number,
/// non-increasing t, t_0 != 0, s_0 != 0, a knot beyond kMaxEndTime or fewer than 2 rows;
/// "FILE: v_scale: ..." for a v_scale other than 1 without a v column.
ProfileKnots LoadProfileCsv(const std::string& path, const ProfileColumns& columns = {});
/// Same, from text; `source_name` is used as FILE in the messages.
ProfileKnots ParseProfileCsv(std::string_view text, std::string_view source_name,
                             const ProfileColumns& columns = {});

/// One cubic piece of a motion, s(t) = c0 + c1 τ + c2 τ² + c3 τ³ with τ = t - t0.
struct MotionSegment {
  double t0 = 0, c0 = 0, c1 = 0, c2 = 0, c3 = 0;

  void Eval(double t, double& s, double& sd, double& sdd) const {
    const double tau = t - t0;
    s = c0 + c1 * tau + (c2 + c3 * tau) * tau * tau;
    sd = c1 + (2 * c2 + 3 * c3 * tau) * tau;
    sdd = 2 * c2 + 6 * c3 * tau;
  }
  /// The cubic Hermite of docs/model.md §9.3 between (t_i, s_i, v_i) and
  /// (t_i1, s_i1, v_i1) (t_i1 > t_i), in this power form.
  static MotionSegment Hermite(double t_i, double s_i, double v_i, double t_i1, double s_i1,
                               double v_i1);
  /// max s(t) over [a, b] (the ends and the interior stationary points).
  double MaxOn(double a, double b) const;
  /// Constant speed v from (t0, s0).
  static MotionSegment Ramp(double t0, double s0, double v) { return {t0, s0, v, 0, 0}; }
};

/// The robot's motion; a value type, cheap to copy (a profile's knots are shared,
/// immutable). Default: `decel`. `{.depth = h, .decel = a}` builds a decel motion.
struct RobotMotion {
  MotionKind kind = MotionKind::kDecel;
  double depth = 0.02;  ///< decel: stop depth h [m], > 0
  double decel = 3.0;   ///< decel: deceleration a [m/s^2], > 0
  ReactiveParams reactive{};
  std::shared_ptr<const ProfileKnots> profile;  ///< kProfile: the knots
  /// Robot effective mass m_R [kg] along the impact line (docs/model.md §11), > 0:
  /// +inf (the default) prescribes the motion; finite (decel, reactive with hold), the
  /// robot is a body, m_R s'' = F_c - F.
  double robot_mass = std::numeric_limits<double>::infinity();
  /// Phase A's controller force F_drive [N] (>= 0; finite robot_mass only): before the
  /// reaction the controller pushes with it (0: the robot coasts).
  double drive_force = 0.0;

  bool finite_mass() const { return std::isfinite(robot_mass); }

  static RobotMotion Decel(double depth, double decel) {
    RobotMotion m;
    m.depth = depth;
    m.decel = decel;
    return m;
  }
  static RobotMotion Reactive(const ReactiveParams& r) {
    RobotMotion m;
    m.kind = MotionKind::kReactive;
    m.reactive = r;
    return m;
  }
  static RobotMotion Profile(ProfileKnots knots) {
    RobotMotion m;
    m.kind = MotionKind::kProfile;
    m.profile = std::make_shared<const ProfileKnots>(std::move(knots));
    return m;
  }

  /// Contact speed s'(0) [m/s]: sqrt(2 a h) (decel), v (reactive), v_0 (profile).
  double ContactSpeed() const;
  /// Time the robot comes to rest for good [s]: t_imp = sqrt(2 h / a) (decel), the last
  /// knot t_n (profile); reactive: +inf (it depends on the detection; see MotionTrack).
  /// With a finite robot mass: the unloaded robot's (decel: a bound for a contact force
  /// that only pushes).
  double StopTime() const;
  /// Position s(t) and speed s'(t) of an arm-independent motion (decel, profile; for
  /// reactive: as if never detected, the approach s = v t); the unloaded robot's with a
  /// finite robot mass (the simulation's samples carry the robot's actual s and s').
  double Position(double t) const;
  double Speed(double t) const;
  /// Empty when valid, otherwise a one-line reason naming the parameter.
  std::string Validate() const;
};

/// What happened at a break point of a motion (the events of its track).
enum class MotionEvent : std::uint8_t {
  kNone,
  kRobotStop,    ///< decel t_imp, reactive t_s: s' reaches 0
  kDetect,       ///< reactive: F reached F_det
  kBrakeStart,   ///< reactive: t_r = t_det + t_lat
  kRetractFull,  ///< reactive retract: t_v, full retract speed reached
  kKnot,         ///< profile: a knot passed (the last one: the robot holds s_n)
};

/// A motion as it unfolds in one simulation: its current cubic piece, its next break
/// point and (reactive) the detection state. Trivially copyable (a profile is referenced,
/// not owned: the RobotMotion must outlive the track). The engine restarts the
/// integrator at every break.
class MotionTrack {
 public:
  MotionTrack() = default;
  /// At t = 0, on the first piece.
  explicit MotionTrack(const RobotMotion& m);
  /// A driven track (real-time session): one piece set from outside, no breaks.
  static MotionTrack Driven(const MotionSegment& seg);
  /// The next driven piece, from seg.t0 (where the current one ends) on; the track keeps
  /// no break point (t_end is not one): the session ends its steps at the tick's end and
  /// restarts the integrator only when `seg` is not the current cubic continued.
  void SetDriven(const MotionSegment& seg, double t_end);

  const MotionSegment& segment() const { return seg_; }
  void Eval(double t, double& s, double& sd, double& sdd) const { seg_.Eval(t, s, sd, sdd); }
  /// Time of the next break point; +inf when none.
  double next_break() const { return next_; }
  /// Break witness: > 0 before the next break, <= 0 at/after it (+1 when none).
  double BreakWitness(double t) const { return next_ == kNever ? 1.0 : next_ - t; }
  /// Moves onto the piece after the break at t; returns what happened there.
  MotionEvent Advance(double t);

  /// Reactive, before detection: the threshold F_det [N]; otherwise none.
  bool detect_armed() const { return detect_armed_; }
  double detect_force() const { return f_det_; }
  /// Detection witness for force f: F_det - f while armed (+1 otherwise).
  double DetectWitness(double f) const { return detect_armed_ ? f_det_ - f : 1.0; }
  /// Reactive: the detection at t; schedules t_r = t + t_lat as the next break.
  void Detect(double t);

  /// The depth reached: max s over [0, t] (t within the current piece). With a finite
  /// robot mass: the deepest s noted (NoteDepth), the model adds the state at t.
  double MaxDepth(double t) const;

  // A robot with finite mass (docs/model.md §11): s and s' are the model's states; the
  // track holds the controller's phase (A approach, B braking, C held) and force, and the
  // robot's speed witness. Detection and the reaction time t_r are the reactive track's.
  bool free() const { return free_; }
  /// s'(0) [m/s] of a decel or reactive motion.
  double contact_speed() const { return v_; }
  double inv_mass() const { return inv_m_; }
  /// F_c [N]: F_drive in phase A, -σ m_R a_b in phase B, 0 while held.
  double controller_force() const { return fc_; }
  /// dir s': positive while the robot moves in direction dir (phase A: the last one,
  /// phase B: σ); its zero is a turn (phase A) or the stop (phase B). +1 when held or
  /// prescribed.
  double SpeedWitness(double sd) const { return free_ && !at_rest_ ? dir_ * sd : 1.0; }
  /// s' reached 0 at t with the robot at s. Phase B: the stop t_s, held at s_s = s from
  /// now (kRobotStop). Phase A: a turn, no event (kNone); a forward motion's end is
  /// noted as a depth reached.
  MotionEvent SpeedZero(double t, double s);
  /// Phase B begun (t_r; decel: t = 0) with σ not yet known: the model gives s'(t_r).
  bool brake_pending() const { return brake_pending_; }
  /// σ = sgn s'(t_r) sets the brakes' force -σ m_R a_b; with s'(t_r) = 0 the robot is
  /// held at once (t_s = t_r, returns kRobotStop), otherwise kNone.
  MotionEvent BeginBraking(double t, double s, double sd);
  /// A depth the robot reached (its deepest is the reported depth).
  void NoteDepth(double s) { s_max_ = std::max(s_max_, s); }
  /// Held: s_s [m].
  double held_depth() const { return s_s_; }

  /// s stays constant for all later time (held at rest).
  bool at_rest() const { return at_rest_; }

  /// Every time of the track less `dt` (a real-time session moving its clock's origin).
  void ShiftTime(double dt) {
    seg_.t0 -= dt;
    if (next_ != kNever) next_ -= dt;
    t_det_ -= dt;
    t_r_ -= dt;
    t_s_ -= dt;
  }

  /// Figures of the motion so far (NaN when not (yet) reached).
  double t_detect() const { return t_det_; }
  double t_react() const { return t_r_; }
  double t_stop() const { return t_s_; }

 private:
  static constexpr double kNever = std::numeric_limits<double>::infinity();
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  void InitFree(const RobotMotion& m);
  MotionSegment seg_{};
  double next_ = kNever;
  MotionKind kind_ = MotionKind::kDecel;
  int phase_ = 0;  // decel: 0 braking, 1 stopped; reactive: 0 A, 1 B, 2 C, 3 D; profile: knot
  bool detect_armed_ = false, at_rest_ = false, retract_ = false, driven_ = false;
  double f_det_ = 0, v_ = 0, a_ = 0, t_lat_ = 0, v_ret_ = 0, h_ = 0;
  double t_det_ = kNaN, t_r_ = kNaN, t_s_ = kNaN;
  double s_max_ = 0;  // max s over the pieces before the current one
  // Finite robot mass: 1/m_R, m_R a_b, F_drive, F_c, the direction of motion, s_s.
  bool free_ = false, brake_pending_ = false;
  double inv_m_ = 0, m_brake_ = 0, f_drive_ = 0, fc_ = 0, dir_ = 1, s_s_ = kNaN;
  const ProfileKnots* knots_ = nullptr;
};

}  // namespace hrimpact
