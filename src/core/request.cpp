// The request layer (include/hrimpact/core/request.hpp): typed requests to scenarios, the
// default window and the physical plausibility of every requested quantity.
#include "hrimpact/core/request.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hrimpact/util/error.hpp"

namespace hrimpact {

namespace {

// A given quantity: finite, > 0 (or >= 0 when zero_ok) and at most `max` [unit].
double Bounded(const char* field, double v, double max, const char* unit, bool zero_ok = false) {
  if (!std::isfinite(v) || v < 0 || (v == 0 && !zero_ok))
    throw InputError(fmt::format("{}: must be a finite number {} 0 {} (got {})", field,
                                 zero_ok ? ">=" : ">", unit, v));
  if (v > max)
    throw InputError(
        fmt::format("{}: {:g} {} is implausible (at most {:g} {})", field, v, unit, max, unit));
  return v;
}

void Refuse(const char* field, bool given, MotionKind kind) {
  if (given)
    throw InputError(fmt::format("{}: not used by motion {}", field, MotionKindName(kind)));
}

template <class T>
const T& Required(const char* field, const std::optional<T>& v, std::string_view by) {
  if (!v) throw InputError(fmt::format("{}: required by {}", field, by));
  return *v;
}

RobotMotion ResolveDecel(const MotionSpec& m) {
  Refuse("detect_force", m.detect_force.has_value(), m.kind);
  Refuse("latency", m.latency.has_value(), m.kind);
  Refuse("brake", m.brake.has_value(), m.kind);
  Refuse("after", m.after.has_value() && *m.after != AfterStop::kHold, m.kind);
  Refuse("retract_speed", m.retract_speed.has_value(), m.kind);
  Refuse("profile", m.profile != nullptr, m.kind);
  const double a =
      Bounded("decel", Required("decel", m.decel, "motion decel"), kMaxDeceleration, "m/s^2");
  if (a < kMinDeceleration)
    throw InputError(fmt::format("decel: {:g} m/s^2 is below {:g} m/s^2", a, kMinDeceleration));
  if (m.depth && m.speed) throw InputError("depth: give the stop depth or the speed, not both");
  if (!m.depth && !m.speed) throw InputError("depth: required by motion decel (or speed)");
  double h;
  if (m.depth) {
    h = Bounded("depth", *m.depth, kMaxStopDepth, "m");
  } else {
    const double v = Bounded("speed", *m.speed, kMaxSpeed, "m/s");
    h = v * v / (2 * a);
    if (!(h > 0 && h <= kMaxStopDepth))
      throw InputError(
          fmt::format("speed: {:g} m/s at {:g} m/s^2 stops at {:g} m, implausible (at most {:g} m)",
                      v, a, h, kMaxStopDepth));
  }
  if (std::string why = ValidateDepthDecel(h, a); !why.empty())
    throw InputError(fmt::format("{}: {}", m.depth ? "depth" : "speed", why));
  return RobotMotion::Decel(h, a);
}

RobotMotion ResolveReactive(const MotionSpec& m) {
  Refuse("depth", m.depth.has_value(), m.kind);
  Refuse("decel", m.decel.has_value(), m.kind);
  Refuse("profile", m.profile != nullptr, m.kind);
  constexpr std::string_view kBy = "motion reactive";
  ReactiveParams r;
  r.speed = Bounded("speed", Required("speed", m.speed, kBy), kMaxSpeed, "m/s");
  r.detect_force =
      Bounded("detect_force", Required("detect_force", m.detect_force, kBy), kMaxDetectForce, "N");
  r.latency = m.latency ? Bounded("latency", *m.latency, kMaxLatency, "s", true) : 0.0;
  r.brake = Bounded("brake", Required("brake", m.brake, kBy), kMaxDeceleration, "m/s^2");
  r.after = m.after.value_or(AfterStop::kHold);
  if (r.after == AfterStop::kRetract)
    r.retract_speed =
        Bounded("retract_speed", Required("retract_speed", m.retract_speed, "after retract"),
                kMaxSpeed, "m/s");
  else if (m.retract_speed)
    throw InputError("retract_speed: only with after retract");
  const RobotMotion motion = RobotMotion::Reactive(r);
  if (std::string why = motion.Validate(); !why.empty())
    throw InputError(fmt::format("motion: {}", why));
  return motion;
}

RobotMotion ResolveProfile(const MotionSpec& m) {
  Refuse("depth", m.depth.has_value(), m.kind);
  Refuse("decel", m.decel.has_value(), m.kind);
  Refuse("speed", m.speed.has_value(), m.kind);
  Refuse("detect_force", m.detect_force.has_value(), m.kind);
  Refuse("latency", m.latency.has_value(), m.kind);
  Refuse("brake", m.brake.has_value(), m.kind);
  Refuse("after", m.after.has_value() && *m.after != AfterStop::kHold, m.kind);
  Refuse("retract_speed", m.retract_speed.has_value(), m.kind);
  if (!m.profile) throw InputError("profile: required by motion profile");
  if (std::string why = ProfileKnotsProblem(*m.profile); !why.empty())
    throw InputError(fmt::format("profile: {}", why));
  RobotMotion motion;
  motion.kind = MotionKind::kProfile;
  motion.profile = m.profile;
  return motion;
}

RobotMotion ResolveKind(const MotionSpec& spec) {
  switch (spec.kind) {
    case MotionKind::kDecel:
      return ResolveDecel(spec);
    case MotionKind::kReactive:
      return ResolveReactive(spec);
    case MotionKind::kProfile:
      return ResolveProfile(spec);
  }
  throw InputError("motion: unknown motion kind");
}

}  // namespace

RobotMotion ResolveMotion(const MotionSpec& spec) {
  return WithRobotBody(ResolveKind(spec), spec.robot_mass, spec.drive_force);
}

RobotMotion WithRobotBody(RobotMotion motion, std::optional<double> robot_mass,
                          std::optional<double> drive_force) {
  if (!robot_mass && !drive_force) return motion;
  if (robot_mass) motion.robot_mass = *robot_mass;
  if (drive_force) motion.drive_force = *drive_force;
  // The motion's own Validate is the one place of these ranges and of the motions that
  // refuse a finite mass; its reason begins with the field's name ("robot_mass must be
  // > 0 kg"), written here as the request layer's "robot_mass: must be > 0 kg".
  std::string why = motion.Validate();
  if (why.empty()) return motion;
  for (std::string_view field : {"robot_mass", "drive_force"})
    if (why.starts_with(field) && why.size() > field.size() && why[field.size()] == ' ') {
      why.insert(field.size(), ":");
      break;
    }
  throw InputError(why);
}

Scenario Resolve(const ScenarioSpec& spec) {
  Scenario sc;
  sc.robot = ResolveMotion(spec.motion);
  sc.contact = spec.contact;
  if (spec.t_end) {
    const double t = *spec.t_end;
    if (!(std::isfinite(t) && t > 0))
      throw InputError(fmt::format("t_end: must be a finite time > 0 s (got {})", t));
    if (t > kMaxEndTime)
      throw InputError(fmt::format("t_end: {:g} s is longer than {:g} s", t, kMaxEndTime));
    sc.t_end = t;
  } else {
    sc.t_end = SettledEndTime(sc.robot);
  }
  return sc;
}

double SettledEndTime(const RobotMotion& motion) {
  if (motion.kind != MotionKind::kReactive) return motion.StopTime() + kSettlingTime;
  // The stop depends on the detection: allow it kDetectionWindow, then the latency, the
  // braking (and a retract's ramp) and the settling. A run that has not stopped by then
  // is reported truncated, never judged.
  const ReactiveParams& r = motion.reactive;
  double t = kDetectionWindow + r.latency + r.speed / r.brake + kSettlingTime;
  if (r.after == AfterStop::kRetract) t += r.retract_speed / r.brake;
  return t;
}

double ProfileEndSpeed(const ProfileKnots& k) {
  const std::size_t n = k.t.size();
  // A given v_n is the log's; a derived one (§9.3's last difference) is not an estimate
  // of the speed at t_n (half the last interval's speed change off for a braking robot).
  const double v = n && k.v_given ? k.v.back() : 0.0;
  if (n < 2) return v;
  // The end slope of the interpolating quadratic through the last three knots (the last
  // two for a 2-knot log): exact for a robot braking uniformly to rest at t_n, and the
  // robot's speed for a log cut off while it still moves.
  double est;
  const double t2 = k.t[n - 1], s2 = k.s[n - 1], t1 = k.t[n - 2], s1 = k.s[n - 2];
  if (n == 2) {
    est = (s2 - s1) / (t2 - t1);
  } else {
    const double t0 = k.t[n - 3], s0 = k.s[n - 3];
    const double d21 = (s2 - s1) / (t2 - t1), d10 = (s1 - s0) / (t1 - t0);
    const double c = (d21 - d10) / (t2 - t0);  // second divided difference
    est = d21 + c * (t2 - t1);
  }
  return std::abs(est) > std::abs(v) ? est : v;
}

}  // namespace hrimpact
