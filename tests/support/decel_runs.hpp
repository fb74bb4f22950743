// One simulated impact of a robot decelerating to a stop, for tests of the models.
#pragma once

#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact::testing {

/// The robot stops at `depth` [m] with deceleration `decel` [m/s^2]; simulated to `t_end`.
inline SimResult SimulateDecel(const ModelParams& params, double depth, double decel, double t_end,
                               const SimOptions& options = {}) {
  Scenario sc;
  sc.robot = RobotMotion::Decel(depth, decel);
  sc.t_end = t_end;
  SimData ws;
  return Simulate(params, sc, options, ws);
}

}  // namespace hrimpact::testing
