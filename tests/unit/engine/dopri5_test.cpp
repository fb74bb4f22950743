// The Dormand–Prince 5(4) stepper (src/engine/dopri5.hpp) against Boost.Odeint's
// runge_kutta_dopri5 under controlled_runge_kutta: the same arithmetic, so every
// accepted step, proposed step size and dense-output value must be equal bit for bit.
#include "engine/dopri5.hpp"

#include <gtest/gtest.h>

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>

namespace hrimpact::detail {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::array<double, 3>;

// A damped pendulum driven in time plus a decaying component: nonlinear, time-dependent,
// with components of different magnitudes (so that both the absolute and the relative
// part of the error scale matter).
struct Pendulum {
  void operator()(const State& x, State& dx, double t) const {
    dx[0] = x[1];
    dx[1] = -9.81 * std::sin(x[0]) - 0.3 * x[1] + 2.0 * std::cos(3.0 * t);
    dx[2] = -40.0 * x[2] + 1e-3 * std::sin(t);
  }
};

// odeint's controlled dopri5 stepped as controlled_runge_kutta::try_step does for an
// FSAL stepper, with the step-size increase of Dopri5 (Hairer & Wanner's rule, which the
// stepper uses instead of odeint's keep-dt band; documented in dopri5.hpp).
struct OdeintReference {
  using Rk = odeint::runge_kutta_dopri5<State, double, State, double, odeint::array_algebra>;
  Rk rk;
  odeint::default_error_checker<double, odeint::array_algebra, odeint::default_operations> checker;
  odeint::default_step_adjuster<double, double> adjuster;
  State x0{}, k0{}, x1{}, k1{};
  double t0 = 0, t1 = 0, dt = 0, err = 0;

  OdeintReference(double eps_abs, double eps_rel, double max_dt)
      : checker(eps_abs, eps_rel), adjuster(max_dt) {}

  bool TryStep(Pendulum& sys) {
    if (!adjuster.check_step_size_limit(dt)) {
      dt = adjuster.get_max_dt();
      return false;
    }
    State xerr;
    rk.do_step(std::ref(sys), x0, k0, t0, x1, k1, dt, xerr);
    const double e = checker.error(rk.algebra(), x0, k0, xerr, dt);
    if (e > 1.0) {
      dt = adjuster.decrease_step(dt, e, Rk::error_order_value);
      return false;
    }
    t1 = t0 + dt;
    err = e;
    const double grow =
        e <= 3.2e-4 ? 4.5 : 0.9 * static_cast<double>(std::pow(static_cast<float>(e), -0.2f));
    dt = std::min(dt * grow, adjuster.get_max_dt());
    return true;
  }
  void Step(Pendulum& sys) {
    x0 = x1;
    k0 = k1;
    bool rejected = false;
    for (;;) {
      const double dt_try = dt;
      if (TryStep(sys)) {
        if (rejected) dt = std::min(dt, dt_try);
        t0 = t1;
        return;
      }
      rejected = true;
    }
  }
};

TEST(Dopri5, EqualsOdeintBitForBit) {
  Pendulum sys;
  const double rtol = 1e-6, atol = 1e-8, max_dt = 0.05;
  Dopri5<3> ours(atol, rtol, max_dt);
  OdeintReference ref(atol, rtol, max_dt);
  State x{1.2, 0.0, 0.5}, dx{};
  sys(x, dx, 0.0);
  ours.Initialize(x, dx, 0.0, 1e-3);
  ref.x1 = x;
  ref.k1 = dx;
  ref.dt = 1e-3;
  for (int i = 0; i < 400; ++i) {
    const double ta = ours.time();
    ASSERT_TRUE(ours.DoStep(sys));
    ref.Step(sys);
    ASSERT_EQ(ours.time(), ref.t1) << "step " << i;
    ASSERT_EQ(ours.next_step(), ref.dt) << "step " << i;
    ASSERT_EQ(ours.error(), ref.err) << "step " << i;
    for (std::size_t j = 0; j < 3; ++j) {
      ASSERT_EQ(ours.state()[j], ref.x1[j]) << "step " << i << " component " << j;
      ASSERT_EQ(ours.deriv()[j], ref.k1[j]) << "step " << i << " component " << j;
    }
    // The dense output at three interior points: odeint's calc_state on the same stages.
    for (const double f : {0.1, 0.5, 0.93}) {
      const double t = ta + f * (ours.time() - ta);
      State xo, xr;
      ours.CalcState(sys, t, xo);
      ref.rk.calc_state(t, xr, ref.x0, ref.k0, ta, ref.x1, ref.k1, ref.t1);
      for (std::size_t j = 0; j < 3; ++j) ASSERT_EQ(xo[j], xr[j]) << "step " << i;
    }
  }
  EXPECT_GT(ours.time(), 5.0);  // the run went through max-step and shrinking steps
}

}  // namespace
}  // namespace hrimpact::detail
