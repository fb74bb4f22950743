// The hybrid integrator: adaptive dopri5 with dense output between mode switches, and
// event location by root finding on the dense output (private header).
//
// The stepper is Boost.Odeint's runge_kutta_dopri5 over std::array (array_algebra) under
// its controlled_runge_kutta, with its dense-output interpolant: for 2–5 states the whole
// cost is the right-hand side (≈ 10–20 ns here) and the bookkeeping around it; odeint
// over std::array keeps everything on the stack (no allocation) and inlines it. We drive
// the controlled stepper ourselves (as odeint's dense_output_runge_kutta does) so that
// the FSAL derivative at each step's end is ours to read. SUNDIALS CVODE costs ≈ 1 µs
// per step for such tiny systems (its N_Vector machinery dominates) and its Debian
// package pulls ~140 packages; it is not used.
//
// The System (a model in one hybrid mode) provides:
//   using State = std::array<double, N>;  static constexpr int kNumWitness;
//   void operator()(const State& x, State& dxdt, double t) const;  // smooth RHS of the mode
//   void Witnesses(double t, const State& x, std::array<double, kNumWitness>& g) const;
//        // g[k] > 0: no event; an event is g[k] crossing to <= 0. Inactive: +1.
//   void Probe(double t, const State& x, const State& dxdt,
//              std::array<double, kNumWitness>& g, Observables& o) const;
//        // Witnesses and Observe at one point, sharing the kinematics
//   void Apply(int k, double t, State& x, SimResult& res);  // reset map of event k
//   void InitModes(double t, State& x);       // consistent modes at t (start, restarts)
//   Observables Observe(double t, const State& x, const State& dxdt) const;
//   Sample MakeSample(double t, const State& x) const;
//   bool Stationary() const;  // nothing changes any more (robot stopped, joints stuck)
//   long rhs_evals;           // counter incremented by operator()
//   void Finish(double t, const State& x, Metrics& m) const;  // model-specific metrics
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include <boost/numeric/odeint.hpp>
#include <fmt/format.h>

#include "hrimpact/simulate.hpp"

