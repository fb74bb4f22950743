// What the arm models share on top of the engine (private header): their modes (the
// robot's motion track with its current piece, next break point and detection; the
// joints' and the contact's modes), the motion's witness rows and resets, their monitor
// rows (force, displacement, velocity, rotation) and how the metrics and a session's
// tick are filled from them.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>

#include "engine/hybrid_system.hpp"
#include "hrimpact/core/motion.hpp"
#include "hrimpact/core/realtime.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact::detail {

/// Every mode of an arm model in one place, trivially copyable (a session's snapshot).
struct ArmModes {
  MotionTrack track;
  std::array<int, 2> joint{0, 0};  ///< 0 stick, ±1 slip direction (PMLA: joint[0] only)
  bool pushing = true;             ///< unilateral contact: in contact with positive force
};

inline Event::Kind EventKindOf(MotionEvent e) {
  switch (e) {
    case MotionEvent::kBrakeStart:
      return Event::Kind::kBrakeStart;
    case MotionEvent::kRetractFull:
      return Event::Kind::kRetractFull;
    case MotionEvent::kKnot:
      return Event::Kind::kKnot;
    case MotionEvent::kDetect:
      return Event::Kind::kDetect;
    default:
      return Event::Kind::kRobotStop;
  }
}

/// The motion's witness rows, shared by the arm models' tables. The break witness
/// (MotionTrack::BreakWitness, t_break - t) ends the current cubic piece; the detection
/// witness (MotionTrack::DetectWitness, F_det - F) exists only for a reactive motion.
template <class ResetT>
constexpr WitnessSpec<ResetT> MotionBreakWitness(ResetT reset) {
  return {"motion_break", Crossing::kPositiveThenNonPositive, reset};
}
template <class ResetT>
constexpr WitnessSpec<ResetT> DetectionWitness(ResetT reset) {
  return {"detection", Crossing::kPositiveThenNonPositive, reset};
}

/// The break at t: onto the motion's next piece. Returns the mode switches made (a
/// profile knot is a restart, not a switch).
template <class Sink>
int AdvanceMotion(MotionTrack& tr, double t, Sink& events) {
  const MotionEvent e = tr.Advance(t);
  if (e == MotionEvent::kNone) return 0;  // a tick's end: not an event
  events.push_back({t, EventKindOf(e), -1});
  return e == MotionEvent::kKnot ? 0 : 1;
}

/// Detection at t (reactive): t_r = t + t_lat becomes the next break.
template <class Sink>
int DetectMotion(MotionTrack& tr, double t, Sink& events) {
  tr.Detect(t);
  events.push_back({t, Event::Kind::kDetect, -1});
  return 1;
}

/// Unilateral contact's witness crossed at t: contact lost or regained (both models).
template <class Sink>
int ToggleContact(bool& pushing, double t, Sink& events) {
  pushing = !pushing;
  events.push_back({t, pushing ? Event::Kind::kContactRegained : Event::Kind::kContactLost, -1});
  return 1;
}

/// The resets both models make alike: the robot's motion break and detection, and the
/// unilateral contact's toggle. Returns the switches made, or nullopt for a reset of the
/// model's own joints (the model's Apply handles those).
template <class ResetT, class Sink>
std::optional<int> ApplyArmReset(ResetT ev, ArmModes& m, double t, Sink& events) {
  if (ev == ResetT::kMotionBreak) return AdvanceMotion(m.track, t, events);
  if (ev == ResetT::kDetect) return DetectMotion(m.track, t, events);
  if (ev == ResetT::kContact) return ToggleContact(m.pushing, t, events);
  return std::nullopt;
}

/// Consistent motion modes at t: a detection already reached (F(t) >= F_det, e.g. at
/// t = 0) happens now; a break already due (t_r = t_det with no latency) is taken now.
/// `force()` is the contact force at t in the current modes. Returns the switches made.
template <class Sink, class Force>
int SettleMotion(MotionTrack& tr, double t, Sink& events, Force force) {
  int n = 0;
  for (int guard = 0; guard < 8; ++guard) {
    if (tr.BreakWitness(t) <= 0) {
      n += AdvanceMotion(tr, t, events);
    } else if (tr.detect_armed() && force() >= tr.detect_force()) {
      n += DetectMotion(tr, t, events);
    } else {
      break;
    }
  }
  return n;
}

/// The monitors of both arm models, in this order: the contact force F (its maximum: the
/// peak force), the displacement of the impact point (maximum), its velocity (the largest
/// magnitude, either sign), the largest |joint angle| (at step ends and events) and the
/// robot's speed s' where the force peaks.
enum ArmMonitor : std::size_t { kForce, kDisp, kVel, kRotation, kRobotSpeed };
inline constexpr std::array<MonitorSpec, 5> kArmMonitors{
    {{"force", Track::kMax},
     {"disp", Track::kMax},
     {"vel", Track::kMaxMin},
     {"rotation", Track::kMaxAtPoints},
     {"robot_speed", Track::kAtMaxOf, kForce}}};
using ArmMonitors = MonitorValues<kArmMonitors.size()>;

/// The metrics of the arm's monitors over a run (docs/model.md §7).
inline void ArmMetrics(const MonitorSummary<kArmMonitors.size()>& s, Metrics& m) {
  m.final_force = s.end[kForce].value;
  m.final_disp = s.end[kDisp].value;
  m.final_force_rate = s.end_fresh[kForce].rate;
  m.peak_force = s.max[kForce].value;
  m.t_peak_force = s.max[kForce].time;
  m.max_disp = s.max[kDisp].value;
  m.t_max_disp = s.max[kDisp].time;
  const bool positive = s.max[kVel].value >= s.neg_max[kVel].value;
  m.peak_vel = positive ? s.max[kVel].value : s.neg_max[kVel].value;
  m.t_peak_vel = positive ? s.max[kVel].time : s.neg_max[kVel].time;
  m.max_rotation = std::max(0.0, s.max[kRotation].value);
  const double sd = s.max[kRobotSpeed].value;
  m.robot_speed_at_peak = std::isfinite(sd) ? sd : 0.0;
}

/// A session's tick at a point from the arm's sample there; the peak force over the tick
/// from the force monitor's maximum in it.
inline void FillArmTick(const Sample& smp,
                        const std::array<ExtremumTracker, kArmMonitors.size()>& tick_max,
                        TickResult& r) {
  r.s = smp.s;
  r.force = smp.force;
  r.x = smp.x;
  r.disp = smp.disp;
  r.vel = smp.vel;
  r.phi1 = smp.phi1;
  r.omega1 = smp.omega1;
  r.phi2 = smp.phi2;
  r.omega2 = smp.omega2;
  r.mode1 = smp.mode1;
  r.mode2 = smp.mode2;
  const ExtremumTracker& tp = tick_max[kForce];
  r.peak_force = std::isfinite(tp.value) ? std::max(tp.value, smp.force) : smp.force;
}

/// Fills the motion's metrics from its track at t_end.
inline void MotionMetrics(const MotionTrack& tr, double t_end, Metrics& m) {
  auto opt = [](double v) { return std::isnan(v) ? std::optional<double>{} : v; };
  m.t_detect = opt(tr.t_detect());
  m.t_react = opt(tr.t_react());
  m.t_stop = opt(tr.t_stop());
  m.stop_depth = tr.MaxDepth(t_end);
  if (m.t_stop && std::isnan(m.t_imp)) m.t_imp = *m.t_stop;  // reactive: t_s
}

}  // namespace hrimpact::detail
