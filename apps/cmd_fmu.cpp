// hrimpact fmu: writes an FMI 2.0 co-simulation FMU of an impact model (docs/fmu.md).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <filesystem>
#include <memory>
#include <utility>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hrimpact/core/units.hpp"
#include "hrimpact/fmu/fmu.hpp"
#include "hrimpact/util/error.hpp"
#include "hrimpact/util/file_io.hpp"
#include "motion_flags.hpp"

namespace hrimpact::cli {
namespace {

struct FmuArgs : ModelFlags, RenderFlags {
  std::string motion = "decel", out;
  std::string depth, decel;
  MotionArgs m;  // the reactive flags' texts (and --speed)
};

// The FMU binary (target hrimpact_fmu): beside this executable in a build tree, else
// where `cmake --install` put it.
std::filesystem::path FmuBinaryPath() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto beside = exe.parent_path() / "hrimpact_fmu.so";
    if (std::filesystem::exists(beside)) return beside;
  }
  return std::filesystem::path(HRIMPACT_FMU_LIBDIR) / "hrimpact_fmu.so";
}

// A built-in motion's parameters have no defaults (as for `hrimpact simulate`): every
// missing flag is named in one line.
void RequireMotionFlags(const FmuArgs& a, FmuMotion motion) {
  std::vector<std::string> missing;
  if (motion == FmuMotion::kDecel) {
    if (a.decel.empty()) missing.push_back("--decel");
    if (a.depth.empty() && a.m.speed.empty()) missing.push_back("--depth (or --speed)");
  } else if (motion == FmuMotion::kReactive) {
    for (auto [text, flag] : {std::pair{&a.m.speed, "--speed"},
                              {&a.m.detect_force, "--detect-force"},
                              {&a.m.brake, "--brake"}})
      if (text->empty()) missing.push_back(flag);
    if (a.m.after == "retract" && a.m.retract_speed.empty()) missing.push_back("--retract-speed");
  }
  if (!missing.empty())
    throw InputError(
        fmt::format("--motion {}: missing {} (the motion's parameters have no defaults)",
                    FmuMotionName(motion), fmt::join(missing, ", ")));
}

// The start values of the motion's parameters from the flags (units accepted).
void ApplyMotionFlags(const FmuArgs& a, FmuConfig& c) {
  const auto given = [](const std::string& s) { return !s.empty(); };
  if (c.motion == FmuMotion::kDecel) {
    if (given(a.decel)) c.robot.decel = ParseDecel(a.decel, "--decel");
    if (given(a.depth) || given(a.m.speed))
      c.robot.depth = ResolveDepth(a.depth, a.m.speed, c.robot.decel);
  } else if (c.motion == FmuMotion::kReactive) {
    c.robot.reactive = ParseReactiveFlags(a.m, &c.robot.reactive);
  }
  const bool decel_flags = given(a.depth) || given(a.decel);
  const bool reactive_flags = given(a.m.detect_force) || given(a.m.latency) || given(a.m.brake) ||
                              given(a.m.retract_speed) || a.m.after != "hold";
  if ((c.motion != FmuMotion::kDecel && decel_flags) ||
      (c.motion != FmuMotion::kReactive && reactive_flags) ||
      (c.motion == FmuMotion::kDriven && given(a.m.speed)))
    throw InputError(
        fmt::format("--motion {}: a flag of another motion was given", FmuMotionName(c.motion)));
  RequireMotionFlags(a, c.motion);
  // The robot's body (docs/model.md §11), checked as a request's.
  if (given(a.m.robot_mass) || given(a.m.drive_force)) {
    if (c.motion == FmuMotion::kDriven)
      throw InputError(fmt::format(
          "{}: a driven FMU's robot is its importer's, a prescribed motion (--motion decel or "
          "reactive take a mass)",
          given(a.m.robot_mass) ? "--robot-mass" : "--drive-force"));
    MotionSpec body;
    if (given(a.m.robot_mass))
      body.robot_mass = ParseQuantity(a.m.robot_mass, Quantity::kMass, "--robot-mass");
    if (given(a.m.drive_force))
      body.drive_force = ParseQuantity(a.m.drive_force, Quantity::kForce, "--drive-force");
    WithFlags(
        [&] {
          const RobotMotion m = WithRobotBody(c.Robot(), body.robot_mass, body.drive_force);
          c.robot.robot_mass = m.robot_mass;
          c.robot.drive_force = m.drive_force;
        },
        MotionFieldFlags());
  }
}

}  // namespace

void RegisterFmu(CLI::App& app) {
  auto* cmd = app.add_subcommand("fmu", "Write an FMI 2.0 co-simulation FMU of an impact model");
  auto a = std::make_shared<FmuArgs>();
  AddModelFlags(cmd, *a);
  cmd->add_option("--out", a->out, "the FMU file to write (FILE.fmu)")->required();
  AddOptions(
      cmd,
      {{"--motion", &a->motion,
        "driven (inputs s, v) | decel (default) | reactive: the robot's motion"},
       {"--depth", &a->depth, "decel (required, or --speed): stop depth h (20mm, 0.02 [m])"},
       {"--decel", &a->decel, "decel (required): deceleration a [m/s^2]"},
       {"--speed", &a->m.speed,
        "decel: contact speed instead of --depth; reactive (required): speed [m/s]"},
       {"--detect-force", &a->m.detect_force, "reactive (required): detection threshold [N]"},
       {"--latency", &a->m.latency, "reactive: reaction latency (10ms or 0.01 [s]; default 0)"},
       {"--brake", &a->m.brake, "reactive (required): braking deceleration [m/s^2]"},
       {"--after", &a->m.after, "reactive: hold (default) | retract"},
       {"--retract-speed", &a->m.retract_speed,
        "reactive, with --after retract (required): retract speed [m/s]"},
       {"--robot-mass", &a->m.robot_mass,
        "decel, reactive (hold): robot effective mass m_R (10kg); adds the parameters "
        "robot_mass and drive_force (default: a prescribed motion)"},
       {"--drive-force", &a->m.drive_force,
        "with --robot-mass: the controller's force before the reaction [N] (default 0)"}});
  AddRenderFlags(cmd, *a, "1e6");
  cmd->callback([a] {
    FmuConfig c;
    c.params = a->Params();
    const auto motion = ParseFmuMotion(a->motion);
    if (!motion)
      throw InputError(
          fmt::format("--motion: unknown motion '{}' (expected driven, decel or "
                      "reactive)",
                      a->motion));
    c.motion = *motion;
    c.contact = a->ContactLaw();
    ApplyRenderFlags(*a, c.haptic_scale, c.force_max, c.rtol);
    ApplyMotionFlags(*a, c);
    if (std::filesystem::path(a->out).extension() != ".fmu")
      throw InputError(fmt::format("--out: '{}' must end in .fmu", a->out));
    if (std::string e = c.Validate(); !e.empty()) throw InputError(e);
    const std::filesystem::path bin = FmuBinaryPath();
    if (!std::filesystem::is_regular_file(bin))
      throw CliExit(4, fmt::format("the FMU binary {} is missing (build the hrimpact_fmu target)",
                                   bin.string()));
    WriteFmu(c, ReadFileBounded(bin.string(), kMaxCsvFileBytes, "the FMU binary"), a->out);
    std::printf("%s: FMI 2.0 co-simulation FMU %s (GUID %s)\n", a->out.c_str(),
                FmuModelIdentifier(c).c_str(), FmuGuid(c).c_str());
  });
}

}  // namespace hrimpact::cli
