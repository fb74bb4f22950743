// Batch simulations on the hybrid driver (private header): one scenario over [0, t_end]
// (RunHybrid), or many, several at a time in lanes (RunHybridLanes).
//
// Lanes: one simulation's stages form a chain, each right-hand side waiting for the one
// before, so a single run leaves most of the core's execution units idle. Independent
// scenarios fill them: each lane holds a run of its own, and when every lane wants a
// trial step the stepper takes the lanes' trials together, stage by stage across the
// lanes (Dopri5::TrialLanes); a lane whose trial was rejected retries in the next round.
// Between steps each lane runs the driver alone (its witnesses, events, extrema and
// samples), and a finished lane takes the next scenario. Each lane's arithmetic is the
// single run's, so every result is RunHybrid's bit for bit
// (tests/unit/engine/simulate_batch_test.cpp).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "engine/hybrid.hpp"

namespace hrimpact::detail {

/// One batch simulation of `sys` on scenario `sc` into `res`, as a loop of steps.
template <template <std::size_t> class StepperT, HybridSystem System>
class BatchRun {
 public:
  using Run = HybridRun<System, std::vector<Event>, StepperT>;
  using Next = typename Run::Next;

  BatchRun(System& sys, const Scenario& sc, const SimOptions& opt, SimResult& res)
      : run_(sys, opt), grid_(opt, sc.t_end, res.samples), t_end_(sc.t_end), res_(res) {}

  /// At rest at t = 0, then on to t_end until a step is wanted.
  Next Start(long max_steps) {
    typename System::State x0{};  // at rest; a model may start part of its state moving
    if constexpr (requires { run_.system().InitialState(x0); }) run_.system().InitialState(x0);
    if (!run_.Start(0.0, x0, res_.events)) return Next::kFail;
    return run_.Enter(t_end_, max_steps, res_.events, &grid_);
  }
  /// The result once the run has stopped (`last`: kDone or kFail).
  void Finish(Next last) {
    if (last == Next::kFail) {
      res_.status = run_.status();
      res_.message = run_.FailMessage();
      return;
    }
    const auto summary = run_.Finish(res_.metrics);
    run_.system().Finish(t_end_, run_.core().x, summary, res_.metrics);
    res_.metrics.rhs_evals = run_.system().rhs_evals;
  }
  Run& run() { return run_; }

 private:
  Run run_;
  SampleGrid grid_;
  double t_end_;
  SimResult& res_;
};

/// A batch simulation over [0, t_end] into `res` (events, samples, metrics) with stepper
/// StepperT.
template <template <std::size_t> class StepperT, HybridSystem System>
void RunHybridWith(System& sys, const Scenario& sc, const SimOptions& opt, SimResult& res) {
  BatchRun<StepperT, System> b(sys, sc, opt, res);
  auto n = b.Start(opt.max_steps);
  while (n == decltype(n)::kStep) n = b.run().Stepped(b.run().stepper().DoStep(sys));
  b.Finish(n);
}

/// A batch simulation with the stepper SimOptions::method names.
template <HybridSystem System>
void RunHybrid(System& sys, const Scenario& sc, const SimOptions& opt, SimResult& res) {
  WithStepper(opt.method,
              [&]<template <std::size_t> class St>() { RunHybridWith<St>(sys, sc, opt, res); });
}

inline constexpr std::size_t kLanes = 4;  // measured: 2 lanes 1.43x, 4 lanes 1.74x per step

/// RunHybridWith for each scenario sc[i] into res[i], kLanes at a time: the system of
/// scenario s is make(s); done(s, sys, r) completes r after its run (the model's own
/// metrics).
template <template <std::size_t> class StepperT, HybridSystem System, class Make, class Done>
void RunHybridLanes(std::span<const Scenario* const> sc, std::span<SimResult* const> res,
                    const SimOptions& opt, Make&& make, Done&& done) {
  using B = BatchRun<StepperT, System>;
  using Next = typename B::Next;
  using Stepper = typename B::Run::Stepper;
  struct Lane {
    std::optional<System> sys;  // before the run, which refers to it
    std::optional<B> run;
    std::size_t i = 0;
    bool busy = false;     // a scenario wants steps
    bool in_step = false;  // its stepper's step is begun, a trial rejected
  };
  std::array<Lane, kLanes> lanes;
  std::size_t next_i = 0;
  auto finish = [&](Lane& ln, Next last) {
    ln.run->Finish(last);
    done(*sc[ln.i], *ln.sys, *res[ln.i]);
  };
  // Starts scenarios in the lane until one wants a step (busy) or none is left.
  auto fill = [&](Lane& ln) {
    ln.busy = false;
    while (!ln.busy && next_i < sc.size()) {
      ln.i = next_i++;
      ln.run.reset();
      ln.sys.reset();
      ln.sys.emplace(make(*sc[ln.i]));
      ln.run.emplace(*ln.sys, *sc[ln.i], opt, *res[ln.i]);
      const Next n = ln.run->Start(opt.max_steps);
      ln.busy = n == Next::kStep;
      if (!ln.busy) finish(ln, n);
    }
  };
  auto stepped = [&](Lane& ln, bool ok) {
    ln.in_step = false;
    const Next n = ln.run->run().Stepped(ok);
    if (n != Next::kStep) {
      finish(ln, n);
      fill(ln);
    }
  };
  for (Lane& ln : lanes) fill(ln);
  for (;;) {
    std::size_t busy = 0;
    for (const Lane& ln : lanes) busy += ln.busy ? 1 : 0;
    if (busy == 0) return;
    if constexpr (requires { &Stepper::template TrialLanes<kLanes, System>; }) {
      if (busy == kLanes) {  // one trial of every lane: a new step or a retry
        std::array<Stepper*, kLanes> st;
        std::array<System*, kLanes> sy;
        std::array<int, kLanes> r;
        for (std::size_t l = 0; l < kLanes; ++l) {
          st[l] = &lanes[l].run->run().stepper();
          sy[l] = &*lanes[l].sys;
          if (!lanes[l].in_step) st[l]->BeginStep();
          lanes[l].in_step = true;
        }
        Stepper::template TrialLanes<kLanes>(st, sy, r);
        for (std::size_t l = 0; l < kLanes; ++l)
          if (r[l] != 0) stepped(lanes[l], r[l] > 0);
        continue;
      }
      for (Lane& ln : lanes) {  // the last scenarios: each on its own
        if (!ln.busy) continue;
        Stepper& st = ln.run->run().stepper();
        stepped(ln, ln.in_step ? st.FinishStep(*ln.sys) : st.DoStep(*ln.sys));
      }
    } else {
      for (Lane& ln : lanes)
        if (ln.busy) stepped(ln, ln.run->run().stepper().DoStep(*ln.sys));
    }
  }
}

/// RunHybridLanes with the stepper SimOptions::method names.
template <HybridSystem System, class Make, class Done>
void RunHybridBatch(std::span<const Scenario* const> sc, std::span<SimResult* const> res,
                    const SimOptions& opt, Make&& make, Done&& done) {
  WithStepper(opt.method, [&]<template <std::size_t> class St>() {
    RunHybridLanes<St, System>(sc, res, opt, make, done);
  });
}

}  // namespace hrimpact::detail
