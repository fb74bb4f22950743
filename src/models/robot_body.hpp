// The robot as a body of finite effective mass (docs/model.md §11), written once for both
// arm models (private header): where s and s' sit in a model's state, their rates
// m_R s'' = F_c - F, the start s = 0, s' = v, the speed witness's resets (a turn in
// phase A, the stop in phase B) and the braking direction σ = sgn s'(t_r).
//
// A model's state is [arm states (kArm), s, s' (kBody), arm energy terms (kArmEnergy),
// ∫F s' dt, ∫F_c s' dt (kBody with energy)]. Without kBody every function is the
// prescribed motion's (the track's s(t)) or nothing, so a prescribed run is unchanged.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>

#include "engine/hybrid_system.hpp"
#include "hrimpact/core/motion.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact::detail {

/// The witness row of the robot's speed (its zero: a turn or the stop), after the
/// motion's rows in both models' tables.
template <class ResetT>
constexpr WitnessSpec<ResetT> RobotSpeedWitness(ResetT reset) {
  return {"robot_speed", Crossing::kPositiveThenNonPositive, reset};
}

template <std::size_t kArm, bool kBody, std::size_t kArmEnergy>
struct RobotBodyLayout {
  static constexpr std::size_t kS = kArm, kSd = kArm + 1;        // kBody: s, s'
  static constexpr std::size_t kExtra = kArm + (kBody ? 2 : 0);  // the arm's energy terms
  static constexpr bool kEnergy = kBody && kArmEnergy > 0;
  static constexpr std::size_t kBodyE = kExtra + kArmEnergy;  // kEnergy: ∫F s', ∫F_c s'
  static constexpr std::size_t kSize = kBodyE + (kEnergy ? 2 : 0);

  /// The robot's s, s' (and s'' of a prescribed motion; a body's comes from the force,
  /// Acceleration()) at t.
  template <class State>
  static void Robot(const MotionTrack& tr, double t, const State& x, double& s, double& sd,
                    double& sdd) {
    if constexpr (kBody) {
      s = x[kS];
      sd = x[kSd];
      sdd = 0.0;
    } else {
      tr.Eval(t, s, sd, sdd);
    }
  }
  /// s'' = (F_c - F) / m_R; 0 while held.
  static double Acceleration(const MotionTrack& tr, double f) {
    return tr.at_rest() ? 0.0 : (tr.controller_force() - f) * tr.inv_mass();
  }
  /// The body's rates (and its energy terms) into dxdt.
  template <class State>
  static void Rates(const MotionTrack& tr, const State& x, double f, State& dxdt) {
    if constexpr (kBody) {
      const double sd = x[kSd];
      dxdt[kS] = sd;
      dxdt[kSd] = Acceleration(tr, f);
      if constexpr (kEnergy) {
        dxdt[kBodyE] = f * sd;
        dxdt[kBodyE + 1] = tr.controller_force() * sd;
      }
    }
  }
  /// s(0) = 0, s'(0) = v (the rest of the state at rest, 0).
  template <class State>
  static void Initial(const MotionTrack& tr, State& x) {
    if constexpr (kBody) x[kSd] = tr.contact_speed();
  }
  /// The speed witness crossed at t: a turn (no event) or the stop (held from now).
  template <class State, class Sink>
  static int SpeedZero(MotionTrack& tr, double t, State& x, Sink& events) {
    if constexpr (kBody) {
      const MotionEvent e = tr.SpeedZero(t, x[kS]);
      x[kSd] = 0.0;
      if (e == MotionEvent::kRobotStop) {
        events.push_back({t, Event::Kind::kRobotStop, -1});
        return 1;
      }
    }
    return 0;
  }
  /// Braking just begun (t_r): its direction from s'(t_r); held at once if s'(t_r) = 0.
  template <class State, class Sink>
  static int Settle(MotionTrack& tr, double t, State& x, Sink& events) {
    if constexpr (kBody) {
      if (tr.brake_pending() && tr.BeginBraking(t, x[kS], x[kSd]) == MotionEvent::kRobotStop) {
        x[kSd] = 0.0;
        events.push_back({t, Event::Kind::kRobotStop, -1});
        return 1;
      }
    }
    return 0;
  }
  /// The body's energy terms at t_end into the metrics.
  template <class State>
  static void Finish(const MotionTrack& tr, const State& x, Metrics& out) {
    if constexpr (kEnergy) {
      out.work_contact = x[kBodyE];
      out.work_controller = x[kBodyE + 1];
      out.robot_kinetic = 0.5 * x[kSd] * x[kSd] / tr.inv_mass();
    }
  }
};

/// The robot's own metrics (docs/model.md §11) after MotionMetrics: its mass, the depth
/// reached (a body's deepest s, also at t_end, s_end) and the stop depth s_s (the
/// deepest s when it never stopped), t_imp = t_s.
inline void BodyMetrics(const MotionTrack& tr, const RobotMotion& motion, double s_end,
                        Metrics& m) {
  m.robot_mass = motion.robot_mass;
  m.reached_depth = std::max(tr.MaxDepth(0.0), s_end);
  m.stop_depth = m.t_stop ? tr.held_depth() : m.reached_depth;
  m.t_imp = m.t_stop ? *m.t_stop : std::numeric_limits<double>::quiet_NaN();
}

/// The robot's metrics after a run of an arm system with (kBody) or without a robot
/// body: BodyMetrics, or a prescribed motion's depth, which it reaches by construction.
template <bool kBody, class ArmSystem>
void RobotRunMetrics(const ArmSystem& sys, const Scenario& sc, Metrics& m) {
  if constexpr (kBody)
    BodyMetrics(sys.m.track, sc.robot, sys.s_end, m);
  else
    m.reached_depth = m.stop_depth;
}

}  // namespace hrimpact::detail
