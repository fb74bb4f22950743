// hrimpact.assess / hrimpact.limit: the library's one verdict function (Assess, LimitDepth)
// on the arguments of `hrimpact assess` / `limit`, returning their --json objects.
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "bind.hpp"
#include "hrimpact/safety/assessment.hpp"
#include "hrimpact/safety/iso.hpp"
#include "hrimpact/util/error.hpp"
#include "limit_args.hpp"

namespace hrimpact::py {

SafetyKwargs ParseSafetyKwargs(std::string_view fn, const std::string& model,
                               const pb::kwargs& kw) {
  const bool limit = fn == "limit";
  SafetyKwargs s;
  s.kind = ModelArg(model);
  pb::object params = pb::none();  // read once contact_law is known
  for (const auto& [key, value] : kw) {
    const std::string_view name = KeyName(key);
    // limit searches the depth (decel) or the speed (reactive): neither is an argument.
    if (!(limit && (name == "depth" || name == "speed")) && SetMotionKwarg(name, value, s.motion))
      continue;
    if (name == "region") {
      s.options.region = Str(value, name);
      s.has_region = true;
    } else if (name == "site") {
      s.options.site = Str(value, name);
    } else if (name == "allow_other_region") {
      s.options.allow_other_region = Bool(value, name);
    } else if (name == "params") {
      params = pb::reinterpret_borrow<pb::object>(value);
    } else if (name == "area") {
      // [cm^2]: a number, or a str with an area unit ("150mm^2").
      if (!value.is_none())
        s.options.area = PyUnicode_Check(value.ptr()) ? ParseNumber(Str(value, name), name, "cm^2")
                                                      : Float(value, name);
    } else if (name == "t_end") {
      s.motion.spec.t_end = OptQuantity(value, name, Quantity::kTime);
    } else if (name == "iso_data") {
      if (!value.is_none()) s.iso_data = Path(value, name);
    } else if (limit && name == "max_depth") {
      s.max_depth = OptQuantity(value, name, Quantity::kLength);
    } else if (limit && name == "max_speed") {
      s.max_speed = OptQuantity(value, name, Quantity::kSpeed);
    } else if (limit && name == "min_speed") {
      s.min_speed = OptQuantity(value, name, Quantity::kSpeed);
    } else {
      static constexpr std::string_view kSafety[] = {
          "region", "area", "site", "params", "t_end", "iso_data", "allow_other_region"};
      static constexpr std::string_view kLimitMotion[] = {
          "motion",        "decel",   "detect_force", "latency",    "brake",       "after",
          "retract_speed", "profile", "contact",      "robot_mass", "drive_force", "contact_law"};
      static constexpr std::string_view kLimitOwn[] = {"max_depth", "max_speed", "min_speed"};
      if (limit) UnexpectedKwarg(fn, name, {kLimitMotion, kSafety, kLimitOwn});
      UnexpectedKwarg(fn, name, {kMotionKwargs, kSafety});
    }
  }
  if (!s.has_region)
    throw pb::type_error(fmt::format("{}() missing keyword argument 'region'", fn));
  s.params = ParamsArg(s.kind, params, s.motion.contact_law);
  return s;
}

// The ISO data, and the region, site and area checked against it (a bad region or area
// fails before anything is simulated).
IsoData IsoArgs(const SafetyKwargs& s) {
  IsoData iso = LoadIsoData(s.iso_data.empty() ? DefaultIsoData() : s.iso_data);
  (void)ResolveRegion(iso, s.options);
  return iso;
}

namespace {

// An InputError of the motion's `from` field said as the argument `to` ("depth: ..." ->
// "max_depth: ...": the limit's search range given as a motion's depth).
template <class F>
auto Renamed(std::string_view from, std::string_view to, F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    const std::string m = e.what();
    if (m.rfind(std::string(from) + ":", 0) == 0)
      throw InputError(std::string(to) + m.substr(from.size()));
    throw;
  }
}

}  // namespace

