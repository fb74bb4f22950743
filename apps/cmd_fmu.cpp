// hrimpact fmu: writes an FMI 2.0 co-simulation FMU of an impact model (docs/fmu.md).
#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hrimpact/core/error.hpp"
#include "hrimpact/core/units.hpp"
#include "hrimpact/fmu/fmu.hpp"
#include "hrimpact/util/file_io.hpp"

namespace hrimpact::cli {
namespace {

struct FmuArgs {
  std::string model, motion = "decel", params, contact = "bilateral", out;
  std::vector<std::string> sets;
  std::string depth, speed, decel, detect_force, latency, brake, after = "hold", retract_speed;
  std::string haptic_scale, force_max, rtol;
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

// The start values of the motion's parameters from the flags (units accepted).
void ApplyMotionFlags(const FmuArgs& a, FmuConfig& c) {
  const auto given = [](const std::string& s) { return !s.empty(); };
  if (c.motion == FmuMotion::kDecel) {
    if (given(a.decel)) c.robot.decel = ParseDecel(a.decel, "--decel");
    if (given(a.depth) || given(a.speed))
      c.robot.depth = ResolveDepth(a.depth, a.speed, c.robot.decel);
  } else if (c.motion == FmuMotion::kReactive) {
    if (given(a.speed))
      c.robot.reactive.speed = RequirePositive(ParseNumber(a.speed, "--speed", "m/s"), "--speed");
    if (given(a.detect_force))
      c.robot.reactive.detect_force =
          RequirePositive(ParseNumber(a.detect_force, "--detect-force", "N"), "--detect-force");
    if (given(a.latency)) {
      c.robot.reactive.latency = ParseNumber(a.latency, "--latency", "s");
      if (c.robot.reactive.latency < 0) throw InputError("--latency: must be >= 0");
    }
    if (given(a.brake)) c.robot.reactive.brake = ParseDecel(a.brake, "--brake");
    const auto after = ParseAfterStop(a.after);
    if (!after) throw InputError(fmt::format("--after: '{}' is not hold or retract", a.after));
    c.robot.reactive.after = *after;
    if (given(a.retract_speed))
      c.robot.reactive.retract_speed = RequirePositive(
          ParseNumber(a.retract_speed, "--retract-speed", "m/s"), "--retract-speed");
  }
  const bool decel_flags = given(a.depth) || given(a.decel);
  const bool reactive_flags = given(a.detect_force) || given(a.latency) || given(a.brake) ||
                              given(a.retract_speed) || a.after != "hold";
  if ((c.motion != FmuMotion::kDecel && decel_flags) ||
      (c.motion != FmuMotion::kReactive && reactive_flags) ||
      (c.motion == FmuMotion::kDriven && given(a.speed)))
    throw InputError(
        fmt::format("--motion {}: a flag of another motion was given", FmuMotionName(c.motion)));
}

}  // namespace

void RegisterFmu(CLI::App& app) {
  auto* cmd = app.add_subcommand("fmu", "Write an FMI 2.0 co-simulation FMU of an impact model");
  auto a = std::make_shared<FmuArgs>();
  cmd->add_option("--model", a->model, "pmla | human")->required();
  cmd->add_option("--motion", a->motion,
                  "driven (inputs s, v) | decel (default) | reactive: the robot's motion");
  cmd->add_option("--params", a->params, "parameter file (TOML), see `hrimpact params`");
  cmd->add_option("--set", a->sets, "override a parameter: NAME=VALUE (repeatable)");
  cmd->add_option("--contact", a->contact, "bilateral (default, the paper's) | unilateral");
  cmd->add_option("--depth", a->depth, "decel: stop depth h (20mm, 0.02 [m])");
  cmd->add_option("--decel", a->decel, "decel: deceleration a [m/s^2]");
  cmd->add_option("--speed", a->speed,
                  "decel: contact speed instead of --depth; reactive: speed [m/s]");
  cmd->add_option("--detect-force", a->detect_force, "reactive: detection threshold [N]");
  cmd->add_option("--latency", a->latency, "reactive: reaction latency [s] (10ms)");
  cmd->add_option("--brake", a->brake, "reactive: braking deceleration [m/s^2]");
  cmd->add_option("--after", a->after, "reactive: hold (default) | retract");
  cmd->add_option("--retract-speed", a->retract_speed, "reactive: retract speed [m/s]");
  cmd->add_option("--haptic-scale", a->haptic_scale, "render force scale in (0, 1] (default 1)");
  cmd->add_option("--force-max", a->force_max, "render force limit [N] (default 1e6)");
  cmd->add_option("--rtol", a->rtol, "relative tolerance (default 1e-8)");
  cmd->add_option("--out", a->out, "the FMU file to write (FILE.fmu)")->required();
  cmd->callback([a] {
    FmuConfig c;
    c.params = LoadModelParams(ParseModelFlag(a->model), a->params, a->sets);
    const auto motion = ParseFmuMotion(a->motion);
    if (!motion)
      throw InputError(
          fmt::format("--motion: unknown motion '{}' (expected driven, decel or "
                      "reactive)",
                      a->motion));
    c.motion = *motion;
    c.contact = ParseContactFlag(a->contact);
    if (!a->haptic_scale.empty()) c.haptic_scale = ParseNumber(a->haptic_scale, "--haptic-scale");
    if (!a->force_max.empty()) c.force_max = ParseNumber(a->force_max, "--force-max", "N");
    if (!a->rtol.empty()) c.rtol = ParseNumber(a->rtol, "--rtol");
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
