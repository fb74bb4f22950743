// The hybrid driver: phases of the dopri5 integration between mode switches, with events
// located by root finding on the dense output (private header).
//
// HybridRun integrates a System from a start time to any later target, in as many
// AdvanceTo() calls as wanted: a batch simulation makes one call to t_end, a real-time
// session one per tick. A call ends at its target with the state there from the dense
// output of the step that crossed it; unless the System changed since (Restart(), a
// loaded snapshot), the next call takes up the rest of that step and steps on, so the
// steps are those of one call to the later target: a tick boundary is no restart.
//
// The System (a model in one hybrid mode) fulfils the HybridSystem concept
// (hybrid_system.hpp): its witnesses are a table of named rows, and the row that
// crosses selects the reset map by its enum.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "engine/dopri5.hpp"
#include "engine/hybrid_system.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact::detail {

inline constexpr double kRetryMinStep = 1e-12;  // [s] shortest step retried for a witness
inline constexpr double kEventAim = 1.25;       // next step <= 1.25 x predicted crossing
inline constexpr double kEventAimFloor = 1e-3;  // ... but >= 1e-3 max_step

/// Output samples of a batch simulation as SimOptions::sampling says: the uniform grid
/// k·dt (then t_end) or given sorted times >= 0 (Simulate() emits the earlier ones),
/// appended to `out` as the integration passes them.
struct SampleGrid {
  const double* times = nullptr;  // given times, or nullptr: the grid
  double dt = 0, t_end = 0;
  long n_grid = 0, n_total = 0, n_out = 0;
  std::vector<Sample>* out = nullptr;

  SampleGrid(const SimOptions& opt, double t_end_, std::vector<Sample>& samples)
      : t_end(t_end_), out(&samples) {
    const Sampling& s = opt.sampling;
    dt = s.dt;
    if (s.kind == Sampling::Kind::kTimes) {
      times = s.times.data();
      n_grid = n_total = static_cast<long>(s.times.size());
    } else if (s.kind == Sampling::Kind::kGrid) {
      n_grid = static_cast<long>(std::floor(t_end / dt * (1 + 1e-12))) + 1;
      const bool extra = (n_grid - 1) * dt < t_end * (1 - 1e-12);
      n_total = n_grid + (extra ? 1 : 0);
    }
    if (n_total > 0) samples.reserve(samples.size() + static_cast<std::size_t>(n_total));
  }
  double Time(long k) const { return times ? times[k] : k < n_grid ? k * dt : t_end; }
  bool Due(double tb) const { return n_out < n_total && Time(n_out) <= tb; }
};

/// dF/dt at (t, x) in the system's current modes (at t_end: whether the window was cut
/// short); the extra right-hand side is not counted as work of the integrator.
template <HybridSystem System>
double ForceRateAt(const System& sys, double t, const typename System::State& x) {
  typename System::State dxdt{};
  const long evals = sys.rhs_evals;
  sys(x, dxdt, t);
  sys.rhs_evals = evals;
  return sys.Observe(t, x, dxdt).dforce;
}

/// The persistent part of a run: everything a later AdvanceTo() starts from.
template <class State>
struct HybridCore {
  State x{};
  double t = 0;
  double dt_guess = 0;
  long steps = 0;
  int switches = 0;
  ExtremumTracker f_max, d_max, v_max, v_min;
  double sd_at_f_max = 0;  // the robot's speed at f_max
  double max_rot = 0;
  Observables o_last{};
  bool o_last_valid = false;
};

template <HybridSystem System, class Sink>
class HybridRun {
 public:
  using State = typename System::State;
  static constexpr int K = static_cast<int>(System::kWitnesses.size());
  using Witness = std::array<double, K>;
  using Core = HybridCore<State>;
  using Stepper = Dopri5<std::tuple_size_v<State>>;
  /// The state of the current phase: the stepper (its last step and dense output), the
  /// witnesses armed, their values and the observables at the current time, the step's
  /// start (t_step0, g_step0: for the aim) and whether the last AdvanceTo() cut that step
  /// at its target with its rest pending (carry). Trivially copyable: with the Core it
  /// is a session's exact snapshot.
  struct PhaseState {
    Stepper stepper;
    std::array<bool, K> armed{};
    Witness g_prev{}, g_step0{};
    Observables o0{};
    double t_step0 = 0;
    bool carry = false;
  };

