// The request layer: what every front-end (the CLI, Python, the browser page, the FMU)
// asks for, as typed values in SI units, and the one place that turns it into a
// Scenario with its default window. Front-ends map their own conventions (flags, keyword
// arguments, JSON fields, FMU variables) onto these fields and nothing else; an error
// names the field ("speed: must be > 0 (got -1)"), which each front-end renames to its
// own spelling (the CLI's FieldsToFlags: speed -> --speed).
//
//   hrimpact::ScenarioSpec spec;
//   spec.motion.kind = hrimpact::MotionKind::kReactive;
//   spec.motion.speed = 0.25;  spec.motion.detect_force = 50;  spec.motion.brake = 5;
//   const hrimpact::Scenario sc = hrimpact::Resolve(spec);   // t_end: the settled window
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "hrimpact/core/motion.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact {

/// A robot motion as requested: each quantity optional (not given). Field names (the
/// names errors use) are the member names; `kind` is the field "motion".
struct MotionSpec {
  MotionKind kind = MotionKind::kDecel;
  std::optional<double> depth;          ///< decel: stop depth h [m]
  std::optional<double> decel;          ///< decel: deceleration a [m/s^2]
  std::optional<double> speed;          ///< decel: contact speed instead of depth (h = v²/2a);
                                        ///< reactive: the contact speed v [m/s]
  std::optional<double> detect_force;   ///< reactive: F_det [N] (required)
  std::optional<double> latency;        ///< reactive: t_lat [s] (default 0)
  std::optional<double> brake;          ///< reactive: a_b [m/s^2] (required)
  std::optional<AfterStop> after;       ///< reactive: hold (default) | retract
  std::optional<double> retract_speed;  ///< reactive retract: v_ret [m/s] (required by retract)
  std::shared_ptr<const ProfileKnots> profile;  ///< profile: the knots (required)
  /// decel, reactive (hold): the robot effective mass m_R [kg] (docs/model.md §11; > 0);
  /// not given: the prescribed motion (profile and retract refuse it).
  std::optional<double> robot_mass;
  /// With robot_mass: phase A's controller force F_drive [N] (>= 0, default 0: coasting).
  std::optional<double> drive_force;
};

/// A scenario as requested: the motion, the contact law and the window.
struct ScenarioSpec {
  MotionSpec motion;
  Contact contact = Contact::kBilateral;
  /// End time [s]; nullopt: the motion's settled window (SettledEndTime), the default of
  /// every front-end.
  std::optional<double> t_end;
};

/// The motion of a request: every field given is checked (finite, within its physical
/// range: speeds <= kMaxSpeed, depths <= kMaxStopDepth, ...), a field the motion does
/// not use is refused ("brake: not used by motion decel"), a required one missing is
/// refused ("detect_force: required by motion reactive"); robot_mass and drive_force by
/// RobotMotion::Validate's checks ("robot_mass: a profile motion is prescribed ...").
/// Throws InputError naming the field.
RobotMotion ResolveMotion(const MotionSpec& spec);

/// `motion` (valid) with a request's robot body: robot_mass and drive_force (nullopt: the
/// motion's own), checked as ResolveMotion checks them. Throws InputError naming the field
/// ("robot_mass: must be > 0 kg ...", "drive_force: needs a finite robot_mass ...").
RobotMotion WithRobotBody(RobotMotion motion, std::optional<double> robot_mass,
                          std::optional<double> drive_force);

/// The scenario of a request: ResolveMotion, and t_end checked (0 < t_end <=
/// kMaxEndTime) or, when not given, SettledEndTime of the motion. Throws InputError.
Scenario Resolve(const ScenarioSpec& spec);

/// Allowance after the robot stops for the arm to settle [s]: the window a front-end
/// uses when none is given ends this long after the robot's stop.
inline constexpr double kSettlingTime = 0.5;

/// Time a reactive robot is given to detect the contact before the window ends [s] (it
/// may never detect it: the run is then truncated, never judged).
inline constexpr double kDetectionWindow = 0.5;

/// The default window of a motion [s]: the robot's stop + kSettlingTime (0.62 s for the
/// paper's 20 mm at 3 m/s^2); reactive: kDetectionWindow + latency + braking (+ a
/// retract's ramp) + kSettlingTime. The same for every front-end and every command.
double SettledEndTime(const RobotMotion& motion);

/// A profile whose last knot still moves: the estimated speed at t_n [m/s] (the end slope
/// of the quadratic through the last three knots, or the log's own v_n when it has a v
/// column and that is larger in magnitude; a log that is cut off mid-motion). Above
/// kProfileRestSpeed the run is truncated (the robot's stop is not in the log).
inline constexpr double kProfileRestSpeed = 5e-3;  ///< [m/s]
double ProfileEndSpeed(const ProfileKnots& knots);

}  // namespace hrimpact
