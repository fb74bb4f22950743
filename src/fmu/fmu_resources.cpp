// An FMU's configuration: parameter access by value reference, validation, the files in
// resources/ and the archive.
#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "fmu/fmu_vr.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/fmu/fmu.hpp"
#include "hrimpact/safety/assessment.hpp"
#include "hrimpact/util/error.hpp"
#include "hrimpact/util/file_io.hpp"
#include "util/toml_read.hpp"
#include "util/zip_store.hpp"

namespace hrimpact {
namespace {

// The FMU's own parameters (not the model's) as members, for access by value reference.
double* Member(FmuConfig& c, unsigned vr) {
  using namespace fmu;
  const bool decel = c.motion == FmuMotion::kDecel, reactive = c.motion == FmuMotion::kReactive;
  const bool driven = c.motion == FmuMotion::kDriven;
  switch (vr) {
    case kHapticScale:
      return &c.haptic_scale;
    case kForceMax:
      return &c.force_max;
    case kRtol:
      return &c.rtol;
    case kDepth:
      return decel ? &c.robot.depth : nullptr;
    case kDecel:
      return decel ? &c.robot.decel : nullptr;
    case kSpeed:
      return reactive ? &c.robot.reactive.speed : nullptr;
    case kDetectForce:
      return reactive ? &c.robot.reactive.detect_force : nullptr;
    case kLatency:
      return reactive ? &c.robot.reactive.latency : nullptr;
    case kBrake:
      return reactive ? &c.robot.reactive.brake : nullptr;
    case kRetractSpeed:
      return reactive ? &c.robot.reactive.retract_speed : nullptr;
    case kRobotMass:  // only a built-in motion built with a mass has them (AddRobotBody)
      return !driven && c.robot.finite_mass() ? &c.robot.robot_mass : nullptr;
    case kDriveForce:
      return !driven && c.robot.finite_mass() ? &c.robot.drive_force : nullptr;
    default:
      return nullptr;
  }
}

// Shortest round-trip text, with a ".0" where TOML would otherwise read an integer.
std::string TomlFloat(double x) {
  std::string s = fmt::format("{}", x);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

constexpr std::string_view kSettingsFile = "fmu.toml";
constexpr std::string_view kParamsFile = "params.toml";

}  // namespace

bool FmuGetParameter(const FmuConfig& c, unsigned vr, double& value) {
  const unsigned n = static_cast<unsigned>(c.params.size());
  if (vr >= fmu::kModelParam0 && vr < fmu::kModelParam0 + n) {
    value = c.params.Get(vr - fmu::kModelParam0);
    return true;
  }
  if (vr == fmu::kContact) {
    value = c.contact == Contact::kUnilateral ? 1 : 0;
    return true;
  }
  if (vr == fmu::kAfter && c.motion == FmuMotion::kReactive) {
    value = c.robot.reactive.after == AfterStop::kRetract ? 1 : 0;
    return true;
  }
  if (double* m = Member(const_cast<FmuConfig&>(c), vr)) {
    value = *m;
    return true;
  }
  return false;
}

bool FmuSetParameter(FmuConfig& c, unsigned vr, double value) {
  const unsigned n = static_cast<unsigned>(c.params.size());
  if (vr >= fmu::kModelParam0 && vr < fmu::kModelParam0 + n) {
    c.params.Set(vr - fmu::kModelParam0, value);
    return true;
  }
  if (vr == fmu::kContact) {
    c.contact = value != 0 ? Contact::kUnilateral : Contact::kBilateral;
    return true;
  }
  if (vr == fmu::kAfter && c.motion == FmuMotion::kReactive) {
    c.robot.reactive.after = value != 0 ? AfterStop::kRetract : AfterStop::kHold;
    return true;
  }
  if (double* m = Member(c, vr)) {
    *m = value;
    return true;
  }
  return false;
}

RobotMotion FmuConfig::Robot() const {
  RobotMotion m = robot;
  m.kind = motion == FmuMotion::kReactive ? MotionKind::kReactive : MotionKind::kDecel;
  return m;
}

std::optional<double> FmuConfig::DefaultStopTime() const {
  if (motion == FmuMotion::kDriven) return std::nullopt;
  return SettledEndTime(Robot());
}

std::string FmuConfig::Validate() const {
  // The FMU's own parameters first, each by its variable's bounded check, so that the
  // message names the variable an importer sets (detect_force, not "detect force").
  for (const FmuVariable& v : FmuVariables(*this)) {
    if (v.causality != "parameter" || v.vr < fmu::kHapticScale) continue;
    double x = 0;
    FmuGetParameter(*this, v.vr, x);
    if (std::string e = FmuCheckValue(v, x); !e.empty()) return "parameter " + e;
    const bool may_be_zero =
        v.vr == fmu::kLatency || v.vr == fmu::kDriveForce || v.type == FmiType::kInteger;
    if (may_be_zero ? x < 0 : x <= 0)
      return fmt::format("parameter {} = {:g} must be {} 0", v.name, x, may_be_zero ? ">=" : ">");
  }
  if (!(rtol < 1)) return fmt::format("parameter rtol = {:g} must be < 1", rtol);
  if (std::string e = params.Validate(); !e.empty()) return e;
  if (motion != FmuMotion::kDriven)
    if (std::string e = Robot().Validate(); !e.empty()) return e;
  return {};
}

std::string FmuSettingsToml(const FmuConfig& c) {
  std::string out = fmt::format(
      "# hrimpact FMU settings: the FMU's parameters beyond the model's (params.toml).\n"
      "model = \"{}\"\nmotion = \"{}\"\n",
      ModelName(c.params.kind()), FmuMotionName(c.motion));
  for (const FmuVariable& v : FmuVariables(c)) {
    if (v.causality != "parameter" || v.vr < fmu::kHapticScale) continue;
    if (v.type == FmiType::kInteger)
      out += fmt::format("{} = {}\n", v.name, std::lround(*v.start));
    else
      out += fmt::format("{} = {}\n", v.name, TomlFloat(*v.start));
  }
  return out;
}

FmuConfig LoadFmuResources(const std::string& dir) {
  const std::filesystem::path settings = std::filesystem::path(dir) / kSettingsFile;
  const std::string src = settings.string();
  std::string text;
  try {
    text = ReadFileBounded(src, kMaxSmallFileBytes, "the FMU settings");
  } catch (const InputError& e) {
    throw InputError(fmt::format("cannot read the FMU settings: {}", e.what()));
  }
  const toml::table t = detail::ParseTomlText(text, src);
  auto where = [&](const toml::node& n) { return detail::Where(src, n.source()); };
  const auto model = ParseModelKind(t["model"].value_or(std::string{}));
  const auto motion = ParseFmuMotion(t["motion"].value_or(std::string{}));
  if (!model || !motion)
    throw InputError(
        fmt::format("{}: needs model = \"pmla\"|\"human\" and motion = "
                    "\"driven\"|\"decel\"|\"reactive\"",
                    src));
  FmuConfig c;
  c.motion = *motion;
  c.params = LoadParamFile((std::filesystem::path(dir) / kParamsFile).string(), *model).params;
  // An FMU built with a robot mass has its variables (AddRobotBody): read it first.
  if (const auto mass = t["robot_mass"].value<double>(); mass && *motion != FmuMotion::kDriven)
    c.robot.robot_mass = *mass;
  const std::vector<FmuVariable> vars = FmuVariables(c);
  for (const auto& [key, node] : t) {
    if (key == "model" || key == "motion") continue;
    const FmuVariable* var = nullptr;
    for (const auto& v : vars)
      if (v.causality == "parameter" && v.vr >= fmu::kHapticScale && v.name == key.str()) var = &v;
    const auto value = node.value<double>();
    if (!var) throw InputError(fmt::format("{}: unknown setting '{}'", where(node), key.str()));
    if (!value) throw InputError(fmt::format("{}: {} must be a number", where(node), key.str()));
    // The same bounded check as an importer's fmi2SetReal of the parameter.
    if (std::string e = FmuCheckValue(*var, *value); !e.empty())
      throw InputError(fmt::format("{}: {}", where(node), e));
    FmuSetParameter(c, var->vr, *value);
  }
  return c;
}

void WriteFmu(const FmuConfig& c, std::string_view binary, const std::string& out_path) {
  if (std::string e = c.Validate(); !e.empty()) throw InputError(e);
  const std::string xml = ModelDescriptionXml(c), settings = FmuSettingsToml(c);
  const std::string params = FormatParamFile(
      c.params, {},
      fmt::format("{} model parameters of this FMU (SI units)", ModelName(c.params.kind())));
  const std::vector<ZipEntry> entries{
      {"modelDescription.xml", xml},
      {fmt::format("binaries/linux64/{}.so", FmuModelIdentifier(c)), binary},
      {fmt::format("resources/{}", kSettingsFile), settings},
      {fmt::format("resources/{}", kParamsFile), params},
  };
  WriteFileAtomic(out_path, ZipStore(entries));
}

}  // namespace hrimpact