  HybridRun(System& sys, const SimOptions& opt)
      : sys_(sys), opt_(opt), p_{Stepper(opt.rtol * opt.atol_scale, opt.rtol, opt.max_step)} {}

  /// At rest at t0 (state x0) in the start modes; no samples emitted.
  bool Start(double t0, const State& x0, Sink& events) {
    c_ = Core{};
    c_.x = x0;
    c_.t = t0;
    c_.dt_guess = std::min(1e-5, opt_.max_step);
    p_.carry = false;
    sys_.StartModes(t0, c_.x);
    return CountSwitches(sys_.InitModes(t0, c_.x, events));
  }

  /// Consistent modes at the current time after the System's motion changed (a
  /// session's new tick); false when the chattering guard trips.
  bool Restart(Sink& events) {
    p_.carry = false;
    c_.o_last_valid = false;
    return CountSwitches(sys_.InitModes(c_.t, c_.x, events));
  }

  /// Integrates to t_target (>= t) with at most `budget` more steps. kOk: t == t_target.
  SimStatus AdvanceTo(double t_target, long budget, Sink& events, SampleGrid* grid);
  /// Steps aimed at each AdvanceTo() target (ending just past it), as at a break point:
  /// a driven session, whose robot input may change its piece at any tick.
  void AimAtTargets(bool on) { aim_targets_ = on; }
  /// Forgets the step cut at the last target: the next AdvanceTo() restarts the
  /// integrator at the current time.
  void DropCarry() { p_.carry = false; }

  /// Observables at the current time (the final values).
  Observables Now() {
    if (c_.o_last_valid) return c_.o_last;
    return Observe(c_.t, c_.x);
  }
  /// Fills the run's metrics (extrema, final values, counts).
  void Finish(Metrics& m);
  /// A one-line message for a failed AdvanceTo (the cause and its time).
  std::string FailMessage() const;

  PhaseState& phase() { return p_; }
  const PhaseState& phase() const { return p_; }
  Core& core() { return c_; }
  const Core& core() const { return c_; }
  /// Restarts the peak-force tracker of the current tick.
  void ResetTickPeak() { tick_peak_ = ExtremumTracker{}; }
  const ExtremumTracker& tick_peak() const { return tick_peak_; }

 private:
  struct StepEnd {  // the step [ta, tb] just taken
    double ta, tb, tb1;
    bool last;
    State xb;
    Witness g1;
    Observables o1;
    bool o1_valid;
  };

  Observables Observe(double tt, const State& xs) {
    sys_(xs, dxdt_, tt);
    return sys_.Observe(tt, xs, dxdt_);
  }
  bool CountSwitches(int n) {
    c_.switches += n;
    if (c_.switches > opt_.max_switches) return Fail(SimStatus::kTooManySwitches, c_.t);
    return true;
  }
  bool Fail(SimStatus st, double t, bool rtol_note = false) {
    status_ = st;
    fail_t_ = t;
    fail_rtol_ = rtol_note;
    return false;
  }
  // Time of an interior maximum of sign·q on [a, b]: the root of sign·dq/dt.
  template <class DQ>
  double ExtremumTime(DQ get_dq, double sign, double a, double da, double b, double db) {
    auto h = [&](double tt) {
      p_.stepper.CalcState(tt, xi_);
      return sign * get_dq(Observe(tt, xi_));
    };
    return RootIllinois(h, a, da, b, db, 1e-13 * std::max(1.0, b));
  }
  // The root of witness k on [a, b] (g > 0 at a, <= 0 at b) on the dense output.
  double WitnessRoot(int k, double a, double ga, double b, double gb) {
    auto gk = [&](double tt) {
      Witness gg{};
      p_.stepper.CalcState(tt, xi_);
      sys_.Witnesses(tt, xi_, gg);
      return gg[k];
    };
    return RootIllinois(gk, a, ga, b, gb, opt_.event_tol);
  }
  void Offer(double tt, const Observables& o) {
    if (o.force > c_.f_max.value) c_.sd_at_f_max = o.robot_speed;
    c_.f_max.Offer(tt, o.force);
    tick_peak_.Offer(tt, o.force);
    c_.d_max.Offer(tt, o.disp);
    c_.v_max.Offer(tt, o.vel);
    c_.v_min.Offer(tt, -o.vel);
    c_.max_rot = std::max(c_.max_rot, o.rotation);
  }
  // Flattened: a sample's dense output, kinematics and append inlined (≈ 120 of them per
  // run, the rest copies), whatever the inliner's budget for this template says.
  [[gnu::flatten]] void EmitDense(SampleGrid* g, double tb) {
    for (; g && g->Due(tb); ++g->n_out) {
      const double ts = g->Time(g->n_out);
      State xd;
      p_.stepper.CalcState(ts, xd);
      g->out->push_back(sys_.MakeSample(ts, xd));
    }
  }
  // Samples of a constant state (t = 0, stationary): one computed, then copied.
  [[gnu::flatten]] void EmitConstant(SampleGrid* g, double tb) {
    if (!g || !g->Due(tb)) return;
    Sample s = sys_.MakeSample(g->Time(g->n_out), c_.x);
    for (; g->Due(tb); ++g->n_out) {
      s.t = g->Time(g->n_out);
      g->out->push_back(s);
    }
  }
  bool SwitchModes(int k, Sink& events) {
    int n = sys_.Apply(System::kWitnesses[k].reset, c_.t, c_.x, events);
    n += sys_.InitModes(c_.t, c_.x, events);
    c_.o_last_valid = false;
    return CountSwitches(n);
  }

