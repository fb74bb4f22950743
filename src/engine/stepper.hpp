// What the hybrid driver (hybrid.hpp) asks of an integrator, as code: the Stepper concept
// (private header). dopri5.hpp and dop853.hpp are the two steppers; SimOptions::method
// picks one.
//
// A stepper integrates one smooth system step by step with error control and keeps its
// last step: the states and right-hand sides at both ends (the derivative at the end is
// the FSAL stage, so the driver's observables there cost no right-hand side), the error
// estimate it accepted the step on, and a dense output over the step for the driver's
// root finding and samples. It is trivially copyable (a real-time session's snapshot
// holds the step in progress) and allocates nothing.
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <tuple>
#include <type_traits>

#include "hrimpact/core/simulate.hpp"

namespace hrimpact::detail {

/// True when every component is finite.
template <std::size_t N>
bool AllFinite(const std::array<double, N>& s) {
  for (double v : s)
    if (!std::isfinite(v)) return false;
  return true;
}

/// The contract of a stepper S over the system type Sys (a callable sys(x, dxdt, t)):
///   S(eps_abs, eps_rel, max_dt): the error control's tolerances and the largest step.
///   Initialize(x, dxdt, t, dt): start at (t, x) with derivative dxdt, first trial step dt.
///   DoStep(sys): one accepted step (rejected ones retried); false: no step size found.
///   error(): the accepted step's normalized error estimate (<= 1).
///   CalcState(sys, t, x): the dense output at t in [previous_time(), time()]; a stepper
///     whose interpolant needs extra stages evaluates them with sys on first use.
///   state()/deriv(): the state and its derivative (FSAL) at the step's end, time().
///   Retry(dt): discard the last step, next trial dt; limit_next_step(dt), next_step().
/// Optional, for lanes (hybrid_batch.hpp): BeginStep(), FinishStep(sys) and the static
/// TrialLanes<L>(steppers, systems, results), DoStep() in single trials of several
/// steppers at once (Dopri5); a stepper without them runs its lanes one after the other.
template <class S, class Sys>
concept Stepper = std::is_trivially_copyable_v<S> &&
    requires(S& s, const S& cs, Sys& sys, const typename S::State& xc, typename S::State& x,
             double t) {
  requires std::same_as<typename S::State,
                        std::array<double, std::tuple_size_v<typename S::State>>>;
  S(t, t, t);
  s.Initialize(xc, xc, t, t);
  { s.DoStep(sys) } -> std::same_as<bool>;
  { cs.error() } -> std::same_as<double>;
  s.CalcState(sys, t, x);
  { cs.state() } -> std::same_as<const typename S::State&>;
  { cs.deriv() } -> std::same_as<const typename S::State&>;
  { cs.time() } -> std::same_as<double>;
  { cs.previous_time() } -> std::same_as<double>;
  { cs.next_step() } -> std::same_as<double>;
  s.limit_next_step(t);
  s.Retry(t);
};

/// `steps` bare steps of stepper St on `sys` from (t, x), with Simulate's default
/// absolute-tolerance scale and largest step: the integrator's floor for the benchmarks
/// (no witnesses, events, extrema or samples). Returns a checksum.
template <template <std::size_t> class St, class System>
double BareSteps(System& sys, typename System::State x, double t, int steps, double rtol) {
  const SimOptions defaults;
  typename System::State dx{};
  sys(x, dx, t);
  St<std::tuple_size_v<typename System::State>> st(rtol * defaults.atol_scale, rtol,
                                                   defaults.max_step);
  st.Initialize(x, dx, t, 1e-3);
  for (int i = 0; i < steps; ++i)
    if (!st.DoStep(sys)) break;
  return st.state()[0] + st.time();
}

}  // namespace hrimpact::detail
