// A sweep's motion axes from typed ranges (include/hrimpact/sweep/sweep.hpp): what each
// motion requires and refuses, the ranges' checks, decel's corners and the robot body's.
#include <fmt/format.h>

#include <limits>
#include <string>

#include "hrimpact/core/request.hpp"
#include "hrimpact/sweep/sweep.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact {

void AddMotionAxes(const MotionAxes& m, ModelKind kind, bool random, SweepPlan& plan) {
  if (m.kind == MotionKind::kProfile)
    throw InputError("motion: a profile cannot be swept (decel or reactive)");
  const std::string by = fmt::format("motion {}", MotionKindName(m.kind));
  const auto refuse = [&](const char* field, const std::optional<SweepAxis>& a) {
    if (a) throw InputError(fmt::format("{}: not used by {}", field, by));
  };
  const auto add = [&](const char* field, const std::optional<SweepAxis>& a, bool required) {
    if (!a) {
      if (required) throw InputError(fmt::format("{}: required by {}", field, by));
      return;
    }
    SweepAxis axis = *a;
    axis.name = field;
    CheckSweepAxis(axis, kind, random, field);
    plan.axes.push_back(std::move(axis));
  };
  if (m.kind == MotionKind::kDecel) {
    refuse("speed", m.speed);
    refuse("detect_force", m.detect_force);
    refuse("latency", m.latency);
    refuse("brake", m.brake);
    refuse("retract_speed", m.retract_speed);
    if (m.after != AfterStop::kHold) throw InputError(fmt::format("after: not used by {}", by));
    plan.motion = RobotMotion{};
    const std::size_t first = plan.axes.size();
    add("depth", m.depth, true);
    add("decel", m.decel, true);
    const SweepAxis &h = plan.axes[first], &a = plan.axes[first + 1];
    for (double depth : {h.lo, h.hi})
      for (double decel : {a.lo, a.hi})
        if (std::string why = ValidateDepthDecel(depth, decel); !why.empty())
          throw InputError(fmt::format("depth/decel: {}", why));
  } else {
    refuse("depth", m.depth);
    refuse("decel", m.decel);
    ReactiveParams r;
    r.after = m.after;
    plan.motion = RobotMotion::Reactive(r);
    add("speed", m.speed, true);
    add("detect_force", m.detect_force, true);
    add("latency", m.latency, false);
    add("brake", m.brake, true);
    if (m.after == AfterStop::kRetract)
      add("retract_speed", m.retract_speed, true);
    else if (m.retract_speed)
      throw InputError("retract_speed: only with after retract");
  }
  add("robot_mass", m.robot_mass, false);
  add("drive_force", m.drive_force, false);
  // The body at its ranges' ends, as a request's (refused with a retract, a drive force
  // without a mass).
  constexpr double kPrescribed = std::numeric_limits<double>::infinity();
  if (m.robot_mass || m.drive_force)
    for (double mass : {m.robot_mass ? m.robot_mass->lo : kPrescribed,
                        m.robot_mass ? m.robot_mass->hi : kPrescribed})
      for (double f :
           {m.drive_force ? m.drive_force->lo : 0.0, m.drive_force ? m.drive_force->hi : 0.0})
        WithRobotBody(plan.motion, mass, f);
}

}  // namespace hrimpact