  // One phase from the current (t, x) to an event or t_target; the result says whether
  // the run goes on (true) or failed.
  bool Phase(double t_target, long step_limit, Sink& events, SampleGrid* grid);
  // A new phase at the current (t, x): false when it failed; done: no steps to take (a
  // switch at once, or a stationary state carried to the target).
  bool BeginPhase(double t_target, Sink& events, SampleGrid* grid, bool& done);
  bool TakeStep(double t_target, long step_limit, StepEnd& e);
  void ResumeStep(double t_target, StepEnd& e);
  void EndOfStep(double t_target, StepEnd& e);
  // The earliest event in (ta, tb] (k_ev < 0: none); true: retry with a shorter step.
  bool LocateEvent(const StepEnd& e, int& k_ev, double& t_ev);
  void InteriorExtrema(double ta, double t_stop, const Observables& o1);
  void AimNextStep(const StepEnd& e, double t_target);

  System& sys_;
  const SimOptions& opt_;
  Core c_{};
  ExtremumTracker tick_peak_{};
  PhaseState p_;
  bool aim_targets_ = false;
  State dxdt_{}, xi_{};
  SimStatus status_ = SimStatus::kOk;
  double fail_t_ = 0;
  bool fail_rtol_ = false;
};

template <HybridSystem System, class Sink>
SimStatus HybridRun<System, Sink>::AdvanceTo(double t_target, long budget, Sink& events,
                                             SampleGrid* grid) {
  status_ = SimStatus::kOk;
  const long step_limit = c_.steps + budget;
  EmitConstant(grid, std::min(c_.t, t_target));
  while (c_.t < t_target)
    if (!Phase(t_target, step_limit, events, grid)) return status_;
  return status_;
}

template <HybridSystem System, class Sink>
bool HybridRun<System, Sink>::BeginPhase(double t_target, Sink& events, SampleGrid* grid,
                                         bool& done) {
  done = true;
  // Phase start: the derivative serves the stepper (FSAL) and the observables.
  sys_(c_.x, dxdt_, c_.t);
  Witness g0{};
  sys_.Probe(c_.t, c_.x, dxdt_, g0, p_.o0);
  // A witness already strictly beyond its surface makes the new modes inconsistent
  // (two switches within the event tolerance of each other, or a reset that moves
  // another witness across its surface): it switches now, at t. A witness exactly on
  // its surface, like d·ω = 0 at the start of a slip, is handled by arming, below.
  for (int k = 0; k < K; ++k)
    if (g0[k] < 0) return SwitchModes(k, events);
  if (sys_.Stationary()) {
    // Robot at rest and every joint stuck: the state is constant for all later time.
    c_.o_last = p_.o0;
    c_.o_last_valid = true;
    Offer(c_.t, p_.o0);
    EmitConstant(grid, t_target);
    c_.t = t_target;
    return true;
  }
  p_.stepper.Initialize(c_.x, dxdt_, c_.t, c_.dt_guess);
  for (int k = 0; k < K; ++k) p_.armed[k] = g0[k] > 0;
  Offer(c_.t, p_.o0);
  p_.g_prev = g0;
  done = false;
  return true;
}

