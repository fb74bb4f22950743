// The integrator under the hybrid driver: odeint's dopri5 with dense output, the event
// root finder and the extremum tracker (private header; the driver is hybrid.hpp).
//
// The stepper is Boost.Odeint's runge_kutta_dopri5 over std::array (array_algebra) under
// its controlled_runge_kutta, with its dense-output interpolant: for 2–5 states the whole
// cost is the right-hand side (≈ 10–20 ns here) and the bookkeeping around it; odeint
// over std::array keeps everything on the stack (no allocation) and inlines it. We drive
// the controlled stepper ourselves (as odeint's dense_output_runge_kutta does) so that
// the FSAL derivative at each step's end is ours to read. SUNDIALS CVODE costs ≈ 1 µs
// per step for such tiny systems (its N_Vector machinery dominates) and its Debian
// package pulls ~140 packages; it is not used.

#pragma once

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstddef>
#include <limits>

#include "hrimpact/core/simulate.hpp"

namespace hrimpact::detail {

/// Observable quantities and their time derivatives, for locating extrema.
struct Observables {
  double force, dforce;  // F [N], dF/dt
  double disp, ddisp;    // [m], [m/s]
  double vel, dvel;      // [m/s], [m/s^2]
  double rotation;       // max |joint angle| [rad]
  double robot_speed;    // s' [m/s] (reported at the peak force)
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
      if (fm > 0) {
        a = m;
        fa = fm;
      } else {
        b = m;
        fb = fm;
      }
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
  // Flattened: odeint's stages with the six right-hand sides inlined into one body (as
  // GCC does on its own for a small RHS); out of line, each stage's call spills the state.
  template <class Sys>
  [[gnu::flatten]] bool DoStep(Sys& sys) {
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

  const State& state() const { return x1_; }    ///< at the step's end
  const State& deriv() const { return k1_; }    ///< RHS at the step's end (FSAL)
  double time() const { return t1_; }           ///< the step's end
  double previous_time() const { return t0_; }  ///< the step's start
  double next_step() const { return dt_; }      ///< proposed next step size
  void limit_next_step(double dt) { dt_ = std::min(dt_, dt); }
  /// Discards the last step: back to its start, next trial step dt.
  void Retry(double dt) {
    x1_ = x0_;
    k1_ = k0_;
    t1_ = t0_;
    dt_ = dt;
  }

 private:
  using Stepper = boost::numeric::odeint::runge_kutta_dopri5<State, double, State, double,
                                                             boost::numeric::odeint::array_algebra>;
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
                           : 0.9 * static_cast<double>(
                                       std::pow(static_cast<float>(error), -1.0f / stepper_order));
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

}  // namespace hrimpact::detail
