// The hybrid driver: phases of the integration between mode switches, with events
// located by root finding on the stepper's dense output (private header).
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
// crosses selects the reset map by its enum. The stepper is a template parameter
// fulfilling the Stepper concept (stepper.hpp): Dopri5 or Dop853, as
// SimOptions::method says (RunHybrid).
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "engine/hybrid_system.hpp"
#include "engine/roots.hpp"
#include "engine/sample_grid.hpp"
#include "engine/stepper.hpp"
#include "engine/steppers.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact::detail {

inline constexpr double kRetryMinStep = 1e-12;  // [s] shortest step retried for a witness
inline constexpr double kEventAim = 1.25;       // next step <= 1.25 x predicted crossing
inline constexpr double kEventAimFloor = 1e-3;  // ... but >= 1e-3 max_step

template <HybridSystem System, class Sink, template <std::size_t> class StepperT>
class HybridRun {
 public:
  using State = typename System::State;
  static constexpr int K = static_cast<int>(System::kWitnesses.size());
  using Witness = std::array<double, K>;
  static constexpr std::size_t M = System::kMonitors.size();
  using Obs = MonitorValues<M>;
  using Core = HybridCore<State, M>;
  using Stepper = StepperT<std::tuple_size_v<State>>;
  static_assert(detail::Stepper<Stepper, System>);
  /// The state of the current phase: the stepper (its last step and dense output), the
  /// witnesses armed, their values and the observables at the current time, the step's
  /// start (t_step0, g_step0: for the aim) and whether the last AdvanceTo() cut that step
  /// at its target with its rest pending (carry). Trivially copyable: with the Core it
  /// is a session's exact snapshot.
  struct PhaseState {
    Stepper stepper;
    std::array<bool, K> armed{};
    Witness g_prev{}, g_step0{};
    Obs o0{};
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
  SimStatus AdvanceTo(double t_target, long budget, Sink& events, SampleGrid* grid) {
    Next n = Enter(t_target, budget, events, grid);
    while (n == Next::kStep) n = Stepped(p_.stepper.DoStep(sys_));
    return status_;
  }

  /// AdvanceTo() as a loop the caller turns, so that several runs can share their
  /// steppers' steps (hybrid_batch.hpp): Enter() starts the call, and while the answer
  /// is kStep the caller takes one stepper().DoStep(system()) and hands its result to
  /// Stepped(). kDone: at the target; kFail: stopped (status(), FailMessage()).
  enum class Next : std::uint8_t { kStep, kDone, kFail };
  Next Enter(double t_target, long budget, Sink& events, SampleGrid* grid);
  Next Stepped(bool stepped);
  Stepper& stepper() { return p_.stepper; }
  System& system() { return sys_; }
  SimStatus status() const { return status_; }
  /// Steps aimed at each AdvanceTo() target (ending just past it), as at a break point:
  /// a driven session, whose robot input may change its piece at any tick.
  void AimAtTargets(bool on) { aim_targets_ = on; }
  /// Forgets the step cut at the last target: the next AdvanceTo() restarts the
  /// integrator at the current time.
  void DropCarry() { p_.carry = false; }

  /// The monitors at the current time (the final values).
  Obs Now() {
    if (c_.o_last_valid) return c_.o_last;
    return Observe(c_.t, c_.x);
  }
  /// Fills the run's counts (steps, switches) and returns what it tracked of the
  /// monitors, for the system's Finish.
  MonitorSummary<M> Finish(Metrics& m);
  /// A one-line message for a failed AdvanceTo (the cause and its time).
  std::string FailMessage() const;

  PhaseState& phase() { return p_; }
  const PhaseState& phase() const { return p_; }
  Core& core() { return c_; }
  const Core& core() const { return c_; }
  /// Restarts the monitors' maxima of the current tick (a session's tick); from the first
  /// call on, the run tracks them (a batch run has no ticks).
  void ResetTickPeak() {
    tick_max_ = {};
    track_tick_ = true;
  }
  const std::array<ExtremumTracker, M>& tick_max() const { return tick_max_; }

 private:
  struct StepEnd {  // the step [ta, tb] just taken
    double ta, tb, tb1;
    bool last;
    State xb;
    Witness g1;
    Obs o1;
    bool o1_valid;
  };