// limit's scenario and search options: decel searches the stop depth up to max_depth (or
// max_speed as its upper end, h = v^2/(2a)), reactive the contact speed up to max_speed;
// not given: the validated domain's (LimitOptions' 0). The upper end goes through the
// library's checks of a motion's depth or speed (ResolveMotion).
MotionKind LimitArgs(const SafetyKwargs& s, Scenario& sc, LimitOptions& lim) {
  ScenarioSpec spec = s.motion.spec;
  MotionSpec& m = spec.motion;
  const ValidatedDomain domain = DomainOf(s.kind);
  if (m.kind == MotionKind::kProfile)
    throw InputError(
        "motion: limit has nothing to search (a profile is one fixed trajectory, with no "
        "speed or depth to scale); judge it with assess(motion='profile')");
  if (m.kind != MotionKind::kReactive && s.min_speed)
    throw InputError(
        "min_speed: not used by motion decel (the search is over the stop depth, from 0)");
  if (m.kind == MotionKind::kReactive) {
    if (s.max_depth)
      throw InputError(
          "max_depth: not used by motion reactive (the search is over the contact speed: "
          "max_speed)");
    m.speed = s.max_speed.value_or(domain.speed_max);
  } else if (s.max_depth && s.max_speed) {
    throw InputError("max_depth: give the search's upper end as max_depth or max_speed, not both");
  } else if (s.max_speed) {
    m.speed = s.max_speed;
  } else {
    m.depth = s.max_depth.value_or(domain.depth_max);
  }
  lim.settled_window = !spec.t_end.has_value();
  sc = Renamed(m.kind == MotionKind::kReactive || s.max_speed ? "speed" : "depth",
               m.kind == MotionKind::kReactive || s.max_speed ? "max_speed" : "max_depth",
               [&] { return Resolve(spec); });
  if (m.kind == MotionKind::kReactive) {
    lim.max_speed = s.max_speed.value_or(0.0);
    if (s.min_speed) {
      spec.motion.speed = s.min_speed;  // the library's checks of a speed
      lim.min_speed =
          Renamed("speed", "min_speed", [&] { return Resolve(spec); }).robot.reactive.speed;
    }
  } else
    lim.max_depth = s.max_depth || s.max_speed ? sc.robot.depth : 0.0;
  return m.kind;
}

namespace {

// Runs `run(ws)` (an Assessment or LimitResult) without the GIL and returns its --json
// object (`json`); a failed simulation raises SimulationError naming its status.
template <class Run, class Json>
pb::object Judged(Run&& run, Json&& json) {
  std::string text;
  SimStatus status = SimStatus::kOk;
  std::string message;
  {
    pb::gil_scoped_release nogil;
    SimData ws;
    const auto r = run(ws);
    status = r.status;
    message = r.message;
    if (status == SimStatus::kOk) text = json(r, -1);
  }
  if (status != SimStatus::kOk) RaiseSimulationError(status, message);
  return JsonToPy(nlohmann::json::parse(text));
}

// The --json object with ISO/TS 15066 A.3's spring model of a robot with finite mass at
// contact speed v added under "iso_spring_model", as `assess --json` / `limit --json` add it.
std::string WithSpringModel(const std::string& text, const Scenario& sc, const BodyRegion& region,
                            const Assessment& a, double v) {
  if (!sc.robot.finite_mass()) return text;
  nlohmann::json j = nlohmann::json::parse(text);
  j["iso_spring_model"] = nlohmann::json::parse(
      SpringModelJson(IsoSpringModel(region, a.site, sc.robot.robot_mass, v, a.area)));
  return j.dump();
}

constexpr const char* kMotionArgs = R"(
  motion        "decel" (default) | "reactive" | "profile", with the arguments of
                simulate(): decel: depth [m] (or speed [m/s]) and decel [m/s^2];
                reactive: speed [m/s], detect_force [N], latency [s], brake [m/s^2],
                after "hold" | "retract", retract_speed [m/s]; profile: a CSV path or
                arrays of knots t [s], s [m][, v [m/s]]
  contact       "bilateral" (the paper's) | "unilateral"
  robot_mass    the robot effective mass m_R [kg] (decel, reactive hold; None: prescribed)
  drive_force   with robot_mass: the controller's force before the reaction [N] (default 0)
  contact_law   "kelvin-voigt" | "hunt-crossley"; None: the params')";

constexpr const char* kSafetyArgs = R"(
  region        ISO/TS 15066 body region (hrimpact.iso.regions(); the models are of the
                "lower-arm": another one needs allow_other_region=True and says so)
  area          contact area A [cm^2] (adds the pressure criteria); None: forces only
  site          specific area of the region ("": the one with the lowest pressure)
  params        None (defaults), a parameter file path, or a dict name -> value
  iso_data      ISO body-model data file (None: the bundled iso15066.toml)
Quantities may be strings with a unit ("20mm", "10ms"). Raises InputError (bad input:
the tool's one-line message, arguments named as here) or SimulationError (the simulation
failed; .status names it).)";

constexpr const char* kCommonSignature =
    "motion='decel', detect_force=None, latency=None, brake=None, after='hold', "
    "retract_speed=None, profile=None, contact='bilateral', robot_mass=None, drive_force=None, "
    "contact_law=None, region, area=None, site='', "
    "params=None, t_end=None, iso_data=None, allow_other_region=False";

// A docstring: the signature (after `model, *, `), what it returns, the motion's
// arguments, the function's own and the region's.
std::string Doc(std::string_view fn, std::string_view first, std::string_view last,
                std::string_view summary, std::string_view own) {
  return fmt::format("{}(model, *, {}{}{}) -> dict\n\n{}\n{}\n{}{}", fn, first, kCommonSignature,
                     last, summary, kMotionArgs, own, kSafetyArgs);
}

}  // namespace

