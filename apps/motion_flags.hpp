// The motion flags shared by simulate, assess, limit, sweep and report: --motion and the
// reactive and profile parameters (docs/motions.md).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "hrimpact/core/motion.hpp"

namespace hrimpact::cli {

/// The flags' texts as given (empty: not given).
struct MotionArgs {
  std::string motion = "decel";
  std::string speed, detect_force, latency, brake, after = "hold", retract_speed, profile;
};

/// Adds --motion, --detect-force, --latency, --brake, --after, --retract-speed and
/// --profile (the command already has --speed, --depth and --decel).
void AddMotionFlags(CLI::App* cmd, MotionArgs& a);

/// The reactive motion of the flags (speed taken from --speed); throws InputError naming
/// the flag.
ReactiveParams ParseReactiveFlags(const MotionArgs& a);

/// The motion of the flags; `depth`/`decel` are --depth/--decel's texts (decel only).
/// Throws InputError naming the flag (a profile's file errors as FILE:LINE:COL).
RobotMotion ParseMotionFlags(const MotionArgs& a, const std::string& depth,
                             const std::string& decel);

/// One line describing the motion for text output ("h = 20 mm, a = 3 m/s^2", ...).
std::string DescribeMotion(const RobotMotion& m);

}  // namespace hrimpact::cli
