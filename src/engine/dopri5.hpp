// Dormand–Prince 5(4) with its 4th-order dense output, one of the driver's two steppers
// (private header; the concept is stepper.hpp, the other stepper dop853.hpp).
//
// The method: J. R. Dormand, P. J. Prince, "A family of embedded Runge-Kutta formulae",
// J. Comp. Appl. Math. 6 (1980); the dense output is Shampine's, as in Hairer, Nørsett &
// Wanner, "Solving Ordinary Differential Equations I", 2nd ed., §II.6 (pp. 191-192).
// The step is the same arithmetic, operation for operation, as Boost.Odeint's
// runge_kutta_dopri5 under controlled_runge_kutta with its default_error_checker (max
// norm of |err_i| / (eps_abs + eps_rel (|x_i| + dt |x'_i|)) at the step's start), so its
// results are odeint's bit for bit; tests/unit/engine/dopri5_test.cpp holds it to that
// against odeint itself. It is written out here rather than driven through odeint
// because for 2–5 states the bookkeeping around the right-hand side is most of a step's
// cost: one loop per stage over a fixed-size array, the stages kept for the dense output,
// nothing else.
//
// SUNDIALS CVODE costs ≈ 1 µs per step for such tiny systems (its N_Vector machinery
// dominates) and its Debian package pulls ~140 packages; it is not used.

#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "engine/stepper.hpp"

namespace hrimpact::detail {

template <std::size_t N>
class Dopri5 {
 public:
  using State = std::array<double, N>;

  Dopri5(double eps_abs, double eps_rel, double max_dt)
      : eps_abs_(eps_abs), eps_rel_(eps_rel), max_dt_(max_dt) {}

  /// Starts at (t, x) whose derivative is dxdt, with a first trial step dt.
  void Initialize(const State& x, const State& dxdt, double t, double dt) {
    x1_ = x;
    k7_ = dxdt;
    t1_ = t;
    dt_ = dt;
  }

  /// One accepted step (retrying rejected ones). Returns false when the step size
  /// could not be adjusted within 500 tries.
  // Flattened: the six right-hand sides inlined into one body with the stages (as GCC
  // does on its own for a small RHS); out of line, each stage's call spills the state.
  template <class Sys>
  [[gnu::flatten]] bool DoStep(Sys& sys) {
    BeginStep();
    return FinishStep(sys);
  }

  /// DoStep() in trials, for lanes: BeginStep() starts a step from the last one's end;
  /// each trial (TrialLanes, or FinishStep for all the remaining ones) ends it, or not.
  void BeginStep() {
    x0_ = x1_;
    k1_ = k7_;
    t0_ = t1_;
    tries_ = 0;
    rejected_ = false;
  }
  /// The trials that end the step begun (DoStep's result).
  template <class Sys>
  [[gnu::flatten]] bool FinishStep(Sys& sys) {
    for (;;) {
      dt_try_ = dt_;
      if (const int r = AfterTrial(TryStep(sys)); r != 0) return r > 0;
    }
  }
  /// One trial of each of L independent steppers, each in a step begun, on their
  /// systems, the stages interleaved across the lanes (one lane's stage, then the next
  /// lane's): each system's right-hand side waits for its previous stage, so one lane
  /// leaves the core idle while its chain of stages runs, and L chains fill it. Each
  /// lane's arithmetic is DoStep's, so its steps are DoStep's bit for bit. r[l]: 1 the
  /// step is accepted, 0 it needs another trial, -1 it failed (DoStep's false).
  template <std::size_t L, class Sys>
  [[gnu::flatten]] static void TrialLanes(const std::array<Dopri5*, L>& s,
                                          const std::array<Sys*, L>& sys, std::array<int, L>& r) {
    bool fits = true;
    for (std::size_t l = 0; l < L; ++l) {
      s[l]->dt_try_ = s[l]->dt_;
      fits = fits && s[l]->TrialFits();
    }
    if (!fits) {  // a trial longer than max_dt (rare): each lane on its own
      for (std::size_t l = 0; l < L; ++l) r[l] = s[l]->AfterTrial(s[l]->TryStep(*sys[l]));
      return;
    }
    Stages(s, sys);
    for (std::size_t l = 0; l < L; ++l) r[l] = s[l]->AfterTrial(s[l]->Judge());
  }