template <HybridSystem System, class Sink>
bool HybridRun<System, Sink>::Phase(double t_target, long step_limit, Sink& events,
                                    SampleGrid* grid) {
  bool resume = p_.carry;
  p_.carry = false;
  if (!resume) {
    bool done = true;
    const bool ok = BeginPhase(t_target, events, grid, done);
    if (!ok || done) return ok;
  }
  for (;;) {
    StepEnd e;
    if (resume) {
      ResumeStep(t_target, e);
    } else if (!TakeStep(t_target, step_limit, e)) {
      return false;
    }
    int k_ev = -1;
    double t_ev = e.tb;
    if (LocateEvent(e, k_ev, t_ev)) {
      if (resume) return true;  // cannot shorten a step begun before: restart at t
      p_.stepper.Retry((e.tb - e.ta) / 8);
      continue;
    }
    resume = false;
    const double t_stop = (k_ev >= 0) ? t_ev : e.tb;
    State xs;
    if (t_stop == e.tb1) {
      xs = p_.stepper.state();
    } else {
      p_.stepper.CalcState(t_stop, xs);
      e.o1_valid = false;
    }
    if (!e.o1_valid) e.o1 = Observe(t_stop, xs);
    if (t_stop > e.ta) InteriorExtrema(e.ta, t_stop, e.o1);
    Offer(t_stop, e.o1);
    EmitDense(grid, t_stop);
    if (k_ev < 0 && !e.last) AimNextStep(e, t_target);
    p_.o0 = e.o1;
    p_.g_prev = e.g1;
    c_.t = t_stop;
    c_.x = xs;
    c_.o_last = e.o1;
    c_.o_last_valid = true;
    if (k_ev >= 0) return SwitchModes(k_ev, events);  // a new phase starts at t
    if (e.last) {
      p_.carry = e.tb < e.tb1;  // the step's rest (tb, tb1] is the next call's
      return true;
    }
  }
}

template <HybridSystem System, class Sink>
bool HybridRun<System, Sink>::TakeStep(double t_target, long step_limit, StepEnd& e) {
  if (c_.steps >= step_limit) return Fail(SimStatus::kTooManySteps, c_.t);
  if (!p_.stepper.DoStep(sys_)) return Fail(SimStatus::kStepUnderflow, c_.t, true);
  e.ta = p_.stepper.previous_time();
  e.tb1 = p_.stepper.time();
  ++c_.steps;
  c_.dt_guess = p_.stepper.next_step();
  if (!Dopri5<std::tuple_size_v<State>>::AllFinite(p_.stepper.state()))
    return Fail(SimStatus::kNonFinite, e.tb1);
  if (e.tb1 - e.ta <= 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, e.ta))
    return Fail(SimStatus::kStepUnderflow, e.ta);
  p_.t_step0 = e.ta;
  p_.g_step0 = p_.g_prev;
  EndOfStep(t_target, e);
  return true;
}

template <HybridSystem System, class Sink>
void HybridRun<System, Sink>::ResumeStep(double t_target, StepEnd& e) {
  // The rest of the step cut at the previous target: from there (its witnesses and
  // observables are p_.g_prev, p_.o0) to the step's end or the new target.
  e.ta = c_.t;
  e.tb1 = p_.stepper.time();
  EndOfStep(t_target, e);
}

template <HybridSystem System, class Sink>
void HybridRun<System, Sink>::EndOfStep(double t_target, StepEnd& e) {
  // The step's end, clipped to the target. Unclipped, the FSAL derivative gives the
  // observables there for free.
  e.last = e.tb1 >= t_target;
  e.tb = e.last ? t_target : e.tb1;
  e.o1_valid = false;
  if (e.last) {
    p_.stepper.CalcState(e.tb, e.xb);
    sys_.Witnesses(e.tb, e.xb, e.g1);
  } else {
    e.xb = p_.stepper.state();
    sys_.Probe(e.tb, e.xb, p_.stepper.deriv(), e.g1, e.o1);
    e.o1_valid = true;
  }
}