namespace hrimpact::detail {

/// Observable quantities and their time derivatives, for locating extrema.
struct Observables {
  double force, dforce;  // F [N], dF/dt
  double disp, ddisp;    // [m], [m/s]
  double vel, dvel;      // [m/s], [m/s^2]
  double rotation;       // max |joint angle| [rad]
};

/// Illinois (modified regula falsi) root of f on [a, b] with f(a) > 0 >= f(b).
/// Returns the bracket end b' with f(b') <= 0 and b' - a' <= tol.
///
/// As in SUNDIALS CVODE's root finder, every trial point is kept at least tol/2 inside
/// the bracket: once the secant has converged onto the root from one side, the next
/// trial lands tol/2 beyond it and closes the bracket. Without this a nearly linear
/// witness (the robot's stop, t_imp - t) took ~15 evaluations to shrink the bracket
/// from the far side; with it, 2–4.
template <class F>
double RootIllinois(F&& f, double a, double fa, double b, double fb, double tol) {
  const double half = 0.5 * tol;
  int side = 0;
  for (int it = 0; it < 200 && (b - a) > tol; ++it) {
    double c = (a * fb - b * fa) / (fb - fa);
    if (std::isnan(c)) c = 0.5 * (a + b);
    c = std::clamp(c, a + half, b - half);  // b - a > tol: a non-empty range
    const double fc = f(c);
    if (fc == 0) return c;  // exact root
    if (fc > 0) {
      a = c;
      fa = fc;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = c;
      fb = fc;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
    // Guarantee progress: if the bracket shrinks slowly, bisect once.
    if (it % 8 == 7 && (b - a) > tol) {
      const double m = 0.5 * (a + b);
      const double fm = f(m);
      if (fm > 0) { a = m; fa = fm; } else { b = m; fb = fm; }
      side = 0;
    }
  }
  return b;
}

/// Tracks a maximum of one observable q over the continuous solution.
struct ExtremumTracker {
  double value = -std::numeric_limits<double>::infinity();
  double time = 0;
  void Offer(double t, double q) {
    if (q > value) {
      value = q;
      time = t;
    }
  }
};

/// Boost.Odeint's Dormand–Prince 5(4) (FSAL, controlled, 4th-order dense output), driven
/// step by step the way odeint's dense_output_runge_kutta drives it, but keeping the
/// state/derivative pairs here so that the FSAL derivative at a step's end is visible
/// (observables there cost no extra right-hand side) and a failed step-size adjustment
/// is a status instead of an exception.
template <std::size_t N>
class Dopri5 {
 public:
  using State = std::array<double, N>;

  Dopri5(double eps_abs, double eps_rel, double max_dt)
      : controlled_(ErrorChecker(eps_abs, eps_rel), StepAdjuster(max_dt), Stepper()) {}

  /// Starts at (t, x) whose derivative is dxdt, with a first trial step dt.
  void Initialize(const State& x, const State& dxdt, double t, double dt) {
    x1_ = x;
    k1_ = dxdt;
    t1_ = t;
    dt_ = dt;
  }

  /// One accepted step (retrying rejected ones). Returns false when the step size
  /// could not be adjusted within 500 tries (where odeint would throw
  /// step_adjustment_error).
  template <class Sys>
  bool DoStep(Sys& sys) {
    namespace odeint = boost::numeric::odeint;
    x0_ = x1_;
    k0_ = k1_;
    t0_ = t1_;
    double t = t0_;
    bool rejected = false;
    for (int tries = 0; tries < 500; ++tries) {
      const double dt_try = dt_;
      if (controlled_.try_step(std::ref(sys), x0_, k0_, t, x1_, k1_, dt_) != odeint::success) {
        rejected = true;
        continue;
      }
      // odeint accepts a step whose error estimate is NaN (NaN > 1 is false): a trial step
      // so long that the right-hand side overflowed (e.g. exp of a Stribeck term). Reject
      // it and try a quarter of it.
      if (!AllFinite(x1_) || !AllFinite(k1_)) {
        dt_ = (t - t0_) / 4;
        t = t0_;
        continue;
      }
      t1_ = t;
      // As in Hairer & Wanner's DOPRI5: no step increase right after a rejection, which
      // otherwise alternates rejected and accepted steps (e.g. approaching slip -> stick).
      if (rejected) dt_ = std::min(dt_, dt_try);
      return true;
    }
    return false;
  }

  static bool AllFinite(const State& s) {
    for (double v : s)
      if (!std::isfinite(v)) return false;
    return true;
  }

  /// Dense output at t in [t_old, t_new] (odeint's dopri5 interpolant).
  [[gnu::flatten]] void CalcState(double t, State& x) const {
    controlled_.stepper().calc_state(t, x, x0_, k0_, t0_, x1_, k1_, t1_);
  }

  const State& state() const { return x1_; }       ///< at the step's end
  const State& deriv() const { return k1_; }       ///< RHS at the step's end (FSAL)
  double time() const { return t1_; }               ///< the step's end
  double previous_time() const { return t0_; }      ///< the step's start
  double next_step() const { return dt_; }          ///< proposed next step size
  void limit_next_step(double dt) { dt_ = std::min(dt_, dt); }
  /// Discards the last step: back to its start, next trial step dt.
  void Retry(double dt) {
    x1_ = x0_;
    k1_ = k0_;
    t1_ = t0_;
    dt_ = dt;
  }

 private:
  using Stepper = boost::numeric::odeint::runge_kutta_dopri5<
      State, double, State, double, boost::numeric::odeint::array_algebra>;
  using ErrorChecker =
      boost::numeric::odeint::default_error_checker<double, boost::numeric::odeint::array_algebra,
                                                    boost::numeric::odeint::default_operations>;
  /// The step-size rule after an accepted step: Hairer & Wanner's (DOPRI5), dt *= 0.9
  /// err^(-1/5) on every accepted step, growth at most x4.5. odeint's default keeps dt
  /// unchanged for 0.5 <= err <= 1, so the error creeps up to a rejection, every few
  /// steps (default human scenario: 4 rejections); shrinking the step as soon as err
  /// exceeds 0.59 avoids them.
  struct StepAdjuster : boost::numeric::odeint::default_step_adjuster<double, double> {
    using Base = boost::numeric::odeint::default_step_adjuster<double, double>;
    using Base::Base;
    double increase_step(double dt, double error, const int stepper_order) const {
      const double clamp = stepper_order == 5 ? 3.2e-4 : std::pow(5.0, -stepper_order);
      // A step-size factor needs no more than float precision: powf is a third of
      // pow's cost (which was 5-8 % of a simulation); the clamp needs no pow at all.
      dt *= error <= clamp ? 4.5
                           : 0.9 * static_cast<double>(std::pow(
                                       static_cast<float>(error), -1.0f / stepper_order));
      if (m_max_dt != 0) dt = std::min(dt, m_max_dt);
      return dt;
    }
  };
  using Controlled =
      boost::numeric::odeint::controlled_runge_kutta<Stepper, ErrorChecker, StepAdjuster>;

  mutable Controlled controlled_;  // calc_state reads the last step's stages (const in use)
  State x0_{}, k0_{}, x1_{}, k1_{};
  double t0_ = 0, t1_ = 0, dt_ = 0;
};

/// `steps` bare steps of the controlled dopri5 on `sys` from (t, x), with Simulate's
/// default absolute-tolerance scale and largest step: the integrator's floor for the
/// benchmarks (no witnesses, events, extrema or samples). Returns a checksum.
template <class System>
double BareSteps(System& sys, typename System::State x, double t, int steps, double rtol) {
  const SimOptions defaults;
  typename System::State dx{};
  sys(x, dx, t);
  Dopri5<std::tuple_size_v<typename System::State>> st(rtol * defaults.atol_scale, rtol,
                                                        defaults.max_step);
  st.Initialize(x, dx, t, 1e-3);
  for (int i = 0; i < steps; ++i)
    if (!st.DoStep(sys)) break;
  return st.state()[0] + st.time();
}

inline constexpr double kRetryMinStep = 1e-12;  // [s] shortest step retried for a witness
inline constexpr double kEventAim = 1.25;       // next step <= 1.25 x predicted crossing
inline constexpr double kEventAimFloor = 1e-3;  // ... but >= 1e-3 max_step

template <class System>
void RunHybrid(System& sys, const Scenario& sc, const SimOptions& opt, SimResult& res) {
  using State = typename System::State;
  constexpr int K = System::kNumWitness;
  using Witness = std::array<double, K>;

  Metrics& m = res.metrics;
  const double t_end = sc.t_end;
  const bool at_times = opt.sample_times != nullptr;  // SimulateAt: given sorted times
  const bool store = opt.store_samples && (opt.output_dt > 0 || at_times);
  const double dt_out = opt.output_dt;
  long n_out = 0;  // samples are at k * dt_out, k < n_grid, then t_end
  long n_grid = 0;
  long n_total = 0;
  if (store && at_times) {
    n_grid = static_cast<long>(opt.n_sample_times);
    n_total = n_grid;
  } else if (store) {
    n_grid = static_cast<long>(std::floor(t_end / dt_out * (1 + 1e-12))) + 1;
    const bool extra = (n_grid - 1) * dt_out < t_end * (1 - 1e-12);
    n_total = n_grid + (extra ? 1 : 0);
  }
  if (store) res.samples.reserve(static_cast<std::size_t>(n_total));
  auto sample_time = [&](long k) {
    return at_times ? opt.sample_times[k] : k < n_grid ? k * dt_out : t_end;
  };

  State x{};
  double t = 0;
  sys.InitModes(t, x);

  Dopri5<std::tuple_size_v<State>> stepper(opt.rtol * opt.atol_scale, opt.rtol, opt.max_step);
  ExtremumTracker f_max, d_max, v_max, v_min;
  double max_rot = 0;

  auto fail = [&](SimStatus st, std::string msg) {
    res.status = st;
    res.message = std::move(msg);
  };
  auto is_finite = [](const State& s) {
    for (double v : s)
      if (!std::isfinite(v)) return false;
    return true;
  };

  // Observables (with derivatives) at a point of the current mode.
  State dxdt{};
  auto observe = [&](double tt, const State& xs) {
    sys(xs, dxdt, tt);
    return sys.Observe(tt, xs, dxdt);
  };
  // Time of an interior maximum of sign·q on the current step's [a, b]: the root of
  // sign·dq/dt (da > 0 at a, db < 0 at b) on the dense output.
  State xi{};
  auto extremum_time = [&](auto get_dq, double sign, double a, double da, double b, double db) {
    auto h = [&](double tt) {
      stepper.CalcState(tt, xi);
      return sign * get_dq(observe(tt, xi));
    };
    return RootIllinois(h, a, da, b, db, 1e-13 * std::max(1.0, b));
  };
  auto offer = [&](double tt, const Observables& o) {
    f_max.Offer(tt, o.force);
    d_max.Offer(tt, o.disp);
    v_max.Offer(tt, o.vel);
    v_min.Offer(tt, -o.vel);
    max_rot = std::max(max_rot, o.rotation);
  };
  // Emit the samples with times in (.., tb] from the current step's dense output.
  auto emit_dense = [&](double tb) {
    while (n_out < n_total) {
      const double ts = sample_time(n_out);
      if (!(ts <= tb)) break;
      State xd;
      stepper.CalcState(ts, xd);
      res.samples.push_back(sys.MakeSample(ts, xd));
      ++n_out;
    }
  };
  // Emit the samples with times in (.., tb] of a constant state (t = 0, stationary):
  // one sample computed, then copied with its time changed.
  auto emit_constant = [&](double tb) {
    if (n_out >= n_total || !(sample_time(n_out) <= tb)) return;
    Sample s = sys.MakeSample(sample_time(n_out), x);
    while (n_out < n_total) {
      const double ts = sample_time(n_out);
      if (!(ts <= tb)) break;
      s.t = ts;
      res.samples.push_back(s);
      ++n_out;
    }
  };

  double dt_guess = std::min(1e-5, opt.max_step);
  long steps = 0;
  int switches = 0;
  emit_constant(0.0);

  // Observables at the current (t, x) in the current modes, valid unless a switch
  // happened since they were computed.
  Observables o_last{};
  bool o_last_valid = false;

  // Event k at (t, x): reset map, then consistent modes. False when the chattering
  // guard trips (the result says so).
  auto switch_modes = [&](int k) {
    sys.Apply(k, t, x, res);
    sys.InitModes(t, x);
    o_last_valid = false;
    if (++switches > opt.max_switches) {
      fail(SimStatus::kTooManySwitches,
           fmt::format("more than {} mode switches by t = {:.9g} s (chattering)",
                       opt.max_switches, t));
      return false;
    }
    return true;
  };

  // Phases: integrate from t with the current modes until an event or t_end.
  while (t < t_end) {
    // Phase start: the derivative serves the stepper (FSAL) and the observables.
    sys(x, dxdt, t);
    Witness g0{}, g1{};
    Observables o0{}, o1{};
    sys.Probe(t, x, dxdt, g0, o0);
    // A witness already strictly beyond its surface makes the new modes inconsistent
    // (two switches within the event tolerance of each other, or a reset that moves
    // another witness across its surface): it switches now, at t. A witness exactly on
    // its surface, like d·ω = 0 at the start of a slip, is handled by arming, below.
    int k_now = -1;
    for (int k = 0; k < K && k_now < 0; ++k)
      if (g0[k] < 0) k_now = k;
    if (k_now >= 0) {
      if (!switch_modes(k_now)) return;
      continue;
    }
    if (sys.Stationary()) {
      // Robot stopped and every joint stuck: the state is constant for all later time.
      o_last = o0;
      o_last_valid = true;
      offer(t, o_last);
      emit_constant(t_end);
      t = t_end;
      break;
    }
    stepper.Initialize(x, dxdt, t, dt_guess);
    std::array<bool, K> armed{};
    for (int k = 0; k < K; ++k) armed[k] = g0[k] > 0;
    offer(t, o0);
    Witness g_prev = g0;  // witnesses at the current step's start (cached)

    bool phase_done = false;
    while (!phase_done) {
      if (steps >= opt.max_steps) {
        fail(SimStatus::kTooManySteps,
             fmt::format("more than {} integration steps at t = {:.9g} s", opt.max_steps, t));
        return;
      }
      if (!stepper.DoStep(sys)) {
        fail(SimStatus::kStepUnderflow,
             fmt::format("step size underflow (tolerance rtol = {:g} not met) at t = {:.9g} s",
                         opt.rtol, t));
        return;
      }
      const double ta = stepper.previous_time(), tb1 = stepper.time();
      ++steps;
      dt_guess = stepper.next_step();
      if (!is_finite(stepper.state())) {
        fail(SimStatus::kNonFinite, fmt::format("non-finite state at t = {:.9g} s", tb1));
        return;
      }
      if (tb1 - ta <= 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, ta)) {
        fail(SimStatus::kStepUnderflow, fmt::format("step size underflow at t = {:.9g} s", ta));
        return;
      }
      // The step's end, clipped to t_end. Unclipped, the FSAL derivative gives the
      // observables there for free.
      const bool last = tb1 >= t_end;
      const double tb = last ? t_end : tb1;
      State xb;
      bool o1_valid = false;
      if (last) {
        stepper.CalcState(tb, xb);
        sys.Witnesses(tb, xb, g1);
      } else {
        xb = stepper.state();
        sys.Probe(tb, xb, stepper.deriv(), g1, o1);
        o1_valid = true;
      }

      // The root of witness k on [a, b] (g > 0 at a, <= 0 at b) on the dense output.
      auto witness_root = [&](int k, double a, double ga, double b, double gb) {
        auto gk = [&](double tt) {
          Witness gg{};
          stepper.CalcState(tt, xi);
          sys.Witnesses(tt, xi, gg);
          return gg[k];
        };
        return RootIllinois(gk, a, ga, b, gb, opt.event_tol);
      };
      // Earliest event in (ta, tb].
      bool retry = false;
      int k_ev = -1;
      double t_ev = tb;
      for (int k = 0; k < K; ++k) {
        if (armed[k]) {
          if (g1[k] <= 0) {
            const double ga = g_prev[k];
            if (ga <= 0) {  // crossed at the step's start (restart point)
              if (ta <= t_ev) { t_ev = ta; k_ev = k; }
              continue;
            }
            const double tr = witness_root(k, ta, ga, tb, g1[k]);
            if (tr < t_ev || k_ev < 0) { t_ev = tr; k_ev = k; }
          }
        } else if (g1[k] > 0) {
          armed[k] = true;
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
      if (retry) {
        stepper.Retry((tb - ta) / 8);
        continue;
      }
      // A witness that dips below zero and comes back within one step is invisible at
      // the step's ends. For the unilateral contact while pushing the witness is the
      // force itself, whose derivative is known: an interior minimum (F' < 0 at ta,
      // F' > 0 at tb) with F <= 0 there is a loss of contact before it.
      if (const int kf = sys.ForceWitness(); kf >= 0 && armed[kf] && g_prev[kf] > 0 && g1[kf] > 0) {
        const Observables ob = o1_valid ? o1 : observe(tb, xb);
        const double da = -o0.dforce, db = -ob.dforce;
        if (da > 0 && db < 0) {
          const double tm =
              extremum_time([](const Observables& o) { return o.dforce; }, -1.0, ta, da, tb, db);
          Witness gm{};
          stepper.CalcState(tm, xi);
          sys.Witnesses(tm, xi, gm);
          if (gm[kf] <= 0) {
            const double tr = witness_root(kf, ta, g_prev[kf], tm, gm[kf]);
            if (tr < t_ev || k_ev < 0) { t_ev = tr; k_ev = kf; }
          }
        }
      }
      // Any other armed witness already <= 0 at the event's time crossed before it (and
      // may be positive again by tb, unseen at the step's end): locate it; repeat until
      // no witness precedes the event.
      for (int pass = 0; k_ev >= 0 && t_ev > ta && pass < K; ++pass) {
        Witness ge{};
        stepper.CalcState(t_ev, xi);
        sys.Witnesses(t_ev, xi, ge);
        int k2 = -1;
        double t2 = t_ev;
        for (int k = 0; k < K; ++k) {
          if (k == k_ev || !armed[k] || !(g_prev[k] > 0) || ge[k] > 0) continue;
          const double tr = witness_root(k, ta, g_prev[k], t_ev, ge[k]);
          if (tr < t2) { t2 = tr; k2 = k; }
        }
        if (k2 < 0) break;
        t_ev = t2;
        k_ev = k2;
      }

      const double t_stop = (k_ev >= 0) ? t_ev : tb;
      State xs;
      if (t_stop == tb1) {
        xs = stepper.state();
      } else {
        stepper.CalcState(t_stop, xs);
        o1_valid = false;
      }
      if (!o1_valid) o1 = observe(t_stop, xs);

      // Extrema of the observables inside (ta, t_stop): roots of their derivatives.
      auto interior_max = [&](auto get_q, auto get_dq, ExtremumTracker& tr, double sign) {
        const double da = sign * get_dq(o0), db = sign * get_dq(o1);
        if (da > 0 && db < 0) {
          const double tm = extremum_time(get_dq, sign, ta, da, t_stop, db);
          stepper.CalcState(tm, xi);
          tr.Offer(tm, sign * get_q(observe(tm, xi)));
        }
      };
      if (t_stop > ta) {
        interior_max([](const Observables& o) { return o.force; },
                     [](const Observables& o) { return o.dforce; }, f_max, 1.0);
        interior_max([](const Observables& o) { return o.disp; },
                     [](const Observables& o) { return o.ddisp; }, d_max, 1.0);
        interior_max([](const Observables& o) { return o.vel; },
                     [](const Observables& o) { return o.dvel; }, v_max, 1.0);
        interior_max([](const Observables& o) { return o.vel; },
                     [](const Observables& o) { return o.dvel; }, v_min, -1.0);
      }
      offer(t_stop, o1);
      emit_dense(t_stop);
      if (k_ev < 0 && !last) {
        // Aim the next step just past the earliest predicted crossing (witness
        // extrapolated linearly from this step). Past a switch the mode's right-hand
        // side is unphysical (e.g. Stribeck friction with the wrong sign of ω), so a
        // step reaching far beyond it is rejected; the part beyond the event is
        // discarded anyway, so a shorter step costs nothing.
        double tau = std::numeric_limits<double>::infinity();
        for (int k = 0; k < K; ++k)
          if (armed[k] && g1[k] > 0 && g1[k] < g_prev[k])
            tau = std::min(tau, g1[k] * (tb - ta) / (g_prev[k] - g1[k]));
        if (tau < stepper.next_step())
          stepper.limit_next_step(std::max(kEventAim * tau, kEventAimFloor * opt.max_step));
      }
      o0 = o1;
      g_prev = g1;
      t = t_stop;
      x = xs;
      o_last = o1;
      o_last_valid = true;

      if (k_ev >= 0) {
        if (!switch_modes(k_ev)) return;  // a new phase starts at t
        phase_done = true;
      } else if (last) {
        phase_done = true;
      }
    }
  }

  // Final values at t_end (in the final modes).
  const Observables of = o_last_valid ? o_last : observe(t_end, x);
  m.final_force = of.force;
  m.final_disp = of.disp;
  m.peak_force = f_max.value;
  m.t_peak_force = f_max.time;
  m.max_disp = d_max.value;
  m.t_max_disp = d_max.time;
  if (v_max.value >= v_min.value) {
    m.peak_vel = v_max.value;
    m.t_peak_vel = v_max.time;
  } else {
    m.peak_vel = v_min.value;
    m.t_peak_vel = v_min.time;
  }
  m.max_rotation = max_rot;
  m.switches = switches;
  m.steps = steps;
  sys.Finish(t_end, x, m);
  m.rhs_evals = sys.rhs_evals;
}

}  // namespace hrimpact::detail