  /// The accepted step's error estimate (max norm, <= 1).
  double error() const { return err_; }

  /// Dense output at t in [t_old, t_new] from the stages the step kept (no RHS).
  template <class Sys>
  void CalcState(Sys& /*sys*/, double t, State& x) const {
    const double dt = t1_ - t0_;
    const double theta = (t - t0_) / dt;
    const Weights w = DenseWeights(theta);
    const double w1 = dt * w.b1, w3 = dt * w.b3, w4 = dt * w.b4, w5 = dt * w.b5, w6 = dt * w.b6,
                 w7 = dt * w.b7;
    for (std::size_t i = 0; i < N; ++i)
      x[i] = x0_[i] + w1 * k1_[i] + w3 * k3_[i] + w4 * k4_[i] + w5 * k5_[i] + w6 * k6_[i] +
             w7 * k7_[i];
  }

  const State& state() const { return x1_; }    ///< at the step's end
  const State& deriv() const { return k7_; }    ///< RHS at the step's end (FSAL)
  double time() const { return t1_; }           ///< the step's end
  double previous_time() const { return t0_; }  ///< the step's start
  double next_step() const { return dt_; }      ///< proposed next step size
  void limit_next_step(double dt) { dt_ = std::min(dt_, dt); }
  /// Discards the last step: back to its start, next trial step dt.
  void Retry(double dt) {
    x1_ = x0_;
    k7_ = k1_;
    t1_ = t0_;
    dt_ = dt;
  }

 private:
  // The tableau (Dormand & Prince 1980), each entry the quotient of its two integers.
  static constexpr double a2 = 1.0 / 5, a3 = 3.0 / 10, a4 = 4.0 / 5, a5 = 8.0 / 9;
  static constexpr double b21 = 1.0 / 5;
  static constexpr double b31 = 3.0 / 40, b32 = 9.0 / 40;
  static constexpr double b41 = 44.0 / 45, b42 = -56.0 / 15, b43 = 32.0 / 9;
  static constexpr double b51 = 19372.0 / 6561, b52 = -25360.0 / 2187, b53 = 64448.0 / 6561,
                          b54 = -212.0 / 729;
  static constexpr double b61 = 9017.0 / 3168, b62 = -355.0 / 33, b63 = 46732.0 / 5247,
                          b64 = 49.0 / 176, b65 = -5103.0 / 18656;
  // The 5th-order weights (b2 = 0, b7 = 0) and the differences to the 4th-order ones.
  static constexpr double c1 = 35.0 / 384, c3 = 500.0 / 1113, c4 = 125.0 / 192, c5 = -2187.0 / 6784,
                          c6 = 11.0 / 84;
  static constexpr double dc1 = c1 - 5179.0 / 57600, dc3 = c3 - 7571.0 / 16695,
                          dc4 = c4 - 393.0 / 640, dc5 = c5 - -92097.0 / 339200,
                          dc6 = c6 - 187.0 / 2100, dc7 = -1.0 / 40;