template <HybridSystem System, class Sink>
bool HybridRun<System, Sink>::LocateEvent(const StepEnd& e, int& k_ev, double& t_ev) {
  const double ta = e.ta, tb = e.tb;
  const Witness& g1 = e.g1;
  bool retry = false;
  for (int k = 0; k < K; ++k) {
    if (p_.armed[k]) {
      if (g1[k] <= 0) {
        const double ga = p_.g_prev[k];
        if (ga <= 0) {  // crossed at the step's start (restart point)
          if (ta <= t_ev) {
            t_ev = ta;
            k_ev = k;
          }
          continue;
        }
        const double tr = WitnessRoot(k, ta, ga, tb, g1[k]);
        if (tr < t_ev || k_ev < 0) {
          t_ev = tr;
          k_ev = k;
        }
      }
    } else if (g1[k] > 0) {
      p_.armed[k] = true;
    } else if (g1[k] < 0) {
      // Started on its switching surface (e.g. ω = 0 at the start of a slip) and ends
      // beyond it without having been seen on the positive side. Either it left the
      // surface and came back within this step (the step is too long to tell), or it
      // moved the wrong way at once. Retry with a shorter step until the witness is
      // seen positive; only a step of ~1e-12 s that still ends negative is a
      // wrong-way start, switched at once (tangency).
      if (tb - ta > kRetryMinStep) {
        retry = true;
      } else if (ta <= t_ev || k_ev < 0) {
        t_ev = ta;
        k_ev = k;
      }
    }
  }
  if (retry) return true;
  // A witness that dips below zero and comes back within one step is invisible at
  // the step's ends. For the unilateral contact while pushing the witness is the
  // force itself, whose derivative is known: an interior minimum (F' < 0 at ta,
  // F' > 0 at tb) with F <= 0 there is a loss of contact before it.
  if (const int kf = sys_.ForceWitness();
      kf >= 0 && p_.armed[kf] && p_.g_prev[kf] > 0 && g1[kf] > 0) {
    const Observables ob = e.o1_valid ? e.o1 : Observe(tb, e.xb);
    const double da = -p_.o0.dforce, db = -ob.dforce;
    if (da > 0 && db < 0) {
      const double tm =
          ExtremumTime([](const Observables& o) { return o.dforce; }, -1.0, ta, da, tb, db);
      Witness gm{};
      p_.stepper.CalcState(tm, xi_);
      sys_.Witnesses(tm, xi_, gm);
      if (gm[kf] <= 0) {
        const double tr = WitnessRoot(kf, ta, p_.g_prev[kf], tm, gm[kf]);
        if (tr < t_ev || k_ev < 0) {
          t_ev = tr;
          k_ev = kf;
        }
      }
    }
  }
  // Any other armed witness already <= 0 at the event's time crossed before it (and
  // may be positive again by tb, unseen at the step's end): locate it; repeat until
  // no witness precedes the event.
  for (int pass = 0; k_ev >= 0 && t_ev > ta && pass < K; ++pass) {
    Witness ge{};
    p_.stepper.CalcState(t_ev, xi_);
    sys_.Witnesses(t_ev, xi_, ge);
    int k2 = -1;
    double t2 = t_ev;
    for (int k = 0; k < K; ++k) {
      if (k == k_ev || !p_.armed[k] || !(p_.g_prev[k] > 0) || ge[k] > 0) continue;
      const double tr = WitnessRoot(k, ta, p_.g_prev[k], t_ev, ge[k]);
      if (tr < t2) {
        t2 = tr;
        k2 = k;
      }
    }
    if (k2 < 0) break;
    t_ev = t2;
    k_ev = k2;
  }
  return false;
}

template <HybridSystem System, class Sink>
void HybridRun<System, Sink>::InteriorExtrema(double ta, double t_stop, const Observables& o1) {
  // Extrema of the observables inside (ta, t_stop): roots of their derivatives.
  auto interior_max = [&](auto get_q, auto get_dq, double sign, auto offer) {
    const double da = sign * get_dq(p_.o0), db = sign * get_dq(o1);
    if (da > 0 && db < 0) {
      const double tm = ExtremumTime(get_dq, sign, ta, da, t_stop, db);
      p_.stepper.CalcState(tm, xi_);
      const Observables om = Observe(tm, xi_);
      offer(tm, sign * get_q(om), om);
    }
  };
  auto force = [](const Observables& o) { return o.force; };
  auto dforce = [](const Observables& o) { return o.dforce; };
  auto disp = [](const Observables& o) { return o.disp; };
  auto ddisp = [](const Observables& o) { return o.ddisp; };
  auto vel = [](const Observables& o) { return o.vel; };
  auto dvel = [](const Observables& o) { return o.dvel; };
  interior_max(force, dforce, 1.0, [&](double tm, double q, const Observables& om) {
    if (q > c_.f_max.value) c_.sd_at_f_max = om.robot_speed;
    c_.f_max.Offer(tm, q);
    tick_peak_.Offer(tm, q);
  });
  interior_max(disp, ddisp, 1.0,
               [&](double tm, double q, const Observables&) { c_.d_max.Offer(tm, q); });
  interior_max(vel, dvel, 1.0,
               [&](double tm, double q, const Observables&) { c_.v_max.Offer(tm, q); });
  interior_max(vel, dvel, -1.0,
               [&](double tm, double q, const Observables&) { c_.v_min.Offer(tm, q); });
}

