// Raw right-hand-side evaluation loops, for measuring ns per RHS evaluation (benchmarks,
// `hrimpact bench` and bench/): not part of a simulation's API.
#pragma once

#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact {

/// Evaluates the PMLA's right-hand side (elbow slipping) `n` times along a chained
/// state, each evaluation depending on the previous one as the stages of a step
/// do. Returns a checksum (keeps the loop from being optimized away).
double PmlaRhsProbe(const PmlaParams& p, const Scenario& sc, long n);
/// Same for the human arm (both joints slipping).
double HumanRhsProbe(const HumanParams& p, const Scenario& sc, long n);

/// The integrator's floor: `steps` accepted steps of the stepper `method` names (the same
/// stepper, tolerances rtol and rtol * 1e-2, and step-size rule as Simulate) on the
/// slipping model, with nothing else: no witnesses, events, extrema or samples. Adds the
/// RHS evaluations made to `rhs_evals`; returns a checksum.
double PmlaStepperProbe(const PmlaParams& p, const Scenario& sc, int steps, double rtol,
                        Method method, long& rhs_evals);
double HumanStepperProbe(const HumanParams& p, const Scenario& sc, int steps, double rtol,
                         Method method, long& rhs_evals);

}  // namespace hrimpact
