#include "motion_flags.hpp"

#include <fmt/format.h>

#include "cli_common.hpp"
#include "hrimpact/core/error.hpp"
#include "hrimpact/core/units.hpp"

namespace hrimpact::cli {

void AddMotionFlags(CLI::App* cmd, MotionArgs& a) {
  cmd->add_option("--motion", a.motion, "decel (default, the paper's) | reactive | profile");
  cmd->add_option("--detect-force", a.detect_force,
                  "reactive: detection threshold F_det (100N, 0.1kN or 100 [N])");
  cmd->add_option("--latency", a.latency, "reactive: reaction latency (10ms or 0.01 [s])");
  cmd->add_option("--brake", a.brake, "reactive: braking deceleration a_b [m/s^2]");
  cmd->add_option("--after", a.after, "reactive: after the stop, hold (default) | retract");
  cmd->add_option("--retract-speed", a.retract_speed,
                  "reactive retract: retract speed (100mm/s or 0.1 [m/s])");
  cmd->add_option("--profile", a.profile,
                  "profile: CSV with columns t [s], s [m] and optionally v [m/s]");
}

namespace {
double Positive(const std::string& text, Quantity q, const std::string& flag) {
  if (text.empty()) throw InputError(fmt::format("{}: required by --motion reactive", flag));
  return RequirePositive(ParseQuantity(text, q, flag), flag);
}
}  // namespace

ReactiveParams ParseReactiveFlags(const MotionArgs& a) {
  ReactiveParams r;
  r.speed = Positive(a.speed, Quantity::kSpeed, "--speed");
  r.detect_force = Positive(a.detect_force, Quantity::kForce, "--detect-force");
  r.latency = a.latency.empty() ? 0.0 : ParseQuantity(a.latency, Quantity::kTime, "--latency");
  if (r.latency < 0) throw InputError(fmt::format("--latency: must be >= 0 (got {})", r.latency));
  r.brake = Positive(a.brake, Quantity::kAcceleration, "--brake");
  const auto after = ParseAfterStop(a.after);
  if (!after) throw InputError(fmt::format("--after: '{}' is not hold or retract", a.after));
  r.after = *after;
  if (r.after == AfterStop::kRetract)
    r.retract_speed = a.retract_speed.empty()
                          ? throw InputError("--retract-speed: required by --after retract")
                          : Positive(a.retract_speed, Quantity::kSpeed, "--retract-speed");
  else if (!a.retract_speed.empty())
    throw InputError("--retract-speed: only with --after retract");
  const RobotMotion m = RobotMotion::Reactive(r);
  if (std::string why = m.Validate(); !why.empty()) throw InputError(why);
  return r;
}

RobotMotion ParseMotionFlags(const MotionArgs& a, const std::string& depth,
                             const std::string& decel, std::optional<ProfileKnots> knots) {
  const auto kind = ParseMotionKind(a.motion);
  if (!kind)
    throw InputError(fmt::format(
        "--motion: unknown motion '{}' (expected decel, reactive or profile)", a.motion));
  auto refuse = [&](const std::string& text, const char* flag) {
    if (!text.empty()) throw InputError(fmt::format("{}: not used by --motion {}", flag, a.motion));
  };
  if (*kind != MotionKind::kReactive) {
    refuse(a.detect_force, "--detect-force");
    refuse(a.latency, "--latency");
    refuse(a.brake, "--brake");
    refuse(a.retract_speed, "--retract-speed");
    if (a.after != "hold") refuse(a.after, "--after");
  }
  if (*kind != MotionKind::kProfile) refuse(a.profile, "--profile");
  switch (*kind) {
    case MotionKind::kDecel: {
      if (decel.empty()) throw InputError("--decel is required (by --motion decel)");
      const double acc = ParseDecel(decel, "--decel");
      return RobotMotion::Decel(ResolveDepth(depth, a.speed, acc), acc);
    }
    case MotionKind::kReactive:
      refuse(depth, "--depth");
      refuse(decel, "--decel");
      return RobotMotion::Reactive(ParseReactiveFlags(a));
    case MotionKind::kProfile:
      refuse(depth, "--depth");
      refuse(decel, "--decel");
      refuse(a.speed, "--speed");
      if (a.profile.empty()) throw InputError("--profile: required by --motion profile");
      return RobotMotion::Profile(knots ? std::move(*knots) : LoadProfileCsv(a.profile));
  }
  throw InputError("--motion: unknown motion");
}

void AddMotionAxes(const MotionArgs& m, const std::string& depth, const std::string& decel,
                   ModelKind kind, bool random, SweepPlan& plan) {
  const auto motion = ParseMotionKind(m.motion);
  if (!motion || *motion == MotionKind::kProfile)
    throw InputError(fmt::format("--motion: '{}' cannot be swept (decel or reactive)", m.motion));
  if (!m.profile.empty())
    throw InputError(fmt::format("--profile: not used by --motion {}", m.motion));
  auto axis = [&](const char* name, const std::string& text, const char* flag, bool required) {
    if (text.empty()) {
      if (required) throw InputError(fmt::format("{}: required by --motion {}", flag, m.motion));
      return;
    }
    plan.axes.push_back(ParseSweepAxis(name, text, kind, random, flag));
  };
  if (*motion == MotionKind::kDecel) {
    for (const auto& [text, flag] : {std::pair{&m.detect_force, "--detect-force"},
                                     {&m.latency, "--latency"},
                                     {&m.brake, "--brake"},
                                     {&m.retract_speed, "--retract-speed"},
                                     {&m.speed, "--speed"}})
      if (!text->empty()) throw InputError(fmt::format("{}: not used by --motion decel", flag));
    if (m.after != "hold") throw InputError("--after: not used by --motion decel");
    axis("depth", depth, "--depth", true);
    axis("decel", decel, "--decel", true);
    // v_init and t_imp are monotonic in h and a: the corners bound every row.
    for (double h : {plan.axes[0].lo, plan.axes[0].hi})
      for (double d : {plan.axes[1].lo, plan.axes[1].hi}) CheckMotion(h, d, "--depth/--decel");
    return;
  }
  if (!depth.empty() || !decel.empty())
    throw InputError(
        fmt::format("{}: not used by --motion reactive", depth.empty() ? "--decel" : "--depth"));
  const auto after = ParseAfterStop(m.after);
  if (!after) throw InputError(fmt::format("--after: '{}' is not hold or retract", m.after));
  ReactiveParams r;
  r.after = *after;
  plan.motion = RobotMotion::Reactive(r);
  axis("speed", m.speed, "--speed", true);
  axis("detect_force", m.detect_force, "--detect-force", true);
  axis("latency", m.latency, "--latency", false);
  axis("brake", m.brake, "--brake", true);
  axis("retract_speed", m.retract_speed, "--retract-speed", r.after == AfterStop::kRetract);
}

std::string DescribeMotion(const RobotMotion& m) {
  switch (m.kind) {
    case MotionKind::kDecel:
      return fmt::format("h = {:.4g} mm, a = {:.4g} m/s^2", m.depth * 1e3, m.decel);
    case MotionKind::kReactive: {
      const ReactiveParams& r = m.reactive;
      std::string s = fmt::format(
          "reactive: v = {:.4g} m/s, F_det = {:.4g} N, latency {:.4g} ms, a_b = {:.4g} m/s^2, {}",
          r.speed, r.detect_force, r.latency * 1e3, r.brake, AfterStopName(r.after));
      if (r.after == AfterStop::kRetract) s += fmt::format(" at {:.4g} m/s", r.retract_speed);
      return s;
    }
    case MotionKind::kProfile:
      return fmt::format("profile: {} knots over {:.4g} ms", m.profile->t.size(),
                         m.StopTime() * 1e3);
  }
  return {};
}

}  // namespace hrimpact::cli
