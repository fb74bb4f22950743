// The motion flags shared by simulate, assess, limit, sweep and report: --motion and the
// reactive and profile parameters (docs/motions.md).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "hrimpact/core/motion.hpp"
#include "hrimpact/core/params.hpp"
#include "hrimpact/sweep/sweep.hpp"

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
/// `knots`: a profile's knots given otherwise than as the file --profile (a binding's
/// arrays); a.profile must then be non-empty (it names them in the refusals).
RobotMotion ParseMotionFlags(const MotionArgs& a, const std::string& depth,
                             const std::string& decel,
                             std::optional<ProfileKnots> knots = std::nullopt);

/// The sweep axes of the motion flags: decel sweeps `depth` and `decel` (both required,
/// the corners checked by CheckMotion); reactive sets plan.motion and takes --speed,
/// --detect-force, --latency, --brake and --retract-speed, each a value or a range
/// A:B:STEP (speed, detect force and brake required). Throws InputError naming the flag.
void AddMotionAxes(const MotionArgs& m, const std::string& depth, const std::string& decel,
                   ModelKind kind, bool random, SweepPlan& plan);

/// One line describing the motion for text output ("h = 20 mm, a = 3 m/s^2", ...).
std::string DescribeMotion(const RobotMotion& m);

}  // namespace hrimpact::cli