void RegisterAssess(pb::module_& m) {
  pb::options sig;
  sig.disable_function_signatures();
  m.def(
      "assess",
      [](const std::string& model, const pb::kwargs& kw) {
        const SafetyKwargs s = ParseSafetyKwargs("assess", model, kw);
        const Scenario sc = Resolve(s.motion.spec);
        const IsoData iso = IsoArgs(s);
        const BodyRegion& region = ResolveRegion(iso, s.options);
        return Judged([&](SimData& ws) { return Assess(s.params, sc, iso, s.options, ws); },
                      [&](const Assessment& a, int indent) {
                        return WithSpringModel(AssessmentJson(a, indent), sc, region, a,
                                               a.metrics.v_init);
                      });
      },
      pb::arg("model"),
      Doc("assess", "depth=None, speed=None, decel=None, ", "",
          "Simulates one impact and judges it against the ISO/TS 15066 limits (`hrimpact "
          "assess --json`): a dict with the verdict ('PASS', 'FAIL', 'INVALID'), its reasons, "
          "every criterion (value, limit, margin [%], source), the metrics and the warnings.",
          "  t_end         end time [s]; None: the robot's stop + 0.5 s settling (F(t_end) is "
          "the\n                clamping force)")
          .c_str());

  m.def(
      "limit",
      [](const std::string& model, const pb::kwargs& kw) {
        const SafetyKwargs s = ParseSafetyKwargs("limit", model, kw);
        Scenario sc;
        LimitOptions lim;
        const MotionKind motion = LimitArgs(s, sc, lim);
        const IsoData iso = IsoArgs(s);
        const BodyRegion& region = ResolveRegion(iso, s.options);
        return Judged(
            [&](SimData& ws) {
              return motion == MotionKind::kReactive
                         ? LimitSpeed(s.params, sc, iso, s.options, lim, {}, ws)
                         : LimitDepth(s.params, sc, iso, s.options, lim, {}, ws);
            },
            [&](const LimitResult& r, int indent) {
              return WithSpringModel(LimitJson(r, indent), sc, region, r.at,
                                     r.speed ? *r.speed : r.at.metrics.v_init);
            });
      },
      pb::arg("model"),
      Doc("limit", "decel=None, ", ", max_depth=None, max_speed=None, min_speed=None",
          "The largest stop depth [m] (decel) or contact speed [m/s] (reactive) whose full "
          "ISO/TS 15066 verdict (transient and quasi-static) is PASS (`hrimpact limit "
          "--json`): a dict with depth [m] and speed [m/s] (every smaller value passes too; "
          "None when nothing passes), bound ('fail', 'invalid', 'range', 'none'), the "
          "assessment at the limit and beyond it, and the search's figures. A profile has "
          "nothing to search (InputError).",
          "  max_depth     decel: upper end of the search [m] (or \"50mm\"; None: the\n"
          "                validated domain's largest stop depth)\n"
          "  max_speed     decel: upper end as a contact speed v [m/s] instead (h = v^2/(2a));\n"
          "                reactive: upper end of the speed search [m/s] (None: the validated\n"
          "                domain's largest contact speed)\n"
          "  min_speed     reactive: lower end of the speed search [m/s] (None: the validated\n"
          "                domain's smallest contact speed)\n"
          "  t_end         None: each candidate its settled window; a number: that window [s] "
          "for\n                every candidate")
          .c_str());
}

}  // namespace hrimpact::py