template <HybridSystem System, class Sink>
void HybridRun<System, Sink>::AimNextStep(const StepEnd& e, double t_target) {
  // Aim the next step just past the earliest predicted crossing (witness extrapolated
  // linearly from this step). Past a switch the mode's right-hand side is unphysical
  // (e.g. Stribeck friction with the wrong sign of ω), so a step reaching far beyond it
  // is rejected; the part beyond the event is discarded anyway, so a shorter step costs
  // nothing. The slope is the whole step's (also when its start was a previous target),
  // so that cutting a run at targets leaves its steps unchanged.
  double tau = aim_targets_ ? t_target - e.tb : std::numeric_limits<double>::infinity();
  for (int k = 0; k < K; ++k)
    if (p_.armed[k] && e.g1[k] > 0 && e.g1[k] < p_.g_step0[k])
      tau = std::min(tau, e.g1[k] * (e.tb - p_.t_step0) / (p_.g_step0[k] - e.g1[k]));
  if (tau < p_.stepper.next_step())
    p_.stepper.limit_next_step(std::max(kEventAim * tau, kEventAimFloor * opt_.max_step));
}

template <HybridSystem System, class Sink>
void HybridRun<System, Sink>::Finish(Metrics& m) {
  const Observables of = Now();
  m.final_force = of.force;
  m.final_disp = of.disp;
  m.peak_force = c_.f_max.value;
  m.t_peak_force = c_.f_max.time;
  m.robot_speed_at_peak = c_.sd_at_f_max;
  m.max_disp = c_.d_max.value;
  m.t_max_disp = c_.d_max.time;
  if (c_.v_max.value >= c_.v_min.value) {
    m.peak_vel = c_.v_max.value;
    m.t_peak_vel = c_.v_max.time;
  } else {
    m.peak_vel = c_.v_min.value;
    m.t_peak_vel = c_.v_min.time;
  }
  m.max_rotation = c_.max_rot;
  m.switches = c_.switches;
  m.steps = c_.steps;
  m.final_force_rate = ForceRateAt(sys_, c_.t, c_.x);
}

template <HybridSystem System, class Sink>
std::string HybridRun<System, Sink>::FailMessage() const {
  switch (status_) {
    case SimStatus::kTooManySteps:
      return fmt::format("more than {} integration steps at t = {:.9g} s", opt_.max_steps, fail_t_);
    case SimStatus::kStepUnderflow:
      if (fail_rtol_)
        return fmt::format("step size underflow (tolerance rtol = {:g} not met) at t = {:.9g} s",
                           opt_.rtol, fail_t_);
      return fmt::format("step size underflow at t = {:.9g} s", fail_t_);
    case SimStatus::kNonFinite:
      return fmt::format("non-finite state at t = {:.9g} s", fail_t_);
    case SimStatus::kTooManySwitches:
      return fmt::format("more than {} mode switches by t = {:.9g} s (chattering)",
                         opt_.max_switches, fail_t_);
    default:
      return {};
  }
}

/// A batch simulation over [0, t_end] into `res` (events, samples, metrics).
template <HybridSystem System>
void RunHybrid(System& sys, const Scenario& sc, const SimOptions& opt, SimResult& res) {
  HybridRun<System, std::vector<Event>> run(sys, opt);
  SampleGrid grid(opt, sc.t_end, res.samples);
  SimStatus st = SimStatus::kOk;
  typename System::State x0{};  // at rest; a model may start part of its state moving
  if constexpr (requires { sys.InitialState(x0); }) sys.InitialState(x0);
  if (!run.Start(0.0, x0, res.events)) st = SimStatus::kTooManySwitches;
  if (st == SimStatus::kOk) st = run.AdvanceTo(sc.t_end, opt.max_steps, res.events, &grid);
  if (st != SimStatus::kOk) {
    res.status = st;
    res.message = run.FailMessage();
    return;
  }
  run.Finish(res.metrics);
  sys.Finish(sc.t_end, run.core().x, res.metrics);
  res.metrics.rhs_evals = sys.rhs_evals;
}

}  // namespace hrimpact::detail
