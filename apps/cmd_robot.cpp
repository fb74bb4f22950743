// hrimpact robot mass | robot map: the effective mass of the user's robot (its URDF) at a
// contact point, and the permissible speeds over its workspace (docs/robot.md).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hrimpact/core/units.hpp"
#include "hrimpact/report/plot.hpp"
#include "hrimpact/report/report.hpp"
#include "hrimpact/robot/map.hpp"
#include "hrimpact/robot/robot.hpp"
#include "hrimpact/safety/assessment.hpp"
#include "hrimpact/util/error.hpp"
#include "motion_flags.hpp"
#include "robot_flags.hpp"

namespace hrimpact::cli {
namespace {

using nlohmann::json;

constexpr FieldFlag kRobotFields[] = {{"tip", "--tip"},
                                      {"offset", "--offset"},
                                      {"q", "--q"},
                                      {"direction", "--direction"},
                                      {"grid", "--box/--steps"},
                                      {"threads", "--threads"},
                                      {"drive_force", "--drive-force"}};

// The robot and contact flags of robot mass and robot map.
struct RobotArgs : IsoFlags {
  std::string urdf, tip, offset = "0,0,0", direction, payload = "0";
  bool json = false;

  RobotModel Robot() const { return RobotModel::Load(urdf); }
  ContactPoint Contact() const {
    ContactPoint c;
    c.link = tip;
    c.offset = ParseVec3(offset, "--offset", Quantity::kLength);
    c.payload = ParseQuantity(payload, Quantity::kMass, "--payload");
    return c;
  }
  std::string Region() const { return region.empty() ? std::string(kModelRegion) : region; }
};

void AddRobotFlags(CLI::App* cmd, RobotArgs& a) {
  cmd->add_option("--urdf", a.urdf, "the robot's URDF file")->required();
  cmd->add_option("--tip", a.tip, "the link the contact point is fixed in")->required();
  cmd->add_option("--direction", a.direction,
                  "UX,UY,UZ: the impact direction in the root link's frame (normalised)")
      ->required();
  AddOptions(cmd, {{"--offset", &a.offset,
                    "X,Y,Z: the contact point in the tip link's frame [m] (default 0,0,0)"},
                   {"--payload", &a.payload, "payload m_L at the contact point [kg] (default 0)"}});
  AddIsoFlags(cmd, a, "ISO/TS 15066 body region of the speed limit (default lower-arm)", false);
  AddOptions(cmd, {{"--json", &a.json, "print one JSON object"}});
}

// ----------------------------------------------------------------------------- robot mass
struct MassArgs : RobotArgs {
  std::string q;
};

std::string Vec(const Vec3& v, const char* f = "{:.6g}") {
  return fmt::format("({}, {}, {})", fmt::format(fmt::runtime(f), v[0]),
                     fmt::format(fmt::runtime(f), v[1]), fmt::format(fmt::runtime(f), v[2]));
}

void RunMass(const MassArgs& a) {
  const Vec3 u = ParseDirection(a.direction);
  const std::optional<double> area = ParseArea(a.area);
  const RobotModel robot = a.Robot();
  const std::vector<double> q = ParseJointPositions(a.q, robot, "--q");
  RobotContact contact(robot, a.Contact());
  const IsoData iso = LoadIsoData(a.iso_data.empty() ? DefaultIsoDataPath() : a.iso_data);
  const BodyRegion& region = iso.Region(a.Region());
  const EffectiveMass m = contact.Mass(q, u);
  if (!m.singular.empty())
    throw CliExit(3, fmt::format("robot mass: m_u is unbounded: {} (q = {})", m.singular, a.q));
  const PermissibleSpeed v =
      IsoSpeedForMass(region, a.site, ContactType::kTransient, m.effective_mass, area);
  const PermissibleSpeed v_iso =
      IsoSpeedForMass(region, a.site, ContactType::kTransient, m.iso_mass, area);
  if (a.json) {
    json joints = json::array();
    for (const auto& j : robot.joints()) joints.push_back(j.name);
    const json out = {{"robot", robot.name()},
                      {"urdf", robot.source()},
                      {"root", robot.root()},
                      {"tip", a.tip},
                      {"offset", contact.contact().offset},
                      {"joints", joints},
                      {"q", q},
                      {"direction", m.direction},
                      {"position", m.position},
                      {"effective_mass", m.effective_mass},
                      {"iso_effective_mass", m.iso_mass},
                      {"moving_mass", m.moving_mass},
                      {"payload", m.payload},
                      {"region", region.id},
                      {"site", v.site},
                      {"area", area ? json(*area) : json(nullptr)},
                      {"speed_limit", v.speed},
                      {"speed_limit_governing", v.governing},
                      {"iso_speed_limit", v_iso.speed}};
    WriteStdout(out.dump(2) + "\n");
    return;
  }
  WriteStdout(fmt::format(
      "robot '{}' ({}): {} moving joints, moving mass M = {:.5g} kg, root link '{}'\n"
      "  contact point: link '{}' + {} m, at {} m\n"
      "  direction u = {}\n"
      "  effective mass m_u = 1/(u^T J_v M^-1 J_v^T u)  {:.5g} kg  (payload {:.4g} kg included)\n"
      "  ISO/TS 15066 A.3 m_R = M/2 + m_L             {:.5g} kg\n"
      "  permissible speed, {} ({}), transient, site {}:\n"
      "    with m_u          {:.4f} m/s  ({} governs)\n"
      "    with M/2 + m_L    {:.4f} m/s\n",
      robot.name(), robot.source(), robot.dof(), m.moving_mass, robot.root(), a.tip,
      Vec(contact.contact().offset), Vec(m.position), Vec(m.direction, "{:.4g}"), m.effective_mass,
      m.payload, m.iso_mass, region.name, region.id, v.site, v.speed, v.governing, v_iso.speed));
}

// ------------------------------------------------------------------------------ robot map
struct MapArgs : RobotArgs, ModelFlags {
  std::string seed, box, steps, orientation = "keep", output = "-", figure;
  std::string decel, max_depth, min_speed, max_speed, t_end;
  MotionArgs motion;
  const CLI::Option* t_end_flag = nullptr;
  std::vector<const CLI::Option*> model_only;  ///< the flags of the model-based limit
  int threads = 0;
  bool quiet = false, allow_other_region = false;
};

MapGrid ParseGrid(const std::string& box, const std::string& steps) {
  const std::size_t colon = box.find(':');
  if (colon == std::string::npos)
    throw InputError(fmt::format("--box: expected X0,Y0,Z0:X1,Y1,Z1 (got '{}')", box));
  MapGrid g;
  g.lower = ParseVec3(box.substr(0, colon), "--box", Quantity::kLength);
  g.upper = ParseVec3(box.substr(colon + 1), "--box", Quantity::kLength);
  const std::vector<std::string> parts = SplitList(steps);
  if (parts.size() != 3)
    throw InputError(fmt::format("--steps: expected three counts NX,NY,NZ (got '{}')", steps));
  for (int i = 0; i < 3; ++i) {
    const double n = ParseNumber(parts[i], fmt::format("--steps ({})", "xyz"[i]));
    if (n != std::floor(n) || n < 1 || n > 1000)
      throw InputError(fmt::format(
          "--steps: each count must be an integer within 1 to 1000 (got '{}')", parts[i]));
    g.steps[i] = static_cast<int>(n);
  }
  g.Validate();
  return g;
}

void RunMap(const MapArgs& a) {
  RobotMapOptions o;
  o.grid = ParseGrid(a.box, a.steps);
  o.direction = ParseDirection(a.direction);
  if (a.orientation != "keep" && a.orientation != "free")
    throw InputError(fmt::format("--orientation: expected keep or free (got '{}')", a.orientation));
  o.keep_orientation = a.orientation == "keep";
  o.iso.region = a.Region();
  o.iso.site = a.site;
  o.iso.area = ParseArea(a.area);
  o.iso.allow_other_region = a.allow_other_region;
  if (a.threads < 0) throw InputError(fmt::format("--threads: must be >= 1 (got {})", a.threads));
  o.threads = a.threads > 0 ? a.threads
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (const CLI::Option* f : a.model_only)
    if (a.model.empty() && f->count() > 0)
      throw InputError(
          fmt::format("{}: only with --model (the flags of the model-based limit)", f->get_name()));
  if (!a.model.empty()) {
    if (!a.motion.robot_mass.empty())
      throw InputError(
          "--robot-mass: not used by robot map (the robot's mass is its m_u at each point)");
    if (a.motion.after == "retract")
      throw InputError(
          "--after retract: not with robot map --model (the robot is a body of mass m_u at each "
          "point, which holds after its stop)");
    MapModel m;
    m.params = a.Params();
    // The drive force goes with m_u at each point; BuildRobotMap checks it as a body's.
    MotionArgs motion = a.motion;
    motion.drive_force.clear();
    LimitSetup(motion, a.decel, a.max_depth, a.min_speed, a.max_speed, a.contact,
               a.t_end_flag->count() > 0 ? &a.t_end : nullptr, m.scenario, m.limit);
    if (!a.motion.drive_force.empty())
      m.scenario.robot.drive_force =
          ParseQuantity(a.motion.drive_force, Quantity::kForce, "--drive-force");
    o.model = std::move(m);
  }
  const RobotModel robot = a.Robot();
  o.seed = ParseJointPositions(a.seed, robot, "--seed");
  const ContactPoint contact = a.Contact();
  const IsoData iso = LoadIsoData(a.iso_data.empty() ? DefaultIsoDataPath() : a.iso_data);
  OutputStream csv(a.output);  // a bad output path fails before the work
  if (!a.quiet)
    o.progress = ProgressPrinter(std::chrono::steady_clock::now(), "robot map", "points");
  const RobotMap map = BuildRobotMap(robot, contact, iso, o);
  std::size_t failed = 0;
  for (const auto& p : map.points) failed += p.reachable && p.model_status != SimStatus::kOk;
  if (failed > 0)
    throw CliExit(3, fmt::format("robot map: the limit search failed at {} point{}", failed,
                                 failed == 1 ? "" : "s"));
  if (map.reachable == 0)
    throw CliExit(
        3, fmt::format("robot map: no point of the grid is reachable from --seed {}", a.seed));
  if (!a.figure.empty()) {
    std::filesystem::create_directories(a.figure);
    const std::string title = report::RobotMapTitle(map);
    plot::Render(report::RobotMapFigure(map, "robot_map", title), a.figure);
    if (!map.model.empty())  // ISO's speed with m_u beside the model's limit
      plot::Render(report::RobotMapFigure(map, "robot_map_iso", title, true), a.figure);
  }
  csv.Write(RobotMapCsv(map));
  csv.Commit();
  if (a.output != "-")
    std::fprintf(stderr, "robot map: %zu of %zu points reachable, %.1f s; wrote %s\n",
                 map.reachable, map.points.size(), map.seconds, a.output.c_str());
}

}  // namespace

void RegisterRobot(CLI::App& app) {
  auto* robot = app.add_subcommand(
      "robot", "The user's robot (URDF): effective mass at a contact point, speed maps");
  robot->require_subcommand(1);
  {
    auto* cmd = robot->add_subcommand(
        "mass", "Effective mass m_u of the robot at a contact point in a direction, at q");
    auto a = std::make_shared<MassArgs>();
    AddRobotFlags(cmd, *a);
    cmd->add_option("--q", a->q,
                    "Q1,...,Qn: every moving joint's position in URDF file order (rad, or with a "
                    "unit: 30deg; prismatic: m or mm)")
        ->required();
    cmd->callback([a] { WithFlags([&] { RunMass(*a); }, kRobotFields); });
  }
  {
    auto* cmd = robot->add_subcommand(
        "map",
        "Permissible speeds over a grid of contact points: m_u and ISO/TS 15066's speed with "
        "it (CSV, heat map)");
    auto a = std::make_shared<MapArgs>();
    AddRobotFlags(cmd, *a);
    AddOptions(
        cmd,
        {{"--seed", &a->seed,
          "Q1,...,Qn: the configuration inverse kinematics starts from (file order)"},
         {"--box", &a->box,
          "X0,Y0,Z0:X1,Y1,Z1: the grid's corners in the root frame [m] (equal in an axis with "
          "one step: a plane)"},
         {"--steps", &a->steps, "NX,NY,NZ: points per axis (e.g. 50,50,1)"},
         {"--orientation", &a->orientation,
          "keep (default): the tip link keeps its orientation at --seed | free: position only"},
         {"--threads", &a->threads, "worker threads (default: all cores)"},
         {"--output", &a->output, "CSV file (written atomically), or - for stdout (default)"},
         {"--figure", &a->figure,
          "folder for the heat map robot_map.{svg,png,dat,gp} (created if missing; with "
          "--model: the model's limit, and ISO's speed as robot_map_iso)"},
         {"--quiet", &a->quiet, "no progress on stderr"}});
    cmd->get_option("--seed")->required();
    cmd->get_option("--box")->required();
    cmd->get_option("--steps")->required();
    // The model-based limit: limit's flags. Every option added from here on needs --model.
    const std::size_t before = cmd->get_options().size();
    AddModelFlags(cmd, *a);
    cmd->get_option("--model")->required(false)->description(
        "pmla | human: add the model's largest passing contact speed with m_R = m_u");
    cmd->add_option("--decel", a->decel, "decel: deceleration a after contact [m/s^2]");
    AddMotionFlags(cmd, a->motion);
    cmd->add_option("--max-depth", a->max_depth,
                    "decel: upper end of the search (default: the validated 30 mm)");
    cmd->add_option("--min-speed", a->min_speed,
                    "reactive: lower end of the speed search (default: the validated domain's)");
    cmd->add_option("--max-speed", a->max_speed,
                    "decel: upper end as a contact speed V [m/s] instead, h = V^2/(2a); "
                    "reactive: upper end of the speed search (default: the validated 0.55 m/s)");
    a->t_end_flag = cmd->add_option("--t-end", a->t_end,
                                    "end time [s] (default: each candidate's settled window)");
    cmd->add_flag("--allow-other-region", a->allow_other_region,
                  "judge a region other than lower-arm with the forearm models");
    // The robot's mass is m_u at each point: --robot-mass is refused, so not offered.
    cmd->get_option("--robot-mass")->group("");
    cmd->get_option("--drive-force")
        ->description("the controller's force before the reaction [N] (default 0), with m_u");
    const std::vector<CLI::Option*> all = cmd->get_options();
    for (std::size_t i = before; i < all.size(); ++i)
      if (all[i]->get_name() != "--model") a->model_only.push_back(all[i]);
    cmd->callback([a] { WithFlags([&] { RunMap(*a); }, kRobotFields); });
  }
}

}  // namespace hrimpact::cli
