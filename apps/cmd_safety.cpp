// hrimpact iso speed | iso regions | assess | limit: ISO/TS 15066 safety verdicts beside
// the impact models (include/hrimpact/safety/iso.hpp, docs/safety.md).
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hrimpact/core/units.hpp"
#include "hrimpact/safety/assessment.hpp"
#include "hrimpact/util/error.hpp"
#include "motion_flags.hpp"
#include "robot_flags.hpp"
#include "util/json_null.hpp"

namespace hrimpact::cli {
namespace {

using nlohmann::json;

void Print(const std::string& s) { std::fputs(s.c_str(), stdout); }

std::string Pct(double margin) { return fmt::format("{:+.1f} %", margin); }

// Flags shared by assess and limit.
struct ModelArgs : ModelFlags, IsoFlags {
  std::string decel;
  MotionArgs motion;
  UrdfMassArgs urdf_mass;  // --urdf ...: the robot mass as the robot's m_u(q)
  std::string t_end;
  const CLI::Option* t_end_flag = nullptr;
  bool json = false, allow_other_region = false, fail_exit = false, allow_extrapolation = false;

  AssessOptions Options() const {
    AssessOptions o;
    o.region = region;
    o.site = site;
    o.area = ParseArea(area);
    o.allow_other_region = allow_other_region;
    return o;
  }
};

void AddJudgedFlags(CLI::App* cmd, ModelArgs& a) {
  AddModelFlags(cmd, a);
  cmd->add_option("--decel", a.decel, "decel: deceleration a after contact [m/s^2]");
  AddMotionFlags(cmd, a.motion);
  AddUrdfMassFlags(cmd, a.urdf_mass);
  AddIsoFlags(cmd, a, "ISO/TS 15066 body region (see `hrimpact iso regions`)", true);
  a.t_end_flag = cmd->add_option("--t-end", a.t_end,
                                 "end time [s] (default: the robot's stop + 0.5 s settling, at "
                                 "least 0.5 s); F(t_end) is the clamping force");
  AddOptions(cmd,
             {{"--allow-other-region", &a.allow_other_region,
               "judge a region other than lower-arm with the forearm models (the verdict says so)"},
              {"--fail-exit", &a.fail_exit,
               "exit with code 1 unless the verdict is PASS inside the validated domain"},
              {"--allow-extrapolation", &a.allow_extrapolation,
               "with --fail-exit: a PASS outside the validated domain exits 0 too"},
              {"--json", &a.json, "print the result as one JSON object"}});
}

// --fail-exit: the verdict as the exit code, after the output. A PASS outside the
// validated domain is an extrapolation: not a PASS to sign unless --allow-extrapolation.
void ExitOnVerdict(const ModelArgs& a, Verdict v, bool in_domain) {
  if (!a.fail_exit) return;
  if (v != Verdict::kPass) throw CliExit(1, "");
  if (!in_domain && !a.allow_extrapolation)
    throw CliExit(1,
                  "--fail-exit: the PASS lies outside the validated domain (an extrapolation); "
                  "--allow-extrapolation accepts it");
}

IsoData LoadIso(const std::string& path) {
  return LoadIsoData(path.empty() ? DefaultIsoDataPath() : path);
}

// ----------------------------------------------------------------------------- iso speed
struct SpeedArgs : IsoFlags {
  std::string robot_mass, payload = "0", contact = "transient";
  bool json = false;
};

void RunIsoSpeed(const SpeedArgs& a) {
  const auto contact = ParseContactType(a.contact);
  if (!contact)
    throw InputError(
        fmt::format("--contact: unknown contact type '{}' (expected transient or "
                    "quasi-static)",
                    a.contact));
  const double mass =
      RequirePositive(ParseNumber(a.robot_mass, "--robot-mass", "kg"), "--robot-mass");
  const double payload = ParseNumber(a.payload, "--payload", "kg");
  if (payload < 0) throw InputError(fmt::format("--payload: must be >= 0 (got {})", payload));
  const std::optional<double> area = ParseArea(a.area);
  const IsoData iso = LoadIso(a.iso_data);
  const BodyRegion& r = iso.Region(a.region);
  const PermissibleSpeed v = IsoSpeed(r, a.site, *contact, mass, payload, area);
  if (a.json) {
    std::puts(PermissibleSpeedJson(iso, r, mass, payload, v).c_str());
    return;
  }
  std::string out = fmt::format(
      "{} permissible speed (Annex A; limits of Table A.2, k and m_H of Table A.3), {} ({}), {} "
      "contact\n"
      "  robot effective mass m_R  {:.5g} kg   (M/2 + m_L = {:.5g}/2 + {:.5g})\n"
      "  body effective mass  m_H  {:.5g} kg\n"
      "  reduced mass         mu   {:.5g} kg\n"
      "  spring constant      k    {:.5g} N/mm\n"
      "  force limit               {:.5g} N            -> v = {:.4f} m/s, E = {:.4g} J\n",
      r.edition, r.name, r.id, ContactTypeName(*contact), v.robot_effective_mass, mass, payload,
      r.mass, v.reduced_mass, r.stiffness / 1e3, v.force_limit, v.speed_force, v.energy_force);
  if (area)
    out += fmt::format(
        "  pressure limit            {:.5g} N/cm^2 x {:.4g} cm^2 = {:.5g} N  -> v = {:.4f} "
        "m/s, E = {:.4g} J   (site {})\n",
        v.pressure_limit, *area, v.pressure_limit * *area, *v.speed_pressure, *v.energy_pressure,
        v.site);
  else
    out += fmt::format(
        "  pressure limit            {:.5g} N/cm^2 (site {}; give --area CM2 to apply it)\n",
        v.pressure_limit, v.site);
  out += fmt::format("  permissible speed         {:.4f} m/s  ({} governs; energy {:.4g} J)\n",
                     v.speed, v.governing, v.energy);
  Print(out);
}

void RunIsoRegions(const std::string& path, bool as_json) {
  const IsoData iso = LoadIso(path);
  if (as_json) {
    json regions = json::array();
    for (const auto& r : iso.regions) {
      json sites = json::array();
      // No transient figure where transient contact is not permitted (skull, face).
      auto transient = [&](auto limit) {
        return r.transient_allowed ? json(limit()) : json(nullptr);
      };
      for (const auto& s : r.sites)
        sites.push_back({{"id", s.id},
                         {"name", s.name},
                         {"number", s.number},
                         {"pressure_qs", s.pressure_qs},
                         {"pressure_transient",
                          transient([&] { return r.PressureLimit(ContactType::kTransient, s); })}});
      regions.push_back(
          {{"id", r.id},
           {"name", r.name},
           {"edition", r.edition},
           {"transient_allowed", r.transient_allowed},
           {"force_qs", r.force_qs},
           {"force_transient", transient([&] { return r.ForceLimit(ContactType::kTransient); })},
           {"stiffness", r.stiffness},
           {"mass", r.mass},
           {"default_site", r.Site("").id},
           {"sites", sites}});
    }
    std::puts(json{{"standard", iso.standard},
                   {"also_in", iso.also_in},
                   {"tables", iso.tables},
                   {"sources", iso.sources},
                   {"source", iso.source},
                   {"regions", regions}}
                  .dump(2)
                  .c_str());
    return;
  }
  std::string out =
      fmt::format("{} — {}\n{}(data: {})\n", iso.standard, iso.tables,
                  iso.also_in.empty() ? "" : fmt::format("also in {}\n", iso.also_in), iso.source);
  for (const auto& r : iso.regions) {
    out += fmt::format("\n{} ({}, {}): F_QS {:.4g} N ({}), k {:.4g} N/mm, m_H {:.4g} kg\n", r.id,
                       r.name, r.edition, r.force_qs,
                       r.transient_allowed ? fmt::format("transient {:.4g} N",
                                                         r.ForceLimit(ContactType::kTransient))
                                           : std::string("transient contact not permitted"),
                       r.stiffness / 1e3, r.mass);
    const std::string def = r.Site("").id;
    for (const auto& s : r.sites)
      out += fmt::format(
          "  --site {:<34} p_QS {:>5.4g} N/cm^2{}{}{}\n", s.id, s.pressure_qs,
          r.transient_allowed
              ? fmt::format(" (transient {:.4g})", r.PressureLimit(ContactType::kTransient, s))
              : std::string(),
          s.number ? fmt::format("  no. {}", *s.number) : "",
          s.id == def ? "  [default: lowest]" : "");
  }
  Print(out);
}

// ------------------------------------------------------------------------------ assess
struct AssessArgs : ModelArgs {
  std::string depth;
};

// "ISO/TS 15066:2016 Table A.2 (also in ISO 10218-2:2025, ...)".
std::string Source(const Assessment& a) {
  return a.also_in.empty() ? fmt::format("{} Table A.2", a.standard)
                           : fmt::format("{} Table A.2 (also in {})", a.standard, a.also_in);
}

// The criteria table, the verdict and its reasons (shared by assess and limit).
std::string CriteriaText(const Assessment& a) {
  std::string out;
  for (const auto& c : a.criteria) {
    std::string result =
        c.informative ? (c.pass ? "below (informative)" : "ABOVE (informative, not in the verdict)")
                      : (c.pass ? "PASS" : "FAIL");
    if (a.verdict == Verdict::kInvalid && !c.informative) result = "(no verdict)";
    out += fmt::format("  {:<22} {:>9.4g} {:<7} limit {:>7.4g} {:<7} margin {:>8}  {}\n",
                       c.quantity, c.value, c.unit, c.limit, c.unit, Pct(c.margin), result);
    out += fmt::format("  {:<22} ({})\n", "", c.source);
  }
  if (a.verdict == Verdict::kInvalid) {
    out += "  verdict: INVALID (no verdict is given)\n";
  } else {
    const SafetyCriterion& g = a.criteria[a.governing];
    out += fmt::format("  verdict: {} (governing: {}, margin {}){}\n", VerdictName(a.verdict),
                       g.quantity, Pct(g.margin),
                       a.run.in_domain() ? "" : " -- outside the validated domain");
  }
  // Where the verdict is, not only on stderr: what lies outside the validated domain.
  for (const auto& d : a.run.domain)
    out +=
        fmt::format("    outside the validated domain: {} (an extrapolation of the models)\n", d);
  for (const auto& r : a.reasons) out += fmt::format("    reason: {}\n", FieldsToFlags(r));
  for (const auto& w : a.warnings)
    if (!w.starts_with("outside the validated domain")) out += fmt::format("    note: {}\n", w);
  return out;
}

// What a motion other than decel did: its detection and the depth it reached.
std::string MotionText(const RobotMotion& robot, const Metrics& m) {
  std::string out;
  if (robot.kind == MotionKind::kReactive)
    out += m.t_detect ? fmt::format("  detected at {:.5g} ms, braking from {:.5g} ms\n",
                                    *m.t_detect * 1e3, *m.t_react * 1e3)
                      : std::string("  not detected before t_end\n");
  if (robot.kind != MotionKind::kDecel)
    out += fmt::format("  depth reached {:.5g} mm\n", m.stop_depth * 1e3);
  return out;
}

// A limit printed with `decimals` decimals, rounded down: the printed number passes.
double Down(double x, int decimals) {
  const double f = std::pow(10.0, decimals);
  return std::floor(x * f * (1 + 1e-12)) / f;
}

// ISO/TS 15066 Annex A.3's spring model beside a finite-mass result (docs/model.md §11).
std::string SpringText(const SpringModel& f, double model_peak) {
  return fmt::format(
      "  ISO/TS 15066 A.3 spring model, m_R = {:.4g} kg (mu = {:.4g} kg): permissible speed "
      "{:.4f} m/s ({}-governed); peak force at {:.4g} m/s {:.5g} N (model {:.5g} N)\n",
      f.permissible.robot_effective_mass, f.permissible.reduced_mass, Down(f.permissible.speed, 4),
      f.permissible.governing, f.contact_speed, f.peak_force, model_peak);
}

// A --json object with the spring model's (a prescribed robot: the text as it is).
std::string WithSpring(const std::string& text, const std::optional<SpringModel>& f) {
  if (!f) return text;
  json j = json::parse(text);
  j["iso_spring_model"] = json::parse(SpringModelJson(*f));
  return j.dump(2);
}

void RunAssess(const AssessArgs& a) {
  const ModelKind kind = a.Kind();
  Scenario sc;
  sc.robot = ParseMotionFlags(a.motion, a.depth, a.decel);
  sc.contact = a.ContactLaw();
  sc.t_end = EndTimeOrSettled(a.t_end_flag->count() > 0, a.t_end, sc.robot);
  const AssessOptions opt = a.Options();
  const IsoData iso = LoadIso(a.iso_data);
  const BodyRegion& region = ResolveRegion(iso, opt);  // bad region/site/area: fail first
  const ModelParams params = a.Params();

  SimData ws;
  const Assessment as = Assess(params, sc, iso, opt, ws);
  if (as.status != SimStatus::kOk) {
    SimResult failed;
    failed.status = as.status;
    failed.message = as.message;
    ThrowIfFailed(failed);
  }
  WarnOutsideDomain(as.run.domain);
  std::optional<SpringModel> spring;
  if (sc.robot.finite_mass())
    spring = IsoSpringModel(region, as.site, sc.robot.robot_mass, as.metrics.v_init, as.area);
  if (a.json) {
    std::puts(WithSpring(AssessmentJson(as), spring).c_str());
    ExitOnVerdict(a, as.verdict, as.run.in_domain());
    return;
  }
  const Metrics& m = as.metrics;
  std::string out = fmt::format(
      "{} impact on {} ({}), {}, contact speed {:.4g} m/s\n"
      "  limits: {}, site {}{}\n",
      ModelName(kind), as.region_name, as.region, DescribeMotion(sc.robot), m.v_init, Source(as),
      as.site, as.area ? fmt::format(", contact area {:.4g} cm^2", *as.area) : "");
  out +=
      fmt::format("  peak force {:.5g} N at {:.4g} ms; {}; force at t_end = {:.4g} s: {:.5g} N\n",
                  m.peak_force, m.t_peak_force * 1e3,
                  std::isfinite(m.t_imp) ? fmt::format("robot stops at {:.4g} ms", m.t_imp * 1e3)
                                         : std::string("the robot does not stop before t_end"),
                  sc.t_end, m.final_force);
  out += MotionText(sc.robot, m);
  out += CriteriaText(as);
  out += fmt::format(
      "  effective mass at the impact point: model {:.4g} kg ({}), ISO {:.4g} kg "
      "({} Table A.3)\n",
      as.model_effective_mass, kind == ModelKind::kPmla ? "J/r^2" : "2-DOF chain at rest posture",
      as.iso_effective_mass, as.standard);
  if (spring) out += SpringText(*spring, m.peak_force);
  if (as.energy)
    out += fmt::format(
        "  energy transferred (integral F ds/dt dt): {:.4g} J{}\n", *as.energy,
        as.area ? fmt::format(" = {:.4g} J/cm^2 over the contact area", *as.energy / *as.area)
                : "");
  Print(out);
  ExitOnVerdict(a, as.verdict, as.run.in_domain());
}

// ------------------------------------------------------------------------------- limit
struct LimitArgs : ModelArgs {
  std::string max_depth, min_speed, max_speed;
};

// The search range's note: its resolution, and whether it extends the validated domain.
std::string RangeNote(const LimitResult& lr, const char* unit, double scale) {
  std::string out = fmt::format(
      "  (scan of {} steps of {:.3g} {} upward through the range, each pass->fail edge narrowed "
      "to {:.2g} %; {} simulations)\n",
      lr.scan_points, lr.scan_step * scale, unit, lr.rel_tol * 100, lr.simulations);
  if (lr.extrapolated)
    out +=
        "  the search range extends beyond the validated domain of the models: a limit there is "
        "an extrapolation\n";
  return out;
}

// "a hair beyond" / "no verdict beyond" line of a search's bound; `x` formats a value.
template <class X>
std::string BeyondText(const LimitResult& lr, X x) {
  const Assessment& b = *lr.beyond;
  if (lr.bound == "fail")
    return fmt::format("  a hair beyond, at {}: FAIL ({})\n", x(b),
                       b.reasons.empty() ? "" : b.reasons.front());
  return fmt::format(
      "  beyond {} the models give no verdict ({}): this bounds the models' answer, not a "
      "safety limit beyond it\n",
      x(lr.at), b.reasons.empty() ? "" : FieldsToFlags(b.reasons.front()));
}

std::string LimitDepthText(const LimitResult& lr, double decel) {
  const Assessment& at = lr.at;
  if (lr.bound == "range")
    return fmt::format(
        "  every stop depth up to {:.4f} mm (contact speed {:.4f} m/s) passes; at {:.4f} mm:\n",
        Down(lr.max_depth * 1e3, 4), Down(std::sqrt(2 * decel * lr.max_depth), 4),
        Down(lr.max_depth * 1e3, 4));
  if (lr.bound == "none")
    return fmt::format(
        "  no stop depth in (0, {:.4g} mm] passes: already the smallest tried, {:.4g} mm, does "
        "not:\n",
        lr.max_depth * 1e3, at.scenario.robot.depth * 1e3);
  return fmt::format(
             "  every stop depth up to {:.4f} mm (contact speed {:.4f} m/s) passes; peak force "
             "{:.5g} N there\n",
             Down(*lr.depth * 1e3, 4), Down(*lr.speed, 4), at.metrics.peak_force) +
         BeyondText(lr, [](const Assessment& a) {
           return fmt::format("{:.4f} mm", a.scenario.robot.depth * 1e3);
         });
}

std::string LimitSpeedText(const LimitResult& lr) {
  const Assessment& at = lr.at;
  const Metrics& m = at.metrics;
  const std::string detected =
      m.t_detect ? fmt::format("detected at {:.4g} ms", *m.t_detect * 1e3) : "not detected";
  const std::string from = fmt::format("{:.4g}", lr.min_speed);
  if (lr.bound == "range")
    return fmt::format("  every contact speed from {} to {:.4f} m/s passes; at {:.4f} m/s ({}):\n",
                       from, Down(lr.max_speed, 4), Down(lr.max_speed, 4), detected);
  if (lr.bound == "none")
    return fmt::format(
        "  no contact speed in [{}, {:.4g}] m/s passes: already the lowest, {:.4g} m/s, does "
        "not:\n",
        from, lr.max_speed, at.scenario.robot.reactive.speed);
  return fmt::format(
             "  every contact speed from {} to {:.4f} m/s passes ({} there, depth reached "
             "{:.4g} mm, peak force {:.5g} N)\n",
             from, Down(*lr.speed, 4), detected, m.stop_depth * 1e3, m.peak_force) +
         BeyondText(lr, [](const Assessment& a) {
           return fmt::format("{:.4f} m/s", a.scenario.robot.reactive.speed);
         });
}

void RunLimit(const LimitArgs& a) {
  const ModelKind kind = a.Kind();
  Scenario sc;
  LimitOptions lim;
  const MotionKind motion =
      LimitSetup(a.motion, a.decel, a.max_depth, a.min_speed, a.max_speed, a.contact,
                 a.t_end_flag->count() > 0 ? &a.t_end : nullptr, sc, lim);
  const AssessOptions opt = a.Options();
  const IsoData iso = LoadIso(a.iso_data);
  const BodyRegion& region = ResolveRegion(iso, opt);
  const ModelParams params = a.Params();

  SimData ws;
  const bool by_speed = motion == MotionKind::kReactive;
  const LimitResult lr = by_speed ? LimitSpeed(params, sc, iso, opt, lim, {}, ws)
                                  : LimitDepth(params, sc, iso, opt, lim, {}, ws);
  if (lr.status != SimStatus::kOk)
    throw CliExit(
        3, fmt::format("limit search failed ({}): {}", SimStatusName(lr.status), lr.message));
  WarnOutsideDomain(lr.at.run.domain);
  // A finite robot mass: the spring model's figure for that m_R, at the limit's speed (at
  // the speed judged when none passes).
  std::optional<SpringModel> spring;
  const double v_at = lr.speed ? *lr.speed : lr.at.metrics.v_init;
  if (sc.robot.finite_mass())
    spring = IsoSpringModel(region, lr.at.site, sc.robot.robot_mass, v_at, lr.at.area);
  if (a.json) {
    std::puts(WithSpring(LimitJson(lr), spring).c_str());
    ExitOnVerdict(a, lr.verdict, lr.at.run.in_domain());
    return;
  }
  const Assessment& at = lr.at;
  const ForceLimit& fl = lr.force_limit;
  const ReactiveParams& r = sc.robot.reactive;
  const std::string what =
      by_speed
          ? fmt::format(
                "reactive (F_det = {:.4g} N, latency {:.4g} ms, a_b = {:.4g} m/s^2, {}{}): "
                "the largest contact speed",
                r.detect_force, r.latency * 1e3, r.brake, AfterStopName(r.after),
                sc.robot.finite_mass() ? fmt::format(", robot mass {:.4g} kg", sc.robot.robot_mass)
                                       : std::string())
          : fmt::format("a = {:.4g} m/s^2{}: the largest stop depth", sc.robot.decel,
                        sc.robot.finite_mass()
                            ? fmt::format(", robot mass {:.4g} kg (h = v^2/(2a) of the "
                                          "unloaded robot: the contact speed v is searched)",
                                          sc.robot.robot_mass)
                            : std::string());
  std::string out = fmt::format(
      "{} model, {} ({}), {} whose full verdict (transient and quasi-static) is PASS\n"
      "  limits: {}, site {}{}; transient F_lim = {:.5g} N ({}-governed)\n",
      ModelName(kind), at.region_name, at.region, what, Source(at), at.site,
      at.area ? fmt::format(", contact area {:.4g} cm^2", *at.area) : "", fl.value, fl.governing);
  out += by_speed ? LimitSpeedText(lr) : LimitDepthText(lr, sc.robot.decel);
  out += CriteriaText(at);
  out += by_speed ? RangeNote(lr, "m/s", 1) : RangeNote(lr, "mm", 1e3);
  if (spring) out += SpringText(*spring, lr.at.metrics.peak_force);
  out += fmt::format("  (ISO spring-mass speed for an unlimited robot mass: {:.4f} m/s)\n",
                     Down(lr.iso_speed_rigid_robot, 4));
  Print(out);
  ExitOnVerdict(a, lr.verdict, lr.at.run.in_domain());
}

}  // namespace

void RegisterSafety(CLI::App& app) {
  // iso speed / iso regions
  auto* iso = app.add_subcommand("iso", "ISO/TS 15066 Annex A body-model limits");
  iso->require_subcommand(1);
  {
    auto* cmd =
        iso->add_subcommand("speed", "Permissible relative speed (ISO/TS 15066 spring-mass model)");
    auto a = std::make_shared<SpeedArgs>();
    AddIsoFlags(cmd, *a, "body region (see `hrimpact iso regions`)", true);
    cmd->add_option("--robot-mass", a->robot_mass, "total mass M of the moving robot parts [kg]")
        ->required();
    AddOptions(cmd,
               {{"--payload", &a->payload, "effective payload incl. tool m_L [kg] (default 0)"},
                {"--contact", &a->contact, "transient (default) | quasi-static"},
                {"--json", &a->json, "print one JSON object"}});
    cmd->callback([a] { WithFlags([&] { RunIsoSpeed(*a); }); });
  }
  {
    auto* cmd =
        iso->add_subcommand("regions", "List the body regions and specific areas of the data file");
    auto path = std::make_shared<std::string>();
    auto as_json = std::make_shared<bool>(false);
    cmd->add_option("--iso-data", *path, "body-model data file (default: bundled)");
    cmd->add_flag("--json", *as_json, "print one JSON object");
    cmd->callback([path, as_json] { WithFlags([&] { RunIsoRegions(*path, *as_json); }); });
  }
  {
    auto* cmd = app.add_subcommand(
        "assess", "Simulate one impact and judge it against ISO/TS 15066 limits (PASS/FAIL)");
    auto a = std::make_shared<AssessArgs>();
    AddJudgedFlags(cmd, *a);
    AddDepthSpeedFlags(cmd, a->depth, a->motion);
    cmd->callback([a] {
      WithFlags([&] {
        ApplyUrdfMass(a->urdf_mass, a->motion);
        RunAssess(*a);
      });
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "limit",
        "Largest stop depth (decel) or contact speed (reactive) whose full ISO/TS 15066 verdict "
        "(transient and quasi-static) is PASS");
    auto a = std::make_shared<LimitArgs>();
    AddJudgedFlags(cmd, *a);
    cmd->add_option("--max-depth", a->max_depth,
                    "decel: upper end of the search (default: the validated 30 mm)");
    cmd->add_option("--max-speed", a->max_speed,
                    "decel: upper end as a contact speed V [m/s] instead, h = V^2/(2a); "
                    "reactive: upper end of the speed search (default: the validated 0.55 m/s)");
    cmd->add_option("--min-speed", a->min_speed,
                    "reactive: lower end of the speed search (default: the validated domain's, "
                    "0.10 m/s PMLA, 0.14 m/s human arm)");
    cmd->callback([a] {
      WithFlags([&] {
        ApplyUrdfMass(a->urdf_mass, a->motion);
        RunLimit(*a);
      });
    });
  }
}

}  // namespace hrimpact::cli
