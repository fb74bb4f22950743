// The user's robot's flags (robot_flags.hpp): robot mass and robot map's parsers, and the
// --urdf option group of assess, limit and sweep.
#include "robot_flags.hpp"

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hrimpact/core/error.hpp"

namespace hrimpact::cli {

// The parts of a comma-separated list.
std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    out.push_back(text.substr(start, comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

Vec3 ParseVec3(const std::string& text, const std::string& flag, Quantity q) {
  const std::vector<std::string> parts = SplitList(text);
  if (parts.size() != 3)
    throw InputError(
        fmt::format("{}: expected three comma-separated numbers X,Y,Z (got '{}')", flag, text));
  Vec3 v{};
  for (int i = 0; i < 3; ++i)
    v[i] = ParseQuantity(parts[i], q, fmt::format("{} ({})", flag, "xyz"[i]));
  return v;
}

Vec3 ParseDirection(const std::string& text) {
  const std::vector<std::string> parts = SplitList(text);
  if (parts.size() != 3)
    throw InputError(fmt::format(
        "--direction: expected three comma-separated numbers UX,UY,UZ (got '{}')", text));
  Vec3 v{};
  for (int i = 0; i < 3; ++i)
    v[i] = ParseNumber(parts[i], fmt::format("--direction ({})", "xyz"[i]));
  return UnitDirection(v, "--direction");
}

std::vector<double> ParseJointPositions(const std::string& text, const RobotModel& robot,
                                        const std::string& flag) {
  const std::vector<std::string> parts = SplitList(text);
  std::vector<double> q;
  if (parts.size() != robot.dof()) {
    q.assign(parts.size(), 0.0);
    CheckJointPositions(q, robot);  // the message listing the joints
  }
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const RobotJoint& j = robot.joints()[i];
    q.push_back(ParseQuantity(
        parts[i], j.kind == RobotJointKind::kPrismatic ? Quantity::kLength : Quantity::kAngle,
        fmt::format("{} (joint {}, '{}')", flag, i + 1, j.name)));
  }
  return q;
}

void AddUrdfMassFlags(CLI::App* cmd, UrdfMassArgs& a) {
  const std::pair<const char*, std::pair<std::string*, const char*>> flags[] = {
      {"--urdf",
       {&a.urdf, "the robot's URDF: its effective mass m_u(q) as the robot mass (docs/robot.md)"}},
      {"--tip", {&a.tip, "with --urdf: the link the contact point is fixed in"}},
      {"--q", {&a.q, "with --urdf: every moving joint's position Q1,...,Qn (file order)"}},
      {"--direction", {&a.direction, "with --urdf: the impact direction UX,UY,UZ (root frame)"}},
      {"--offset", {&a.offset, "with --urdf: the contact point X,Y,Z in the tip link [m]"}},
      {"--payload", {&a.payload, "with --urdf: payload m_L at the contact point [kg]"}}};
  for (const auto& [flag, what] : flags)
    a.flags.push_back(cmd->add_option(flag, *what.first, what.second));
}

void ApplyUrdfMass(const UrdfMassArgs& a, MotionArgs& motion) {
  if (a.urdf.empty()) {
    for (const CLI::Option* f : a.flags)
      if (f->count() > 0)
        throw InputError(
            fmt::format("{}: only with --urdf (the robot's effective mass)", f->get_name()));
    return;
  }
  if (!motion.robot_mass.empty())
    throw InputError(
        "--urdf, --robot-mass: give the robot's mass either way, not both (--urdf sets it to "
        "the effective mass m_u at --q)");
  for (const auto& [text, flag] :
       {std::pair{&a.tip, "--tip"}, {&a.q, "--q"}, {&a.direction, "--direction"}})
    if (text->empty()) throw InputError(fmt::format("{}: required by --urdf", flag));
  static constexpr FieldFlag kFields[] = {{"tip", "--tip"},
                                          {"offset", "--offset"},
                                          {"q", "--q"},
                                          {"direction", "--direction"},
                                          {"payload", "--payload"}};
  WithFlags(
      [&] {
        const RobotModel robot = RobotModel::Load(a.urdf);
        ContactPoint c;
        c.link = a.tip;
        if (!a.offset.empty()) c.offset = ParseVec3(a.offset, "--offset", Quantity::kLength);
        if (!a.payload.empty()) c.payload = ParseQuantity(a.payload, Quantity::kMass, "--payload");
        const Vec3 u = ParseDirection(a.direction);
        const std::vector<double> q = ParseJointPositions(a.q, robot, "--q");
        const EffectiveMass m = RobotContact(robot, c).Mass(q, u);
        if (!m.singular.empty())
          throw CliExit(3, fmt::format("--urdf: m_u is unbounded: {} (--q {})", m.singular, a.q));
        // The exact double as text: the command reads it as it reads --robot-mass.
        motion.robot_mass = fmt::format("{:.17g}", m.effective_mass);
      },
      kFields);
}

}  // namespace hrimpact::cli
