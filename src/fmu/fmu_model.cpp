// The FMU's variables, GUID and modelDescription.xml (FMI 2.0 co-simulation).
#include <fmt/format.h>

#include <array>
#include <boost/uuid/name_generator_sha1.hpp>
#include <boost/uuid/uuid_io.hpp>
#include <cmath>
#include <iterator>

#include "fmu/fmu_vr.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/fmu/fmu.hpp"
#include "hrimpact/util/error.hpp"
#include "util/message_text.hpp"
#include "util/name_table.hpp"

namespace hrimpact {
namespace {

// A unit as FMI declares it: its name (Modelica notation, which importers display) and
// its exponents of the SI base units kg, m, s and of rad.
struct FmiUnit {
  std::string_view param_unit;  // as ParamInfo and the parameter files write it
  std::string_view name;
  int kg, m, s, rad;
};
constexpr std::array<FmiUnit, 16> kUnits{{
    {"m", "m", 0, 1, 0, 0},
    {"m/s", "m/s", 0, 1, -1, 0},
    {"m/s^2", "m/s2", 0, 1, -2, 0},
    {"s", "s", 0, 0, 1, 0},
    {"N", "N", 1, 1, -2, 0},
    {"N/m", "N/m", 1, 0, -2, 0},
    {"N s/m", "N.s/m", 1, 0, -1, 0},
    {"N m", "N.m", 1, 2, -2, 0},
    {"N m s/rad", "N.m.s/rad", 1, 2, -1, -1},
    {"N s/rad", "N.s/rad", 1, 1, -1, -1},
    {"s/rad", "s/rad", 0, 0, 1, -1},
    {"kg", "kg", 1, 0, 0, 0},
    {"kg m^2", "kg.m2", 1, 2, 0, 0},
    {"rad", "rad", 0, 0, 0, 1},
    {"rad/s", "rad/s", 0, 0, -1, 1},
    {"s/m", "s/m", 0, -1, 1, 0},  // Hunt–Crossley's lambda
}};

// FMI unit name of a unit as the library writes it ("1": dimensionless, no unit). Hunt–
// Crossley's stiffness, N/m^n, has base-unit exponents that depend on its parameter n:
// FMI has no such unit, so it carries none (its description names it).
std::string FmiUnitName(std::string_view unit) {
  if (unit == "1" || unit.empty() || unit == "N/m^n") return {};
  for (const FmiUnit& u : kUnits)
    if (u.param_unit == unit) return std::string(u.name);
  throw InputError(fmt::format("FMU: no FMI unit definition for '{}'", unit));
}

FmuVariable Output(unsigned vr, std::string name, std::string_view unit, std::string desc,
                   FmiType type = FmiType::kReal) {
  return {vr,
          std::move(name),
          type,
          "output",
          type == FmiType::kReal ? "continuous" : "discrete",
          FmiUnitName(unit),
          std::move(desc),
          {},
          {},
          {}};
}

FmuVariable Parameter(unsigned vr, std::string name, std::string_view unit, std::string desc,
                      double start, FmiType type = FmiType::kReal) {
  return {vr,
          std::move(name),
          type,
          "parameter",
          "fixed",
          FmiUnitName(unit),
          std::move(desc),
          start,
          {},
          {}};
}

// A parameter within [min, max] (the library's plausibility limits; an exclusive end,
// such as a speed > 0, is checked with the whole configuration, FmuConfig::Validate).
FmuVariable Bounded(FmuVariable v, std::optional<double> min, std::optional<double> max) {
  v.min = min;
  v.max = max;
  return v;
}

FmuVariable Flag(unsigned vr, std::string name, std::string desc, int start) {
  return Bounded(Parameter(vr, std::move(name), "1", std::move(desc), start, FmiType::kInteger), 0,
                 1);
}

void AddOutputs(const FmuConfig& c, std::vector<FmuVariable>& v) {
  using namespace fmu;
  const bool pmla = c.params.kind() == ModelKind::kPmla;
  v.push_back(Output(kForce, "force", "N", "contact force F of the robot on the arm"));
  v.push_back(Output(kRenderForce, "render_force", "N",
                     "haptic render force min(force_max, max(0, haptic_scale*force))"));
  v.push_back(Output(kX, "x", "m", "tissue compression under the end-effector"));
  v.push_back(Output(kDisp, "disp", "m", "displacement of the impact point, away from the robot"));
  v.push_back(Output(kVel, "vel", "m/s", "velocity of the impact point"));
  if (pmla) {
    v.push_back(Output(kPhi1, "phi", "rad", "elbow angle"));
    v.push_back(Output(kOmega1, "omega", "rad/s", "elbow rate"));
  } else {
    v.push_back(Output(kPhi1, "phi1", "rad", "shoulder angle"));
    v.push_back(Output(kOmega1, "omega1", "rad/s", "shoulder rate"));
    v.push_back(Output(kPhi2, "phi2", "rad", "elbow angle"));
    v.push_back(Output(kOmega2, "omega2", "rad/s", "elbow rate"));
  }
  v.push_back(Output(kPeakForce, "peak_force", "N",
                     "largest force since the start, located inside the steps"));
  v.push_back(
      Output(kMaxDisp, "max_disp", "m", "largest disp since the start, located inside the steps"));
  if (c.motion == FmuMotion::kReactive)
    v.push_back(Output(kTDetect, "t_detect", "s",
                       "detection time since contact (startTime); -1 until detected"));
  if (c.motion != FmuMotion::kDriven)
    v.push_back(Output(kTStop, "t_stop", "s",
                       "robot stop time since contact (startTime); -1 until it stops"));
  const std::string mode_desc = "0 stick, +1/-1 slip direction";
  if (pmla) {
    v.push_back(Output(kMode1, "mode", "1", "elbow mode: " + mode_desc, FmiType::kInteger));
  } else {
    v.push_back(Output(kMode1, "mode1", "1", "shoulder mode: " + mode_desc, FmiType::kInteger));
    v.push_back(Output(kMode2, "mode2", "1", "elbow mode: " + mode_desc, FmiType::kInteger));
  }
  v.push_back(Output(kStatus, "status", "1",
                     "run checks of a run ending here: 0 ok, 1 outside the validated domain, "
                     "2 truncated, 3 invalid geometry, 4 failed",
                     FmiType::kInteger));
}

// A robot with finite mass (docs/model.md §11): its mass and phase A's force. An FMU
// built without a mass is prescribed and has neither (the importer cannot make a
// prescribed FMU a body: its variables are fixed at build time).
void AddRobotBody(const FmuConfig& c, std::vector<FmuVariable>& v) {
  using namespace fmu;
  if (!c.robot.finite_mass()) return;
  v.push_back(
      Bounded(Parameter(kRobotMass, "robot_mass", "kg",
                        "robot effective mass m_R along the impact line", c.robot.robot_mass),
              0, kMaxRobotMass));
  v.push_back(Bounded(Parameter(kDriveForce, "drive_force", "N",
                                "controller force before the reaction", c.robot.drive_force),
                      0, kMaxDetectForce));
}

void AddMotion(const FmuConfig& c, std::vector<FmuVariable>& v) {
  using namespace fmu;
  if (c.motion == FmuMotion::kDriven) {
    for (auto [vr, name, unit, desc, max] :
         {std::tuple{kS, "s", "m",
                     "robot position into the arm surface (cubic Hermite between "
                     "the last two samples)",
                     kMaxStopDepth},
          std::tuple{kV, "v", "m/s", "robot speed into the arm", kMaxSpeed}}) {
      v.push_back({vr, name, FmiType::kReal, "input", "continuous", FmiUnitName(unit), desc, 0.0,
                   -max, max});
    }
    return;
  }
  v.push_back(Output(kS, "s", "m", "robot position into the arm surface"));
  v.push_back(Output(kV, "v", "m/s",
                     c.robot.finite_mass()
                         ? "robot speed into the arm (its own under the contact force)"
                         : "robot speed into the arm (prescribed)"));
  if (c.motion == FmuMotion::kDecel) {
    v.push_back(
        Bounded(Parameter(kDepth, "depth", "m", "stop depth h", c.robot.depth), 0, kMaxStopDepth));
    v.push_back(Bounded(Parameter(kDecel, "decel", "m/s^2", "deceleration a", c.robot.decel),
                        kMinDeceleration, kMaxDeceleration));
    AddRobotBody(c, v);
    return;
  }
  const ReactiveParams& r = c.robot.reactive;
  v.push_back(Bounded(Parameter(kSpeed, "speed", "m/s", "contact speed", r.speed), 0, kMaxSpeed));
  v.push_back(
      Bounded(Parameter(kDetectForce, "detect_force", "N", "detection threshold", r.detect_force),
              0, kMaxDetectForce));
  v.push_back(
      Bounded(Parameter(kLatency, "latency", "s", "reaction latency", r.latency), 0, kMaxLatency));
  v.push_back(Bounded(Parameter(kBrake, "brake", "m/s^2", "braking deceleration", r.brake), 0,
                      kMaxDeceleration));
  v.push_back(Flag(kAfter, "after", "after the stop: 0 hold, 1 retract",
                   r.after == AfterStop::kRetract ? 1 : 0));
  v.push_back(
      Bounded(Parameter(kRetractSpeed, "retract_speed", "m/s", "retract speed", r.retract_speed), 0,
              kMaxSpeed));
  AddRobotBody(c, v);
}

std::string Xml(std::string_view s) { return detail::EscapeMarkup(s); }

std::string Number(double x) { return fmt::format("{}", x); }  // shortest round-trip

void AppendUnitDefinitions(const std::vector<FmuVariable>& vars, std::string& out) {
  out += "  <UnitDefinitions>\n";
  for (const FmiUnit& u : kUnits) {
    bool used = false;
    for (const auto& v : vars) used = used || v.unit == u.name;
    if (!used) continue;
    std::string base;
    for (auto [key, e] : {std::pair{"kg", u.kg}, {"m", u.m}, {"s", u.s}, {"rad", u.rad}})
      if (e != 0) base += fmt::format(" {}=\"{}\"", key, e);
    fmt::format_to(std::back_inserter(out), "    <Unit name=\"{}\"><BaseUnit{}/></Unit>\n",
                   Xml(u.name), base);
  }
  out += "  </UnitDefinitions>\n";
}

void AppendVariable(const FmuVariable& v, std::size_t index, std::string& out) {
  fmt::format_to(std::back_inserter(out),
                 "    <!-- index {} -->\n    <ScalarVariable name=\"{}\" valueReference=\"{}\" "
                 "description=\"{}\" causality=\"{}\" variability=\"{}\"",
                 index, Xml(v.name), v.vr, Xml(v.description), v.causality, v.variability);
  // Parameters are "exact" (their start is used); outputs are calculated (no start);
  // inputs carry a start and no initial attribute (FMI 2.0 §2.2.7).
  if (v.causality == "parameter") out += " initial=\"exact\"";
  if (v.causality == "output") out += " initial=\"calculated\"";
  out += ">\n      ";
  const bool real = v.type == FmiType::kReal;
  out += real ? "<Real" : "<Integer";
  if (real && !v.unit.empty()) out += fmt::format(" unit=\"{}\"", Xml(v.unit));
  if (v.min) out += fmt::format(" min=\"{}\"", Number(*v.min));
  if (v.max) out += fmt::format(" max=\"{}\"", Number(*v.max));
  if (v.start)
    out += fmt::format(" start=\"{}\"",
                       real ? Number(*v.start) : fmt::format("{}", std::lround(*v.start)));
  out += "/>\n    </ScalarVariable>\n";
}

}  // namespace

namespace {
constexpr auto kFmuMotionNames =
    util::MakeNameTable<FmuMotion::kReactive>("driven", "decel", "reactive");
}  // namespace

std::string_view FmuMotionName(FmuMotion m) { return kFmuMotionNames.Name(m, "?"); }
std::optional<FmuMotion> ParseFmuMotion(std::string_view name) {
  return kFmuMotionNames.Parse(name);
}

namespace {
constexpr auto kFmuRunStatusNames = util::MakeNameTable<FmuRunStatus::kFailed>(
    "ok", "outside_domain", "truncated", "invalid_geometry", "failed");
}  // namespace

std::string_view FmuRunStatusName(FmuRunStatus s) { return kFmuRunStatusNames.Name(s, "?"); }

std::string FmuCheckValue(const FmuVariable& v, double x) {
  if (!std::isfinite(x)) return fmt::format("{} = {} is not finite", v.name, x);
  if (v.min && x < *v.min) return fmt::format("{} = {} is below its min {}", v.name, x, *v.min);
  if (v.max && x > *v.max) return fmt::format("{} = {} is above its max {}", v.name, x, *v.max);
  if (v.type == FmiType::kInteger && x != std::floor(x))
    return fmt::format("{} = {} is not a whole number", v.name, x);
  return {};
}

// A model parameter's description; a unit FMI cannot declare (N/m^n) is named there.
std::string ParamDescription(const ParamInfo& info) {
  std::string d(info.meaning);
  if (info.unit != "1" && FmiUnitName(info.unit).empty()) d += fmt::format(" [{}]", info.unit);
  return d;
}

std::vector<FmuVariable> FmuVariables(const FmuConfig& c) {
  std::vector<FmuVariable> v;
  AddOutputs(c, v);
  AddMotion(c, v);
  const auto info = c.params.Info();
  for (std::size_t i = 0; i < info.size(); ++i)
    v.push_back(
        Bounded(Parameter(fmu::kModelParam0 + static_cast<unsigned>(i), std::string(info[i].name),
                          info[i].unit, ParamDescription(info[i]), c.params.Get(i)),
                0, std::nullopt));
  v.push_back(Bounded(Parameter(fmu::kHapticScale, "haptic_scale", "1",
                                "haptic scale of the render force, in (0, 1]", c.haptic_scale),
                      0, 1));
  v.push_back(Bounded(
      Parameter(fmu::kForceMax, "force_max", "N", "device limit of the render force", c.force_max),
      0, std::nullopt));
  v.push_back(
      Bounded(Parameter(fmu::kRtol, "rtol", "1", "relative tolerance of the integration", c.rtol),
              kMinMeetableRtol, 1));
  v.push_back(Flag(fmu::kContact, "contact", "contact law: 0 bilateral, 1 unilateral",
                   c.contact == Contact::kUnilateral ? 1 : 0));
  return v;
}

std::string FmuModelIdentifier(const FmuConfig& c) {
  return fmt::format("hrimpact_{}_{}", ModelName(c.params.kind()), FmuMotionName(c.motion));
}

std::string FmuGuid(const FmuConfig& c) {
  // A fixed namespace for hrimpact FMUs: the GUID is then a function of the content only.
  static const boost::uuids::uuid kNamespace{{0x6b, 0x1e, 0x3f, 0x52, 0x9c, 0x4d, 0x4a, 0x0e, 0x8f,
                                              0x21, 0x5d, 0x70, 0xa3, 0xc9, 0x14, 0xe6}};
  boost::uuids::name_generator_sha1 gen(kNamespace);
  const std::string name =
      FmuModelIdentifier(c) + "\n" + FmuSettingsToml(c) + "\n" + FormatParamFile(c.params);
  return "{" + boost::uuids::to_string(gen(name)) + "}";
}

std::string ModelDescriptionXml(const FmuConfig& c) {
  const std::vector<FmuVariable> vars = FmuVariables(c);
  const std::string id = FmuModelIdentifier(c);
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  fmt::format_to(std::back_inserter(out),
                 "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\" guid=\"{}\"\n"
                 "  description=\"{} arm impact model, {} robot motion, {} contact (hybrid "
                 "events located inside the steps)\"\n"
                 "  generationTool=\"hrimpact\" variableNamingConvention=\"flat\" "
                 "numberOfEventIndicators=\"0\">\n",
                 id, FmuGuid(c), ModelName(c.params.kind()), FmuMotionName(c.motion),
                 ContactName(c.contact));
  // The state is a few numbers: rollback and serialization are cheap and exact.
  fmt::format_to(
      std::back_inserter(out),
      "  <CoSimulation modelIdentifier=\"{}\" needsExecutionTool=\"false\"\n"
      "    canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\"\n"
      "    maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\"\n"
      "    canBeInstantiatedOnlyOncePerProcess=\"false\" "
      "canNotUseMemoryManagementFunctions=\"true\"\n"
      "    canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" "
      "providesDirectionalDerivative=\"false\"/>\n",
      id);
  AppendUnitDefinitions(vars, out);
  out +=
      "  <LogCategories>\n"
      "    <Category name=\"logStatusError\" description=\"calls refused with fmi2Error\"/>\n"
      "    <Category name=\"logStatusWarning\" description=\"warnings\"/>\n"
      "    <Category name=\"logEvents\" description=\"hybrid events located in a step\"/>\n"
      "    <Category name=\"logCalls\" description=\"every FMI function call\"/>\n"
      "  </LogCategories>\n";
  // The window `hrimpact simulate` uses; a driven FMU's end is its importer's robot's.
  const std::optional<double> stop = c.DefaultStopTime();
  out += "  <DefaultExperiment startTime=\"0\"";
  if (stop) out += fmt::format(" stopTime=\"{}\"", Number(*stop));
  out += " stepSize=\"0.001\"/>\n";
  out += "  <ModelVariables>\n";
  for (std::size_t i = 0; i < vars.size(); ++i) AppendVariable(vars[i], i + 1, out);
  out += "  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n";
  std::string initial;
  for (std::size_t i = 0; i < vars.size(); ++i) {
    if (vars[i].causality != "output") continue;
    fmt::format_to(std::back_inserter(out), "      <Unknown index=\"{}\"/>\n", i + 1);
    fmt::format_to(std::back_inserter(initial), "      <Unknown index=\"{}\"/>\n", i + 1);
  }
  out += "    </Outputs>\n    <InitialUnknowns>\n" + initial +
         "    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n";
  return out;
}

}  // namespace hrimpact
