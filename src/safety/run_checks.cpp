// Whether a simulated run can carry a verdict (truncated window, geometry) and whether it
// lies in the validated domain (assessment.hpp; docs/model.md §9.4). The one place that
// knows what "the robot has stopped" and "the arm has settled" mean for a motion.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "hrimpact/safety/assessment.hpp"

namespace hrimpact {

ValidatedDomain DomainOf(ModelKind kind) {
  // The experiments' grid (docs/model.md §5): PMLA h = 5..30 mm, human arm h = 10..30 mm,
  // a = 1..5 m/s^2; the contact speeds sqrt(2 a h) of its corners, rounded as §9.4 gives
  // them. Joint rotations stayed below 45 deg.
  ValidatedDomain d;
  d.depth_min = kind == ModelKind::kPmla ? 0.005 : 0.010;
  d.depth_max = 0.030;
  d.decel_min = 1.0;
  d.decel_max = 5.0;
  d.speed_min = kind == ModelKind::kPmla ? 0.10 : 0.14;
  d.speed_max = 0.55;
  d.rotation_max = std::numbers::pi / 4;
  return d;
}

namespace {

// Relative slack on the domain's edges: a grid value given as 5mm or 0.005 is inside.
constexpr double kEdgeSlack = 1e-9;

bool Outside(double v, double lo, double hi) {
  return v < lo * (1 - kEdgeSlack) || v > hi * (1 + kEdgeSlack);
}

// F counts as still rising when, continued at its rate at t_end for the settling
// allowance, it would raise the clamping force max(0, F) by more than 0.1 % of the peak
// force (at least 1 mN): the clamping force read at t_end would then understate the
// force the arm ends up taking. A pull creeping towards a smaller pull clamps nothing.
bool ForceRising(const Metrics& m) {
  const double scale = std::max(std::abs(m.peak_force), 1.0);
  const double later = m.final_force + m.final_force_rate * kSettlingTime;
  return std::max(0.0, later) - std::max(0.0, m.final_force) > 1e-3 * scale;
}

// Where a run lies on the validated grid: decel its stop depth, deceleration and contact
// speed; the other motions the depth they reached, their contact speed and (reactive)
// their braking (a profile's deceleration varies: not checked).
struct DomainPoint {
  double depth = 0, speed = 0;
  std::optional<double> decel;
};
DomainPoint PointOf(const Scenario& sc, const Metrics& m) {
  const RobotMotion& r = sc.robot;
  if (r.kind == MotionKind::kDecel) return {r.depth, r.ContactSpeed(), r.decel};
  DomainPoint p{m.stop_depth, r.ContactSpeed(), std::nullopt};
  if (r.kind == MotionKind::kReactive) p.decel = r.reactive.brake;
  return p;
}

}  // namespace

std::uint32_t RunFlags(ModelKind kind, const Scenario& sc, const Metrics& m) {
  std::uint32_t f = 0;
  // The robot's stop time as the simulation reports it (t_imp), so that a motion whose
  // stop is only known from the run is judged the same way; NaN: it never stopped (a
  // reactive robot that did not detect the contact moves on).
  if (!(m.t_imp <= sc.t_end * (1 + 1e-12))) f |= kRunRobotMoving;
  if (ForceRising(m)) f |= kRunForceRising;
  if (sc.robot.kind == MotionKind::kProfile && sc.robot.profile &&
      !(std::abs(ProfileEndSpeed(*sc.robot.profile)) <= kProfileRestSpeed))
    f |= kRunProfileMoving;
  if (!(m.max_rotation <= kMaxGeometricRotation)) f |= kRunBadGeometry;
  const ValidatedDomain d = DomainOf(kind);
  const DomainPoint p = PointOf(sc, m);
  if (Outside(p.depth, d.depth_min, d.depth_max)) f |= kRunDepthOutside;
  if (p.decel && Outside(*p.decel, d.decel_min, d.decel_max)) f |= kRunDecelOutside;
  if (Outside(p.speed, d.speed_min, d.speed_max)) f |= kRunSpeedOutside;
  if (m.max_rotation > d.rotation_max) f |= kRunRotationOutside;
  if (sc.robot.finite_mass()) f |= kRunRobotBody;  // docs/model.md §11's checks
  return f;
}

namespace {

std::string RangeText(std::string_view what, double v, double lo, double hi, double scale,
                      std::string_view unit) {
  return fmt::format("{} {:.4g} {} {} the validated {:.4g} {}", what, v * scale, unit,
                     v < lo ? "is below" : "exceeds", (v < lo ? lo : hi) * scale, unit);
}

}  // namespace

RunChecks CheckRun(ModelKind kind, const Scenario& sc, const Metrics& m) {
  RunChecks c;
  c.flags = RunFlags(kind, sc, m);
  if ((c.flags & kRunRobotMoving) && !std::isfinite(m.t_imp))
    c.invalid.push_back(fmt::format(
        "truncated window: the robot is still moving at the window's end, {:.4g} s (it never "
        "stopped: the contact was not detected)",
        sc.t_end));
  else if (c.flags & kRunRobotMoving)
    c.invalid.push_back(fmt::format(
        "truncated window: the robot is still moving at the window's end, {:.4g} s (it stops at "
        "{:.4g} s); a window of t_end >= {:.4g} s reaches the stop and the settling",
        sc.t_end, m.t_imp, m.t_imp + kSettlingTime));
  if (c.flags & kRunProfileMoving)
    c.invalid.push_back(fmt::format(
        "truncated profile: the robot still moves at its last knot (about {:.4g} m/s at t = {:.4g} "
        "s, more than {:g} m/s): the log ends before the robot stops, so the impact's end is not "
        "in it",
        ProfileEndSpeed(*sc.robot.profile), sc.robot.profile->t.back(), kProfileRestSpeed));
  if (c.flags & kRunForceRising)
    c.invalid.push_back(fmt::format(
        "truncated window: the contact force is still rising at the window's end, {:.4g} s ({:.4g} "
        "N at {:.4g} N/s); a longer window (t_end) is needed",
        sc.t_end, m.final_force, m.final_force_rate));
  if (c.flags & kRunBadGeometry)
    c.invalid.push_back(fmt::format(
        "joint rotation {:.4g} deg exceeds 90 deg: the impact leaves the models' geometry",
        m.max_rotation * 180 / std::numbers::pi));
  const ValidatedDomain d = DomainOf(kind);
  const DomainPoint p = PointOf(sc, m);
  const bool decel = sc.robot.kind == MotionKind::kDecel;
  if (c.flags & kRunDepthOutside)
    c.domain.push_back(RangeText(decel ? "stop depth" : "reached depth", p.depth, d.depth_min,
                                 d.depth_max, 1e3, "mm"));
  if (c.flags & kRunDecelOutside)
    c.domain.push_back(RangeText(decel ? "deceleration" : "braking", *p.decel, d.decel_min,
                                 d.decel_max, 1, "m/s^2"));
  if (c.flags & kRunSpeedOutside)
    c.domain.push_back(RangeText("contact speed", p.speed, d.speed_min, d.speed_max, 1, "m/s"));
  if (c.flags & kRunRotationOutside)
    c.domain.push_back(fmt::format("joint rotation {:.3g} deg exceeds 45 deg",
                                   m.max_rotation * 180 / std::numbers::pi));
  if (c.flags & kRunRobotBody)
    c.domain.push_back(fmt::format(
        "a robot of effective mass {:g} kg: the paper validated the models with a prescribed "
        "robot motion",
        sc.robot.robot_mass));
  return c;
}

}  // namespace hrimpact
