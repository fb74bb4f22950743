// A batch run of an arm system, one scenario or many in lanes (private header): what the
// models' entry points do once they have chosen the system type (pmla.cpp, human.cpp).
#pragma once

#include <span>

#include "engine/hybrid_batch.hpp"
#include "models/robot_body.hpp"

namespace hrimpact::detail {

/// One scenario on the arm system Sys built from (p, k): its run and the robot's metrics.
template <class Sys, bool kBody, class Params, class Constants>
void RunArm(const Params& p, const Constants& k, const Scenario& sc, const SimOptions& opt,
            SimResult& res) {
  Sys sys(p, k, sc.contact, MotionTrack(sc.robot));
  RunHybrid(sys, sc, opt, res);
  RobotRunMetrics<kBody>(sys, sc, res.metrics);
}

/// The same for res[i] of each sc[i], in lanes (RunHybridBatch).
template <class Sys, bool kBody, class Params, class Constants>
void RunArmBatch(const Params& p, const Constants& k, std::span<const Scenario* const> sc,
                 const SimOptions& opt, std::span<SimResult* const> res) {
  RunHybridBatch<Sys>(
      sc, res, opt, [&](const Scenario& s) { return Sys(p, k, s.contact, MotionTrack(s.robot)); },
      [](const Scenario& s, const Sys& sys, SimResult& r) {
        RobotRunMetrics<kBody>(sys, s, r.metrics);
      });
}

}  // namespace hrimpact::detail
