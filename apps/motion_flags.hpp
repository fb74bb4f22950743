// The motion flags shared by simulate, assess, limit, sweep and report: --motion and the
// reactive and profile parameters (docs/motions.md).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <span>
#include <string>

#include "cli_common.hpp"
#include "hrimpact/core/motion.hpp"
#include "hrimpact/core/params.hpp"
#include "hrimpact/core/request.hpp"
#include "hrimpact/data/profile_csv.hpp"
#include "hrimpact/safety/assessment.hpp"
#include "hrimpact/sweep/sweep.hpp"

namespace hrimpact::cli {

/// The flags' texts as given (empty: not given).
struct MotionArgs {
  std::string motion = "decel";
  std::string speed, detect_force, latency, brake, after = "hold", retract_speed, profile;
  std::string profile_columns, profile_scale;
  std::string robot_mass, drive_force;  ///< decel, reactive: the robot's body (docs/model.md §11)
};

/// Adds --motion, --detect-force, --latency, --brake, --after, --retract-speed,
/// --profile, --profile-columns, --profile-scale, --robot-mass and --drive-force (the
/// command adds --speed, --depth and --decel itself).
void AddMotionFlags(CLI::App* cmd, MotionArgs& a);

/// Adds --depth and --speed (into a.speed) as simulate and assess take them: the stop depth,
/// or the contact speed instead (decel: h = V^2/(2a); reactive: its speed).
void AddDepthSpeedFlags(CLI::App* cmd, std::string& depth, MotionArgs& a);

/// The request layer's fields (MotionSpec, the limit search's range) and their flags.
std::span<const FieldFlag> MotionFieldFlags();
/// A request-layer message with its fields named as flags ("detect_force: required by
/// motion reactive" -> "--detect-force: required by --motion reactive").
std::string MotionFlagsMessage(const std::string& message);
/// ResolveMotion (include/hrimpact/core/request.hpp), its errors naming the flags.
RobotMotion ResolveMotionFlags(const MotionSpec& spec);

/// The reactive motion of the flags (speed taken from --speed); throws InputError naming
/// the flag. `defaults` null: --speed, --detect-force and --brake are required; otherwise
/// a flag not given keeps its value there, and --retract-speed is accepted with --after
/// hold (a start value: the FMU's `after` can be changed by its importer).
ReactiveParams ParseReactiveFlags(const MotionArgs& a, const ReactiveParams* defaults = nullptr);

/// --motion's kind; throws InputError naming the flag for an unknown one.
MotionKind ParseMotionKindFlag(const std::string& text);

/// Throws InputError "FLAG: not used by --motion KIND" for the first flag of another
/// motion among the motion flags.
void RefuseOtherMotionFlags(const MotionArgs& a, MotionKind kind);

/// --profile-columns CH=COLUMN,... and --profile-scale CH=FACTOR,... (CH: t, s, v; a
/// factor is a nonzero number or a unit of the channel's quantity: ms, mm, mm/s), the
/// way a campaign's [channels] map and scale its CSV columns. Throws InputError naming
/// the flag.
ProfileColumns ParseProfileColumnFlags(const MotionArgs& a);

/// The motion of the flags; `depth`/`decel` are --depth/--decel's texts (decel only).
/// Throws InputError naming the flag (a profile's file errors as FILE:LINE:COL).
/// `knots`: a profile's knots given otherwise than as the file --profile (a binding's
/// arrays); a.profile must then be non-empty (it names them in the refusals).
RobotMotion ParseMotionFlags(const MotionArgs& a, const std::string& depth,
                             const std::string& decel,
                             std::optional<ProfileKnots> knots = std::nullopt);

/// limit's scenario and search options of its flags' texts (`t_end` null: each
/// candidate its settled window): decel searches the stop depth (max_depth, or max_speed
/// as its upper end), reactive the contact speed (up to max_speed); a profile has nothing
/// to search and is refused. Returns the motion searched; throws InputError naming the flag.
MotionKind LimitSetup(const MotionArgs& motion, const std::string& decel,
                      const std::string& max_depth, const std::string& min_speed,
                      const std::string& max_speed, const std::string& contact,
                      const std::string* t_end, Scenario& sc, LimitOptions& lim);

/// Adds the flags AddMotionAxes reads: --depth and --decel, --motion (decel | reactive) and
/// the reactive inputs, each a value or a range A:B:STEP.
void AddMotionAxisFlags(CLI::App* cmd, std::string& depth, std::string& decel, MotionArgs& m);

/// The sweep axes of the motion flags: decel sweeps `depth` and `decel` (both required,
/// the corners checked by CheckMotion); reactive sets plan.motion and takes --speed,
/// --detect-force, --latency, --brake and --retract-speed, each a value or a range
/// A:B:STEP (speed, detect force and brake required). Throws InputError naming the flag.
void AddMotionAxes(const MotionArgs& m, const std::string& depth, const std::string& decel,
                   ModelKind kind, bool random, SweepPlan& plan);

/// One line describing the motion for text output ("h = 20 mm, a = 3 m/s^2", ...; a robot
/// with finite mass: ", robot mass 10 kg").
std::string DescribeMotion(const RobotMotion& m);

}  // namespace hrimpact::cli
