// The hybrid integrator: adaptive dopri5 with dense output between mode switches, and
// event location by root finding on the dense output (private header).
//
// Why Boost.Odeint's dense-output dopri5 over std::array: for 2–5 states the whole cost
// is the right-hand side (≈ 10 ns here) and the stepper's bookkeeping; odeint over
// std::array keeps everything on the stack (no allocation, fully inlined), and its dense
// output is the 4th-order Hermite-free dopri5 interpolant we need for event location and
// metrics. SUNDIALS CVODE costs ≈ 1 µs per step for such tiny systems (its N_Vector
// machinery dominates) and its Debian package pulls ~140 packages; it is not used.
//
// The System (a model in one hybrid mode) provides:
//   using State = std::array<double, N>;  static constexpr int kNumWitness;
//   void operator()(const State& x, State& dxdt, double t) const;  // smooth RHS of the mode
//   void Witnesses(double t, const State& x, std::array<double, kNumWitness>& g) const;
//        // g[k] > 0: no event; an event is g[k] crossing to <= 0. Inactive: +1.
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
template <class F>
double RootIllinois(F&& f, double a, double fa, double b, double fb, double tol) {
  int side = 0;
  for (int it = 0; it < 200 && (b - a) > tol; ++it) {
    double c = (a * fb - b * fa) / (fb - fa);
    // Keep c strictly inside; fall back to bisection when the secant stalls.
    if (!(c > a && c < b)) c = 0.5 * (a + b);
    const double fc = f(c);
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
    if (it % 8 == 7) {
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

template <class System>
void RunHybrid(System& sys, const Scenario& sc, const SimOptions& opt, SimResult& res) {
  namespace odeint = boost::numeric::odeint;
  using State = typename System::State;
  constexpr int K = System::kNumWitness;
  using Stepper = odeint::runge_kutta_dopri5<State, double, State, double,
                                             odeint::array_algebra>;

  Metrics& m = res.metrics;
  const double t_end = sc.t_end;
  const bool store = opt.store_samples && opt.output_dt > 0;
  const double dt_out = opt.output_dt;
  long n_out = 0;  // samples are at k * dt_out, k < n_grid, then t_end
  long n_grid = 0;
  if (store) {
    n_grid = static_cast<long>(std::floor(t_end / dt_out * (1 + 1e-12))) + 1;
    const bool extra = (n_grid - 1) * dt_out < t_end * (1 - 1e-12);
    res.samples.reserve(static_cast<std::size_t>(n_grid + (extra ? 1 : 0)));
  }
  auto sample_time = [&](long k) { return k < n_grid ? k * dt_out : t_end; };
  const long n_total = store ? (((n_grid - 1) * dt_out < t_end * (1 - 1e-12)) ? n_grid + 1 : n_grid) : 0;

  State x{};
  double t = 0;
  sys.InitModes(t, x);

  auto dense = odeint::make_dense_output(opt.rtol * opt.atol_scale, opt.rtol, opt.max_step,
                                         Stepper());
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
  auto offer = [&](double tt, const Observables& o) {
    f_max.Offer(tt, o.force);
    d_max.Offer(tt, o.disp);
    v_max.Offer(tt, o.vel);
    v_min.Offer(tt, -o.vel);
    max_rot = std::max(max_rot, o.rotation);
  };
  // Emit the samples with times in (.., tb] from the current dense output.
  State xi{};
  auto emit_until = [&](double tb, bool use_dense) {
    while (n_out < n_total && sample_time(n_out) <= tb) {
      const double ts = sample_time(n_out);
      if (use_dense) {
        dense.calc_state(ts, xi);
        res.samples.push_back(sys.MakeSample(ts, xi));
      } else {
        res.samples.push_back(sys.MakeSample(ts, x));
      }
      ++n_out;
    }
  };

  double dt_guess = std::min(1e-5, opt.max_step);
  long steps = 0;
  int switches = 0;
  emit_until(0.0, false);

  // Phases: integrate from t with the current modes until an event or t_end.
  while (t < t_end) {
    if (sys.Stationary()) {
      // Robot stopped and every joint stuck: the state is constant for all later time.
      Observables o = observe(t, x);
      offer(t, o);
      emit_until(t_end, false);
      t = t_end;
      break;
    }
    dense.initialize(x, t, dt_guess);
    std::array<double, K> g0{}, g1{};
    sys.Witnesses(t, x, g0);
    std::array<bool, K> armed{};
    for (int k = 0; k < K; ++k) armed[k] = g0[k] > 0;
    Observables o0 = observe(t, x);
    offer(t, o0);

    bool phase_done = false;
    while (!phase_done) {
      if (steps >= opt.max_steps) {
        fail(SimStatus::kTooManySteps,
             fmt::format("more than {} integration steps at t = {:.9g} s", opt.max_steps, t));
        return;
      }
      double ta, tb1;
      try {
        std::tie(ta, tb1) = dense.do_step(std::ref(sys));
      } catch (const odeint::step_adjustment_error&) {
        fail(SimStatus::kStepUnderflow,
             fmt::format("step size underflow (tolerance rtol = {:g} not met) at t = {:.9g} s",
                         opt.rtol, t));
        return;
      }
      ++steps;
      dt_guess = dense.current_time_step();
      if (!is_finite(dense.current_state())) {
        fail(SimStatus::kNonFinite, fmt::format("non-finite state at t = {:.9g} s", tb1));
        return;
      }
      if (tb1 - ta <= 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, ta)) {
        fail(SimStatus::kStepUnderflow, fmt::format("step size underflow at t = {:.9g} s", ta));
        return;
      }
      // The step's end, clipped to t_end.
      const bool last = tb1 >= t_end;
      const double tb = last ? t_end : tb1;
      State xb{};
      if (last) dense.calc_state(tb, xb); else xb = dense.current_state();
      sys.Witnesses(tb, xb, g1);

      // Earliest event in (ta, tb].
      int k_ev = -1;
      double t_ev = tb;
      for (int k = 0; k < K; ++k) {
        if (armed[k]) {
          if (g1[k] <= 0) {
            const double ga = [&] {
              std::array<double, K> gg{};
              State xa{};
              dense.calc_state(ta, xa);
              sys.Witnesses(ta, xa, gg);
              return gg[k];
            }();
            if (ga <= 0) {  // crossed at the step's start (restart point)
              if (ta <= t_ev) { t_ev = ta; k_ev = k; }
              continue;
            }
            auto gk = [&](double tt) {
              std::array<double, K> gg{};
              dense.calc_state(tt, xi);
              sys.Witnesses(tt, xi, gg);
              return gg[k];
            };
            const double tr = RootIllinois(gk, ta, ga, tb, g1[k], opt.event_tol);
            if (tr < t_ev || k_ev < 0) { t_ev = tr; k_ev = k; }
          }
        } else if (g1[k] > 0) {
          armed[k] = true;
        } else if (g1[k] < 0 && steps > 0) {
          // Started on the switching surface and moved the wrong way: switch at once.
          if (ta <= t_ev || k_ev < 0) { t_ev = ta; k_ev = k; }
        }
      }

      const double t_stop = (k_ev >= 0) ? t_ev : tb;
      State xs{};
      if (t_stop == tb1) xs = dense.current_state(); else dense.calc_state(t_stop, xs);

      // Extrema of the observables inside (ta, t_stop): roots of their derivatives.
      Observables o1 = observe(t_stop, xs);
      auto interior_max = [&](auto get_q, auto get_dq, ExtremumTracker& tr, double sign) {
        const double da = sign * get_dq(o0), db = sign * get_dq(o1);
        if (da > 0 && db < 0) {
          auto h = [&](double tt) {
            dense.calc_state(tt, xi);
            return sign * get_dq(observe(tt, xi));
          };
          const double tm = RootIllinois(h, ta, da, t_stop, db, 1e-13 * std::max(1.0, t_stop));
          dense.calc_state(tm, xi);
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
      emit_until(t_stop, true);
      o0 = o1;
      t = t_stop;
      x = xs;

      if (k_ev >= 0) {
        // Reset map, then consistent modes; a new phase starts at t.
        sys.Apply(k_ev, t, x, res);
        sys.InitModes(t, x);
        if (++switches > opt.max_switches) {
          fail(SimStatus::kTooManySwitches,
               fmt::format("more than {} mode switches by t = {:.9g} s (chattering)",
                           opt.max_switches, t));
          return;
        }
        phase_done = true;
      } else if (last) {
        phase_done = true;
      }
    }
  }

  // Final values at t_end.
  Observables of = observe(t_end, x);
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