  struct Weights {
    double b1, b3, b4, b5, b6, b7;
  };
  // Shampine's continuous extension in Hairer's form (HNW I, p. 192):
  //   b_i(θ) = A b_i ∓ C X_i(θ) (+ D for i = 1), b_7(θ) = B + C X_7(θ), with
  //   A = θ²(3 − 2θ), B = θ²(θ − 1), C = θ²(θ − 1)², D = θ(θ − 1)², X_i linear in θ.
  struct Xs {
    double x1, x3, x4, x5, x6, x7;
  };
  static Xs DenseX(double theta) {
    return {5.0 * (2558722523.0 - 31403016.0 * theta) / 11282082432.0,
            100.0 * (882725551.0 - 15701508.0 * theta) / 32700410799.0,
            25.0 * (443332067.0 - 31403016.0 * theta) / 1880347072.0,
            32805.0 * (23143187.0 - 3489224.0 * theta) / 199316789632.0,
            55.0 * (29972135.0 - 7076736.0 * theta) / 822651844.0,
            10.0 * (7414447.0 - 829305.0 * theta) / 29380423.0};
  }
  static Weights DenseWeights(double theta) {
    const Xs X = DenseX(theta);
    const double theta_m_1 = theta - 1.0;
    const double theta_sq = theta * theta;
    const double A = theta_sq * (3.0 - 2.0 * theta);
    const double B = theta_sq * theta_m_1;
    const double C = theta_sq * theta_m_1 * theta_m_1;
    const double D = theta * theta_m_1 * theta_m_1;
    return {A * c1 - C * X.x1 + D, A * c3 + C * X.x3, A * c4 - C * X.x4,
            A * c5 + C * X.x5,     A * c6 - C * X.x6, B + C * X.x7};
  }
  bool TrialFits() const { return dt_ - max_dt_ <= std::numeric_limits<double>::epsilon(); }
  // After a trial of the step begun (accepted: its result; dt_try_: its step): 1 the
  // step is done, 0 another trial, -1 failed (500 trials).
  int AfterTrial(bool accepted) {
    ++tries_;
    if (!accepted) {
      rejected_ = true;
    } else if (!AllFinite(x1_) || !AllFinite(k7_)) {
      // A trial step so long that the right-hand side overflowed (e.g. exp of a Stribeck
      // term) has a NaN error estimate, which the test err > 1 lets through: reject it
      // and try a quarter of it.
      dt_ = (t1_ - t0_) / 4;
    } else {
      // As in Hairer & Wanner's DOPRI5: no step increase right after a rejection, which
      // otherwise alternates rejected and accepted steps (e.g. approaching slip -> stick).
      if (rejected_) dt_ = std::min(dt_, dt_try_);
      return 1;
    }
    return tries_ == 500 ? -1 : 0;
  }
  // One trial step of dt_ from (t0_, x0_, k1_); on success (err <= 1) the step's end is
  // (t1_, x1_, k7_) and dt_ the next step's proposal, else dt_ is shrunk.
  template <class Sys>
  bool TryStep(Sys& sys) {
    if (!TrialFits()) {
      dt_ = max_dt_;
      return false;
    }
    Stages(std::array<Dopri5*, 1>{this}, std::array<Sys*, 1>{&sys});
    return Judge();
  }
  // The stages of a trial step of dt_ from (t0_, x0_, k1_) for each lane, stage by stage:
  // x1_ and k2_ ... k7_ (k7_ at x1_).
  template <std::size_t L, class Sys>
  static void Stages(const std::array<Dopri5*, L>& s, const std::array<Sys*, L>& sys) {
    State xt[L];
    // Stage k of every lane: its point from the earlier stages (in the tableau's order of
    // operations), then the right-hand side there at t0 + c dt into its k.
    auto stage = [&](State Dopri5::*k, double c, auto&& point) {
      for (std::size_t l = 0; l < L; ++l) {
        const Dopri5& q = *s[l];
        const double dt = q.dt_;
        for (std::size_t i = 0; i < N; ++i) xt[l][i] = point(q, dt, i);
        (*sys[l])(xt[l], s[l]->*k, q.t0_ + dt * c);
      }
    };
    stage(&Dopri5::k2_, a2,
          [](const Dopri5& q, double dt, std::size_t i) { return q.x0_[i] + dt * b21 * q.k1_[i]; });
    stage(&Dopri5::k3_, a3, [](const Dopri5& q, double dt, std::size_t i) {
      return q.x0_[i] + dt * b31 * q.k1_[i] + dt * b32 * q.k2_[i];
    });
    stage(&Dopri5::k4_, a4, [](const Dopri5& q, double dt, std::size_t i) {
      return q.x0_[i] + dt * b41 * q.k1_[i] + dt * b42 * q.k2_[i] + dt * b43 * q.k3_[i];
    });
    stage(&Dopri5::k5_, a5, [](const Dopri5& q, double dt, std::size_t i) {
      return q.x0_[i] + dt * b51 * q.k1_[i] + dt * b52 * q.k2_[i] + dt * b53 * q.k3_[i] +
             dt * b54 * q.k4_[i];
    });
    stage(&Dopri5::k6_, 1.0, [](const Dopri5& q, double dt, std::size_t i) {
      return q.x0_[i] + dt * b61 * q.k1_[i] + dt * b62 * q.k2_[i] + dt * b63 * q.k3_[i] +
             dt * b64 * q.k4_[i] + dt * b65 * q.k5_[i];
    });
    for (std::size_t l = 0; l < L; ++l) {
      Dopri5& q = *s[l];
      const double dt = q.dt_;
      for (std::size_t i = 0; i < N; ++i)
        q.x1_[i] = q.x0_[i] + dt * c1 * q.k1_[i] + dt * c3 * q.k3_[i] + dt * c4 * q.k4_[i] +
                   dt * c5 * q.k5_[i] + dt * c6 * q.k6_[i];
      (*sys[l])(q.x1_, q.k7_, q.t0_ + dt);
    }
  }
  // The error test of the trial step just staged: accepted (t1_ = t0_ + dt_, dt_ the next
  // step's proposal) or rejected (dt_ shrunk).
  bool Judge() {
    const double dt = dt_, t = t0_;
    double err = 0;
    for (std::size_t i = 0; i < N; ++i) {
      const double e = dt * dc1 * k1_[i] + dt * dc3 * k3_[i] + dt * dc4 * k4_[i] +
                       dt * dc5 * k5_[i] + dt * dc6 * k6_[i] + dt * dc7 * k7_[i];
      err = std::max(err, std::abs(e) / (eps_abs_ + eps_rel_ * (std::abs(x0_[i]) +
                                                                std::abs(dt) * std::abs(k1_[i]))));
    }
    if (err > 1.0) {
      // Shrink: 0.9 err^(-1/(q-1)) for the embedded order q = 4, at least x0.2.
      dt_ = std::min(dt * std::max(0.9 * std::pow(err, -1.0 / 3), 0.2), max_dt_);
      return false;
    }
    t1_ = t + dt;
    err_ = err;
    // Grow (Hairer & Wanner's rule): dt *= 0.9 err^(-1/5) on every accepted step, at most
    // x4.5 (odeint's default keeps dt for 0.5 <= err <= 1, so the error creeps up to a
    // rejection every few steps; shrinking as soon as err exceeds 0.59 avoids them). A
    // step-size factor needs no more than float precision: powf is a third of pow's
    // cost; the clamp (err <= 5^-5) needs no pow at all.
    dt_ = std::min(
        dt * (err <= 3.2e-4 ? 4.5
                            : 0.9 * static_cast<double>(std::pow(static_cast<float>(err), -0.2f))),
        max_dt_);
    return true;
  }

  double eps_abs_, eps_rel_, max_dt_;
  State x0_{}, x1_{};                                     // the step's ends
  State k1_{}, k2_{}, k3_{}, k4_{}, k5_{}, k6_{}, k7_{};  // its stages (k7: FSAL, at x1_)
  double t0_ = 0, t1_ = 0, dt_ = 0, err_ = 0;
  double dt_try_ = 0;      // the current trial's step
  int tries_ = 0;          // trials of the step begun
  bool rejected_ = false;  // one of them was rejected
};

}  // namespace hrimpact::detail
