// The JSON keys of a robot with finite mass (docs/model.md §11), one place for the metrics
// JSON and the assessment's (private header).
#pragma once

#include <nlohmann/json.hpp>

#include "hrimpact/core/motion.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact::detail {

/// robot_mass, drive_force, reached_depth and robot_speed_at_peak into `j`; nothing for a
/// prescribed robot (its outputs stay as they were).
inline void RobotBodyKeys(const RobotMotion& robot, const Metrics& m, nlohmann::json& j) {
  if (!robot.finite_mass()) return;
  j["robot_mass"] = robot.robot_mass;
  j["drive_force"] = robot.drive_force;
  j["reached_depth"] = m.reached_depth;
  j["robot_speed_at_peak"] = m.robot_speed_at_peak;
}

}  // namespace hrimpact::detail
