// The verdict of a simulated impact: criteria, run checks, PASS/FAIL/INVALID, and its
// JSON (assessment.hpp).
#include "hrimpact/safety/assessment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "hrimpact/util/error.hpp"
#include "safety/robot_body_json.hpp"
#include "util/json_null.hpp"
#include "util/name_table.hpp"

namespace hrimpact {

namespace {
constexpr auto kVerdictNames = util::MakeNameTable<Verdict::kInvalid>("PASS", "FAIL", "INVALID");
}  // namespace

std::string_view VerdictName(Verdict v) { return kVerdictNames.Name(v, "INVALID"); }

namespace {

// The criteria of the verdict, in order, each as (value, limit): the one definition
// that JudgeRun (with names and sources) and JudgeSummary (numbers only) share.
enum class Kind { kTransientForce, kTransientPressure, kQsForce, kQsPressure };

template <class F>
void ForEachCriterion(const BodyRegion& region, const SpecificArea& site, const Metrics& m,
                      std::optional<double> area, F&& f) {
  const double clamp = std::max(0.0, m.final_force);  // a pulling force does not clamp
  f(Kind::kTransientForce, m.peak_force, region.ForceLimit(ContactType::kTransient));
  if (area)
    f(Kind::kTransientPressure, m.peak_force / *area,
      region.PressureLimit(ContactType::kTransient, site));
  f(Kind::kQsForce, clamp, region.ForceLimit(ContactType::kQuasiStatic));
  if (area)
    f(Kind::kQsPressure, clamp / *area, region.PressureLimit(ContactType::kQuasiStatic, site));
}

double Margin(double value, double limit) { return (limit - value) / limit * 100.0; }

SafetyCriterion MakeCriterion(std::string id, std::string quantity, std::string unit, double value,
                              double limit, bool informative, std::string source) {
  return SafetyCriterion{
      std::move(id),  std::move(quantity), std::move(unit),  value, limit, Margin(value, limit),
      value <= limit, informative,         std::move(source)};
}

void CheckArea(std::optional<double> area) {
  if (area && (!std::isfinite(*area) || *area <= 0))
    throw InputError(fmt::format("area: must be a finite number > 0 (got {})", *area));
  if (area && (*area < kMinContactArea || *area > kMaxContactArea))
    throw InputError(fmt::format("area: {:g} cm^2 is outside [{:g}, {:g}] cm^2", *area,
                                 kMinContactArea, kMaxContactArea));
}

}  // namespace

const BodyRegion& ResolveRegion(const IsoData& iso, const AssessOptions& o) {
  const BodyRegion& region = iso.Region(o.region);
  (void)region.Site(o.site);
  CheckArea(o.area);
  if (region.id != kModelRegion && !o.allow_other_region)
    throw InputError(fmt::format(
        "region: the impact models are of a lower arm ({}); a verdict for the {} ({}) from them "
        "needs allow_other_region (the models' tissue, inertia and effective mass stay the "
        "forearm's)",
        kModelRegion, region.name, region.id));
  // A simulated impact is transient contact.
  region.RequireTransientAllowed();
  return region;
}

Assessment JudgeRun(const ModelParams& params, const Scenario& sc, const SimResult& res,
                    const IsoData& iso, const AssessOptions& o) {
  const BodyRegion& region = ResolveRegion(iso, o);
  const SpecificArea& site = region.Site(o.site);
  Assessment a;
  a.model = params.kind();
  a.scenario = sc;
  a.metrics = res.metrics;
  a.status = res.status;
  a.message = res.message;
  a.standard = region.edition;
  a.also_in = iso.also_in;
  a.region = region.id;
  a.region_name = region.name;
  a.site = site.id;
  a.area = o.area;
  a.model_effective_mass = ModelEffectiveMass(params);
  a.iso_effective_mass = region.mass;
  if (region.id != kModelRegion)
    a.warnings.push_back(fmt::format(
        "the impact models are of a lower arm: this verdict for the {} uses the forearm's "
        "tissue, inertia and effective mass ({:.4g} kg against the region's {:.4g} kg)",
        region.name, a.model_effective_mass, region.mass));
  if (res.status != SimStatus::kOk) {
    a.verdict = Verdict::kInvalid;
    a.reasons.push_back(
        fmt::format("the simulation failed ({}): {}", SimStatusName(res.status), res.message));
    return a;
  }
  a.run = CheckRun(a.model, sc, res.metrics);
  for (const auto& w : a.run.domain) a.warnings.push_back("outside the validated domain: " + w);

  const std::string table = fmt::format("{}, Table A.2", region.edition);
  const std::string note = fmt::format("{}, Table A.2 (transient = {:g} x quasi-static)",
                                       region.edition, region.transient_factor);
  ForEachCriterion(region, site, res.metrics, o.area, [&](Kind k, double value, double limit) {
    switch (k) {
      case Kind::kTransientForce:
        a.criteria.push_back(
            MakeCriterion("transient_force", "transient force", "N", value, limit, false, note));
        break;
      case Kind::kTransientPressure:
        a.criteria.push_back(MakeCriterion("transient_pressure", "transient pressure", "N/cm^2",
                                           value, limit, false, note));
        break;
      case Kind::kQsForce:
        a.criteria.push_back(MakeCriterion("quasi_static_force", "quasi-static force", "N", value,
                                           limit, false, table));
        break;
      case Kind::kQsPressure:
        a.criteria.push_back(MakeCriterion("quasi_static_pressure", "quasi-static pressure",
                                           "N/cm^2", value, limit, false, table));
        break;
    }
  });
  bool all_pass = true;
  for (std::size_t i = 0; i < a.criteria.size(); ++i) {
    const SafetyCriterion& c = a.criteria[i];
    if (a.governing < 0 || c.margin < a.criteria[a.governing].margin)
      a.governing = static_cast<int>(i);
    if (!c.pass) {
      all_pass = false;
      a.reasons.push_back(fmt::format("{} {:.6g} {} exceeds the limit {:.6g} {} ({})", c.quantity,
                                      c.value, c.unit, c.limit, c.unit, c.source));
    }
  }
  if (!a.run.valid()) {
    a.verdict = Verdict::kInvalid;
    a.reasons = a.run.invalid;  // a cut-short or broken run gives no verdict at all
  } else {
    a.verdict = all_pass ? Verdict::kPass : Verdict::kFail;
  }
  return a;
}

Assessment Assess(const ModelParams& params, const Scenario& sc, const IsoData& iso,
                  const AssessOptions& o, SimData& ws) {
  (void)ResolveRegion(iso, o);  // bad input fails before simulating
  SimOptions opt;
  opt.sampling = Sampling::None();
  Assessment a = JudgeRun(params, sc, Simulate(params, sc, opt, ws), iso, o);
  if (!o.energy || a.status != SimStatus::kOk) return a;
  const EnergyResult e = EnergyTransferred(params, sc, opt, ws);
  if (e.status != SimStatus::kOk) {
    a.status = e.status;
    a.message = e.message;
    a.verdict = Verdict::kInvalid;
    a.reasons = {
        fmt::format("the energy simulation failed ({}): {}", SimStatusName(e.status), e.message)};
    return a;
  }
  a.energy = e.work;
  // ISO's energy limit is that of the governing transient limit (pressure x area when it
  // is the smaller force): E = F_lim^2 / (2k).
  const BodyRegion& region = iso.Region(o.region);
  const ForceLimit flim = TransientForceLimit(region, o.site, o.area);
  const std::string source =
      fmt::format("{}, Annex A: E = F^2/(2k), F the {}-governed transient limit, k of Table A.3",
                  region.edition, flim.governing);
  a.criteria.push_back(MakeCriterion("energy", "energy transferred", "J", e.work,
                                     flim.value * flim.value / (2 * region.stiffness), true,
                                     source));
  if (o.area)
    a.criteria.push_back(MakeCriterion("energy_density", "energy density", "J/cm^2",
                                       e.work / *o.area, kSoftTissueEnergyDensity, true,
                                       "soft-tissue threshold, B. Povše et al., IEEE BioRob 2010 "
                                       "(after DLR)"));
  for (const auto& c : a.criteria)
    if (c.informative && !c.pass)
      a.warnings.push_back(
          fmt::format("{} {:.4g} {} is above {:.4g} {} ({}): informative, not part "
                      "of the verdict",
                      c.quantity, c.value, c.unit, c.limit, c.unit, c.source));
  return a;
}

VerdictSummary JudgeSummary(ModelKind kind, const BodyRegion& region, const SpecificArea& site,
                            const Scenario& sc, const Metrics& m, std::optional<double> area) {
  VerdictSummary v{Verdict::kPass, 1e300};
  ForEachCriterion(region, site, m, area, [&](Kind, double value, double limit) {
    if (!(value <= limit)) v.verdict = Verdict::kFail;
    v.margin = std::min(v.margin, Margin(value, limit));
  });
  if (RunFlags(kind, sc, m) & kRunInvalidMask) v.verdict = Verdict::kInvalid;
  return v;
}

// ------------------------------------------------------------------------------ JSON

namespace {

using nlohmann::json;

// What an assessment and a limit both say: the verdict, its reasons and warnings, and
// what was judged (model, standard, body region and site, contact area, motion).
json JudgedJson(const Assessment& a, Verdict verdict) {
  return {{"verdict", std::string(VerdictName(verdict))},
          {"reasons", a.reasons},
          {"warnings", a.warnings},
          {"model", std::string(ModelName(a.model))},
          {"standard", a.standard},
          {"region", a.region},
          {"site", a.site},
          {"area", a.area},
          {"motion", std::string(MotionKindName(a.scenario.robot.kind))}};
}

json CriterionJson(const SafetyCriterion& c) {
  return {{"id", c.id},        {"quantity", c.quantity},
          {"unit", c.unit},    {"value", c.value},
          {"limit", c.limit},  {"margin", c.margin},
          {"pass", c.pass},    {"informative", c.informative},
          {"source", c.source}};
}

json ToJson(const Assessment& a) {
  json criteria = json::array();
  for (const auto& c : a.criteria) criteria.push_back(CriterionJson(c));
  const Metrics& m = a.metrics;
  const SafetyCriterion* gov = a.governing >= 0 ? &a.criteria[a.governing] : nullptr;
  const bool decel = a.scenario.robot.kind == MotionKind::kDecel;
  json energy = nullptr;
  if (a.energy)
    energy = {{"transferred", *a.energy},
              {"definition",
               "work of the contact force along the robot's motion, integral of F ds/dt dt"},
              {"density", a.area ? json(*a.energy / *a.area) : json(nullptr)}};
  json j = JudgedJson(a, a.verdict);
  j.update({{"pass", a.verdict == Verdict::kPass},
            {"also_in", a.also_in},
            {"region_name", a.region_name},
            // The stop depth and deceleration are the decel motion's inputs; another motion
            // does not use them, and their defaults would read as the motion judged.
            {"depth", decel ? json(a.scenario.robot.depth) : json(nullptr)},
            {"decel", decel ? json(a.scenario.robot.decel) : json(nullptr)},
            {"speed", a.scenario.robot.ContactSpeed()},
            {"stop_depth", m.stop_depth},
            {"contact", std::string(ContactName(a.scenario.contact))},
            {"t_end", a.scenario.t_end},
            {"status", std::string(SimStatusName(a.status))},
            {"t_imp", m.t_imp},
            {"peak_force", m.peak_force},
            {"t_peak_force", m.t_peak_force},
            {"peak_pressure", a.area ? json(m.peak_force / *a.area) : json(nullptr)},
            {"final_force", m.final_force},
            {"final_force_rate", m.final_force_rate},
            {"max_rotation", m.max_rotation},
            {"criteria", criteria},
            {"governing", gov ? json(gov->quantity) : json(nullptr)},
            {"margin", gov ? json(gov->margin) : json(nullptr)},
            {"run",
             {{"truncated", a.run.truncated()},
              {"geometry_valid", a.run.geometry_valid()},
              {"in_domain", a.run.in_domain()},
              {"invalid", a.run.invalid},
              {"domain", a.run.domain}}},
            {"effective_mass", {{"model", a.model_effective_mass}, {"iso", a.iso_effective_mass}}},
            {"energy", energy}});
  // A robot of finite mass (docs/model.md §11): the mass and what it did, as the metrics
  // JSON gives them, and its stop; a prescribed robot's output is unchanged.
  detail::RobotBodyKeys(a.scenario.robot, m, j);
  if (a.scenario.robot.finite_mass()) j["t_stop"] = m.t_stop ? json(*m.t_stop) : json(nullptr);
  return j;
}

}  // namespace

std::string AssessmentJson(const Assessment& a, int indent) { return ToJson(a).dump(indent); }

std::string LimitJson(const LimitResult& r, int indent) {
  const Assessment& a = r.at;
  const RobotMotion& m = a.scenario.robot;
  const bool by_depth = r.searched == LimitSearched::kDepth;
  json j = JudgedJson(a, r.verdict);
  j.update(
      {{"bound", r.bound},
       {"searched", std::string(LimitSearchedName(r.searched))},
       {"decel", by_depth ? json(m.decel) : json(nullptr)},
       {"max_depth", by_depth ? json(r.max_depth) : json(nullptr)},
       {"min_speed", by_depth ? json(nullptr) : json(r.min_speed)},
       {"max_speed", r.max_speed},
       {"extrapolated", r.extrapolated},
       {"scan_points", r.scan_points},
       {"scan_step", r.scan_step},
       {"depth", r.depth},
       {"speed", r.speed},
       {"force_limit", r.force_limit.value},
       {"force_limit_governing", r.force_limit.governing},
       {"transient_force_limit", r.force_limit.force},
       {"transient_pressure_force_limit", r.force_limit.pressure_force},
       {"peak_force", a.metrics.peak_force},
       {"peak_force_depth", by_depth ? m.depth : a.metrics.stop_depth},
       {"governing", a.governing >= 0 ? json(a.criteria[a.governing].quantity) : json(nullptr)},
       {"max_rotation", a.metrics.max_rotation},
       {"rel_tol", r.rel_tol},
       {"simulations", r.simulations},
       {"iso_speed_rigid_robot", r.iso_speed_rigid_robot},
       {"assessment", ToJson(a)},
       {"beyond", r.beyond ? ToJson(*r.beyond) : json(nullptr)}});
  if (m.kind == MotionKind::kReactive) {
    // The fixed inputs of the speed search (the reaction the limit holds for).
    const ReactiveParams& p = m.reactive;
    j["reactive"] = {
        {"detect_force", p.detect_force},
        {"latency", p.latency},
        {"brake", p.brake},
        {"after", std::string(AfterStopName(p.after))},
        {"retract_speed", p.after == AfterStop::kRetract ? json(p.retract_speed) : json(nullptr)},
        {"t_detect", a.metrics.t_detect},
        {"t_stop", a.metrics.t_stop}};
  }
  return j.dump(indent);
}

// The permissible speed's figures under their field names.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PermissibleSpeed, site, robot_effective_mass, reduced_mass,
                                   force_limit, pressure_limit, area, speed_force, speed_pressure,
                                   speed, governing, energy_force, energy_pressure, energy)

std::string PermissibleSpeedJson(const IsoData& iso, const BodyRegion& region, double robot_mass,
                                 double payload, const PermissibleSpeed& v, int indent) {
  json j = v;
  // The region's figures the speed rests on, and the data they come from.
  j.update({{"standard", region.edition},
            {"also_in", iso.also_in},
            {"tables", iso.tables},
            {"region", region.id},
            {"region_name", region.name},
            {"human_effective_mass", region.mass},
            {"stiffness", region.stiffness},
            {"contact", std::string(ContactTypeName(v.contact))},
            {"robot_mass", robot_mass},
            {"payload", payload}});
  return j.dump(indent);
}

std::string SpringModelJson(const SpringModel& f, int indent) {
  return json{{"robot_mass", f.permissible.robot_effective_mass},
              {"reduced_mass", f.permissible.reduced_mass},
              {"permissible_speed", f.permissible.speed},
              {"governing", f.permissible.governing},
              {"contact_speed", f.contact_speed},
              {"peak_force", f.peak_force}}
      .dump(indent);
}

}  // namespace hrimpact
