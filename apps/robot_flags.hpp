// The user's robot on the command line (docs/robot.md): the parsers of robot mass and robot
// map's flags, and the option group that sets assess, limit and sweep's finite robot mass
// to the robot's effective mass m_u(q) instead of --robot-mass.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "hrimpact/core/units.hpp"
#include "hrimpact/robot/robot.hpp"
#include "motion_flags.hpp"

namespace hrimpact::cli {

/// The parts of a comma-separated list.
std::vector<std::string> SplitList(const std::string& text);
/// X,Y,Z as three quantities of `q` (lengths: "50mm"); InputError naming `flag`.
Vec3 ParseVec3(const std::string& text, const std::string& flag, Quantity q);
/// UX,UY,UZ normalised; InputError naming --direction.
Vec3 ParseDirection(const std::string& text);
/// Q1,...,Qn: one position per moving joint in file order (an angle, rad or with a unit, for
/// a revolute or continuous joint; a length for a prismatic one); InputError naming `flag`.
std::vector<double> ParseJointPositions(const std::string& text, const RobotModel& robot,
                                        const std::string& flag);

/// --urdf FILE --tip LINK --q Q1,...,Qn --direction UX,UY,UZ [--offset X,Y,Z] [--payload KG].
struct UrdfMassArgs {
  std::string urdf, tip, q, direction, offset, payload;
  std::vector<const CLI::Option*> flags;  ///< all six, for "only with --urdf"
};
/// Adds the six flags to `cmd`.
void AddUrdfMassFlags(CLI::App* cmd, UrdfMassArgs& a);
/// With --urdf: the robot's m_u(q) (docs/model.md §13) as the motion's robot mass (written
/// into motion.robot_mass, which the command then reads as --robot-mass's value). Refuses
/// --urdf with --robot-mass, --urdf without --tip/--q/--direction, the others without
/// --urdf, and an unbounded m_u (CliExit 3).
void ApplyUrdfMass(const UrdfMassArgs& a, MotionArgs& motion);

}  // namespace hrimpact::cli
