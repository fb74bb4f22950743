// Per-model simulation entry points (private).
#pragma once

#include <cstddef>
#include <span>

#include "hrimpact/core/simulate.hpp"

namespace hrimpact::detail {

void SimulatePmla(const PmlaParams& p, const PmlaConstants& k, const Scenario& sc,
                  const SimOptions& opt, SimResult& res);
void SimulateHuman(const HumanParams& p, const HumanConstants& k, const Scenario& sc,
                   const SimOptions& opt, SimResult& res);

/// The same for many scenarios, each into its own result (res[i] for sc[i]), several at
/// a time (engine/hybrid_batch.hpp): the results are those of one call per scenario.
void SimulatePmlaBatch(const PmlaParams& p, const PmlaConstants& k,
                       std::span<const Scenario* const> sc, const SimOptions& opt,
                       std::span<SimResult* const> res);
void SimulateHumanBatch(const HumanParams& p, const HumanConstants& k,
                        std::span<const Scenario* const> sc, const SimOptions& opt,
                        std::span<SimResult* const> res);

/// What a scenario's robot makes of an arm system: a body of finite mass, a reactive
/// motion (its detection witness armed), or a prescribed motion. Each is a system type
/// of its own, so it selects the model's system and groups a batch.
enum RobotKind { kRobotBody, kRobotDetect, kRobotPrescribed };
inline int RobotKindOf(const Scenario& sc) {
  if (sc.robot.finite_mass()) return kRobotBody;
  return sc.robot.kind == MotionKind::kReactive ? kRobotDetect : kRobotPrescribed;
}

/// Calls run(kind, first, count) for each maximal stretch of consecutive scenarios of the
/// same RobotKindOf: a batch runs each system type in lanes of its own.
template <class Run>
void ForStretchesOfRobotKind(std::span<const Scenario* const> sc, Run run) {
  for (std::size_t a = 0; a < sc.size();) {
    const int k = RobotKindOf(*sc[a]);
    std::size_t b = a + 1;
    while (b < sc.size() && RobotKindOf(*sc[b]) == k) ++b;
    run(k, a, b - a);
    a = b;
  }
}

}  // namespace hrimpact::detail