  Obs Observe(double tt, const State& xs) {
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
  // Time of an interior maximum of sign·(monitor j) on [a, b]: the root of its rate.
  double ExtremumTime(std::size_t j, double sign, double a, double da, double b, double db) {
    auto h = [&](double tt) {
      p_.stepper.CalcState(sys_, tt, xi_);
      return sign * Observe(tt, xi_)[j].rate;
    };
    return RootIllinois(h, a, da, b, db, 1e-13 * std::max(1.0, b));
  }
  // The root of witness k on [a, b] (g > 0 at a, <= 0 at b) on the dense output.
  double WitnessRoot(int k, double a, double ga, double b, double gb) {
    auto gk = [&](double tt) {
      Witness gg{};
      p_.stepper.CalcState(sys_, tt, xi_);
      sys_.Witnesses(tt, xi_, gg);
      return gg[k];
    };
    return RootIllinois(gk, a, ga, b, gb, opt_.event_tol);
  }
  // Rows read at another row's maximum (kAtMaxOf) take this point's value when it is a new
  // maximum of that row (of every row, or only of row `only`); called before the row's own
  // tracker is offered the point.
  static void CaptureAtMax(double tt, const Obs& o, std::array<ExtremumTracker, M>& tr,
                           std::size_t only = M) {
    for (std::size_t j = 0; j < M; ++j) {
      if (System::kMonitors[j].track != Track::kAtMaxOf) continue;
      const std::size_t of = System::kMonitors[j].of;
      if ((only == M || of == only) && o[of].value > tr[of].value) tr[j] = {o[j].value, tt};
    }
  }
  void Offer(double tt, const Obs& o) {
    CaptureAtMax(tt, o, c_.max);
    if (track_tick_) CaptureAtMax(tt, o, tick_max_);
    for (std::size_t j = 0; j < M; ++j) {
      if (System::kMonitors[j].track == Track::kAtMaxOf) continue;
      c_.max[j].Offer(tt, o[j].value);
      if (track_tick_) tick_max_[j].Offer(tt, o[j].value);
      if (System::kMonitors[j].track == Track::kMaxMin) c_.neg_max[j].Offer(tt, -o[j].value);
    }
  }
  // Flattened: a sample's dense output, kinematics and append inlined (≈ 120 of them per
  // run, the rest copies), whatever the inliner's budget for this template says.
  [[gnu::flatten]] void EmitDense(SampleGrid* g, double tb) {
    for (; g && g->Due(tb); ++g->n_out) {
      const double ts = g->Time(g->n_out);
      State xd;
      p_.stepper.CalcState(sys_, ts, xd);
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

  // The current AdvanceTo() call: its target, step limit and outputs.
  struct Call {
    double t_target = 0;
    long step_limit = 0;
    Sink* events = nullptr;
    SampleGrid* grid = nullptr;
  };
  // From a phase boundary: new phases until one needs a step, or the target.
  Next NextPhase();
  // A step is wanted: within the step limit, kStep.
  Next WantStep();
  // The step [ta, tb] just taken or resumed: its event, extrema and samples; the run's
  // next move.
  Next EndStep(StepEnd& e);
  // A new phase at the current (t, x): false when it failed; done: no steps to take (a
  // switch at once, or a stationary state carried to the target).
  bool BeginPhase(double t_target, Sink& events, SampleGrid* grid, bool& done);
  bool StepTaken(double t_target, StepEnd& e);
  void ResumeStep(double t_target, StepEnd& e);
  void EndOfStep(double t_target, StepEnd& e);
  // The earliest event in (ta, tb] (k_ev < 0: none); true: retry with a shorter step.
  bool LocateEvent(const StepEnd& e, int& k_ev, double& t_ev);
  void InteriorExtrema(double ta, double t_stop, const Obs& o1);
  void AimNextStep(const StepEnd& e, double t_target);

  System& sys_;
  const SimOptions& opt_;
  Core c_{};
  std::array<ExtremumTracker, M> tick_max_{};
  PhaseState p_;
  bool aim_targets_ = false;
  bool track_tick_ = false;
  Call call_{};
  bool resume_ = false;  // the step in EndStep() is the rest of one cut at a target
  State dxdt_{}, xi_{};
  SimStatus status_ = SimStatus::kOk;
  double fail_t_ = 0;
  bool fail_rtol_ = false;
};

template <HybridSystem System, class Sink, template <std::size_t> class StepperT>
auto HybridRun<System, Sink, StepperT>::Enter(double t_target, long budget, Sink& events,
                                              SampleGrid* grid) -> Next {
  status_ = SimStatus::kOk;
  call_ = {t_target, c_.steps + budget, &events, grid};
  EmitConstant(grid, std::min(c_.t, t_target));
  if (!(c_.t < t_target)) return Next::kDone;  // nothing to do: a pending rest stays
  resume_ = p_.carry;
  p_.carry = false;
  if (!resume_) return NextPhase();
  StepEnd e;
  ResumeStep(t_target, e);
  return EndStep(e);
}

template <HybridSystem System, class Sink, template <std::size_t> class StepperT>
auto HybridRun<System, Sink, StepperT>::NextPhase() -> Next {
  while (c_.t < call_.t_target) {
    bool done = true;
    if (!BeginPhase(call_.t_target, *call_.events, call_.grid, done)) return Next::kFail;
    if (!done) return WantStep();
  }
  return Next::kDone;
}

template <HybridSystem System, class Sink, template <std::size_t> class StepperT>
auto HybridRun<System, Sink, StepperT>::WantStep() -> Next {
  if (c_.steps >= call_.step_limit) {
    Fail(SimStatus::kTooManySteps, c_.t);
    return Next::kFail;
  }
  return Next::kStep;
}

template <HybridSystem System, class Sink, template <std::size_t> class StepperT>
auto HybridRun<System, Sink, StepperT>::Stepped(bool stepped) -> Next {
  if (!stepped) {
    Fail(SimStatus::kStepUnderflow, c_.t, true);
    return Next::kFail;
  }
  StepEnd e;
  if (!StepTaken(call_.t_target, e)) return Next::kFail;
  return EndStep(e);
}

template <HybridSystem System, class Sink, template <std::size_t> class StepperT>
bool HybridRun<System, Sink, StepperT>::BeginPhase(double t_target, Sink& events, SampleGrid* grid,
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

template <HybridSystem System, class Sink, template <std::size_t> class StepperT>
auto HybridRun<System, Sink, StepperT>::EndStep(StepEnd& e) -> Next {
  int k_ev = -1;
  double t_ev = e.tb;
  if (LocateEvent(e, k_ev, t_ev)) {
    if (resume_) {  // cannot shorten a step begun before: restart at t
      resume_ = false;
      return NextPhase();
    }
    p_.stepper.Retry((e.tb - e.ta) / 8);
    return WantStep();
  }
  resume_ = false;
  const double t_stop = (k_ev >= 0) ? t_ev : e.tb;
  State xs;
  if (t_stop == e.tb1) {
    xs = p_.stepper.state();
  } else {
    p_.stepper.CalcState(sys_, t_stop, xs);
    e.o1_valid = false;
  }
  if (!e.o1_valid) e.o1 = Observe(t_stop, xs);
  if (t_stop > e.ta) InteriorExtrema(e.ta, t_stop, e.o1);
  Offer(t_stop, e.o1);
  EmitDense(call_.grid, t_stop);
  if (k_ev < 0 && !e.last) AimNextStep(e, call_.t_target);
  p_.o0 = e.o1;
  p_.g_prev = e.g1;
  c_.t = t_stop;
  c_.x = xs;
  c_.o_last = e.o1;
  c_.o_last_valid = true;
  if (k_ev >= 0) {  // a new phase starts at t
    if (!SwitchModes(k_ev, *call_.events)) return Next::kFail;
    return NextPhase();
  }
  if (e.last) {
    p_.carry = e.tb < e.tb1;  // the step's rest (tb, tb1] is the next call's
    return Next::kDone;
  }
  return WantStep();
}

template <HybridSystem System, class Sink, template <std::size_t> class StepperT>
bool HybridRun<System, Sink, StepperT>::StepTaken(double t_target, StepEnd& e) {
  e.ta = p_.stepper.previous_time();
  e.tb1 = p_.stepper.time();
  ++c_.steps;
  c_.dt_guess = p_.stepper.next_step();
  if (!AllFinite(p_.stepper.state())) return Fail(SimStatus::kNonFinite, e.tb1);
  if (e.tb1 - e.ta <= 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, e.ta))
    return Fail(SimStatus::kStepUnderflow, e.ta);
  p_.t_step0 = e.ta;
  p_.g_step0 = p_.g_prev;
  EndOfStep(t_target, e);
  return true;
}

template <HybridSystem System, class Sink, template <std::size_t> class StepperT>
void HybridRun<System, Sink, StepperT>::ResumeStep(double t_target, StepEnd& e) {
  // The rest of the step cut at the previous target: from there (its witnesses and
  // observables are p_.g_prev, p_.o0) to the step's end or the new target.
  e.ta = c_.t;
  e.tb1 = p_.stepper.time();
  EndOfStep(t_target, e);
}

template <HybridSystem System, class Sink, template <std::size_t> class StepperT>
void HybridRun<System, Sink, StepperT>::EndOfStep(double t_target, StepEnd& e) {
  // The step's end, clipped to the target. Unclipped, the FSAL derivative gives the
  // observables there for free.
  e.last = e.tb1 >= t_target;
  e.tb = e.last ? t_target : e.tb1;
  e.o1_valid = false;
  if (e.last) {
    p_.stepper.CalcState(sys_, e.tb, e.xb);
    sys_.Witnesses(e.tb, e.xb, e.g1);
  } else {
    e.xb = p_.stepper.state();
    sys_.Probe(e.tb, e.xb, p_.stepper.deriv(), e.g1, e.o1);
    e.o1_valid = true;
  }
}

template <HybridSystem System, class Sink, template <std::size_t> class StepperT>
bool HybridRun<System, Sink, StepperT>::LocateEvent(const StepEnd& e, int& k_ev, double& t_ev) {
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
  // the step's ends. A witness equal to a monitor (the unilateral contact's while
  // pushing: the force) has a known derivative: an interior minimum (rate < 0 at ta,
  // > 0 at tb) with the witness <= 0 there is a crossing before it.
  if (const WitnessMonitor wm = sys_.WitnessAsMonitor();
      wm.witness >= 0 && p_.armed[wm.witness] && p_.g_prev[wm.witness] > 0 && g1[wm.witness] > 0) {
    const int kf = wm.witness;
    const auto j = static_cast<std::size_t>(wm.monitor);
    const Obs ob = e.o1_valid ? e.o1 : Observe(tb, e.xb);
    const double da = -p_.o0[j].rate, db = -ob[j].rate;
    if (da > 0 && db < 0) {
      const double tm = ExtremumTime(j, -1.0, ta, da, tb, db);
      Witness gm{};
      p_.stepper.CalcState(sys_, tm, xi_);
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
    p_.stepper.CalcState(sys_, t_ev, xi_);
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

template <HybridSystem System, class Sink, template <std::size_t> class StepperT>
void HybridRun<System, Sink, StepperT>::InteriorExtrema(double ta, double t_stop, const Obs& o1) {
  // Extrema of the monitors inside (ta, t_stop): roots of their rates.
  auto interior_max = [&](std::size_t j, double sign, ExtremumTracker& tr,
                          std::array<ExtremumTracker, M>* tick) {
    const double da = sign * p_.o0[j].rate, db = sign * o1[j].rate;
    if (da > 0 && db < 0) {
      const double tm = ExtremumTime(j, sign, ta, da, t_stop, db);
      p_.stepper.CalcState(sys_, tm, xi_);
      const Obs om = Observe(tm, xi_);
      if (sign > 0) {
        CaptureAtMax(tm, om, c_.max, j);
        if (tick) CaptureAtMax(tm, om, *tick, j);
      }
      const double q = sign * om[j].value;
      tr.Offer(tm, q);
      if (tick) (*tick)[j].Offer(tm, q);
    }
  };
  for (std::size_t j = 0; j < M; ++j) {
    const Track track = System::kMonitors[j].track;
    if (track == Track::kMaxAtPoints || track == Track::kAtMaxOf) continue;
    interior_max(j, 1.0, c_.max[j], track_tick_ ? &tick_max_ : nullptr);
    if (track == Track::kMaxMin) interior_max(j, -1.0, c_.neg_max[j], nullptr);
  }
}

template <HybridSystem System, class Sink, template <std::size_t> class StepperT>
void HybridRun<System, Sink, StepperT>::AimNextStep(const StepEnd& e, double t_target) {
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

template <HybridSystem System, class Sink, template <std::size_t> class StepperT>
auto HybridRun<System, Sink, StepperT>::Finish(Metrics& m) -> MonitorSummary<M> {
  m.switches = c_.switches;
  m.steps = c_.steps;
  MonitorSummary<M> sum;
  sum.max = c_.max;
  sum.neg_max = c_.neg_max;
  sum.end = Now();
  sum.end_fresh = FreshMonitorsAt(sys_, c_.t, c_.x);
  return sum;
}

template <HybridSystem System, class Sink, template <std::size_t> class StepperT>
std::string HybridRun<System, Sink, StepperT>::FailMessage() const {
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

}  // namespace hrimpact::detail
