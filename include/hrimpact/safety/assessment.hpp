// Safety verdicts of a simulated impact against ISO/TS 15066 Annex A (docs/safety.md).
//
// One verdict function for every caller (the CLI's assess, limit and sweep, bindings):
//
//   hrimpact::IsoData iso = hrimpact::LoadIsoData(hrimpact::DefaultIsoDataPath());
//   hrimpact::AssessOptions o{.region = "lower-arm", .area = 0.2};
//   hrimpact::SimData ws;
//   hrimpact::Assessment a = hrimpact::Assess(params, scenario, iso, o, ws);
//   if (a.verdict == hrimpact::Verdict::kPass) ...;
//   std::string json = hrimpact::AssessmentJson(a);  // the `assess --json` object
//
// Bad input throws InputError naming the field ("region: ...", "area: ..."); a
// numerical failure of the simulation is a status in the result (verdict INVALID).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hrimpact/core/params.hpp"
#include "hrimpact/core/request.hpp"
#include "hrimpact/core/simulate.hpp"
#include "hrimpact/safety/iso.hpp"

namespace hrimpact {

// ------------------------------------------------------------------------ run checks
// Whether a simulated run can carry a verdict, and whether it lies in the models'
// validated domain (docs/model.md §9.4). All of it is decided here, from the scenario
// and the simulation's metrics, so that a new robot motion adapts only this place.

/// Validated domain of the models: the grid of the experiments (docs/model.md §5, §9.4).
struct ValidatedDomain {
  double depth_min = 0, depth_max = 0;  ///< stop depth [m]
  double decel_min = 0, decel_max = 0;  ///< deceleration [m/s^2]
  double speed_min = 0, speed_max = 0;  ///< contact speed [m/s]
  double rotation_max = 0;              ///< joint rotation reached in the experiments [rad]
};
ValidatedDomain DomainOf(ModelKind kind);

/// Largest joint rotation the models' geometry holds (|phi| <= pi/2) [rad].
inline constexpr double kMaxGeometricRotation = 1.5707963267948966;

/// Bit flags of RunFlags (allocation-free, per sweep row).
enum RunFlag : std::uint32_t {
  kRunRobotMoving = 1u << 0,       ///< the robot has not stopped by t_end (truncated)
  kRunForceRising = 1u << 1,       ///< F still rising at t_end (truncated)
  kRunBadGeometry = 1u << 2,       ///< a joint rotated past 90 deg
  kRunProfileMoving = 1u << 3,     ///< a profile ends while the robot moves (truncated)
  kRunDepthOutside = 1u << 8,      ///< stop depth outside the validated range
  kRunDecelOutside = 1u << 9,      ///< deceleration outside the validated range
  kRunSpeedOutside = 1u << 10,     ///< contact speed outside the validated range
  kRunRotationOutside = 1u << 11,  ///< joint rotation beyond the experiments' 45 deg
  kRunRobotBody = 1u << 12,        ///< a robot of finite mass: the paper's was prescribed
};
inline constexpr std::uint32_t kRunInvalidMask =
    kRunRobotMoving | kRunForceRising | kRunBadGeometry | kRunProfileMoving;
inline constexpr std::uint32_t kRunDomainMask = 0xff00u;
std::uint32_t RunFlags(ModelKind kind, const Scenario& scenario, const Metrics& metrics);

/// The run checks with their reasons.
struct RunChecks {
  std::uint32_t flags = 0;
  std::vector<std::string> invalid;  ///< why the run carries no verdict (empty: it does)
  std::vector<std::string> domain;   ///< validated-domain warnings (empty: inside)
  bool truncated() const {
    return (flags & (kRunRobotMoving | kRunForceRising | kRunProfileMoving)) != 0;
  }
  bool geometry_valid() const { return (flags & kRunBadGeometry) == 0; }
  bool valid() const { return (flags & kRunInvalidMask) == 0; }
  bool in_domain() const { return (flags & kRunDomainMask) == 0; }
};
RunChecks CheckRun(ModelKind kind, const Scenario& scenario, const Metrics& metrics);

// -------------------------------------------------------------------------- verdict

enum class Verdict { kPass, kFail, kInvalid };
/// "PASS", "FAIL", "INVALID".
std::string_view VerdictName(Verdict v);

/// One evaluated criterion: a simulated value against a limit.
struct SafetyCriterion {
  std::string id;            ///< "transient_force", "transient_pressure", "quasi_static_force",
                             ///< "quasi_static_pressure", "energy", "energy_density"
  std::string quantity;      ///< "transient force", ...
  std::string unit;          ///< "N", "N/cm^2", "J", "J/cm^2"
  double value = 0;          ///< simulated value
  double limit = 0;          ///< the limit
  double margin = 0;         ///< (limit - value) / limit x 100 [%]; < 0 exceeds
  bool pass = true;          ///< value <= limit
  bool informative = false;  ///< evaluated and shown, not part of the verdict
  std::string source;        ///< where the limit comes from ("ISO/TS 15066:2016, Table A.2")
};

/// The contact areas a request may give [cm^2] (a fingertip's 0.001 to a body's 1e4).
inline constexpr double kMinContactArea = 1e-3, kMaxContactArea = 1e4;

/// What to judge a simulation against.
struct AssessOptions {
  std::string region;          ///< body region id or Table A.2 name (field "region")
  std::string site;            ///< specific area; empty: the lowest pressure (field "site")
  std::optional<double> area;  ///< contact area [cm^2] (field "area"): adds the pressures
  /// The models are of a lower arm: another region is refused unless this is set, and
  /// then the assessment carries a warning saying so (field "allow_other_region").
  bool allow_other_region = false;
  bool energy = true;  ///< compute the (informative) energy criteria
};

/// The body region the impact models represent.
inline constexpr std::string_view kModelRegion = "lower-arm";

/// The verdict of one simulated impact.
struct Assessment {
  Verdict verdict = Verdict::kInvalid;
  std::vector<std::string> reasons;       ///< FAIL: the criteria exceeded; INVALID: why no verdict
  std::vector<SafetyCriterion> criteria;  ///< every criterion evaluated (informative ones flagged)
  int governing = -1;                 ///< index of the verdict criterion with the smallest margin
  std::vector<std::string> warnings;  ///< validated domain, another region, informative excesses
  RunChecks run;
  SimStatus status = SimStatus::kOk;  ///< the simulation's status (not kOk: INVALID)
  std::string message;                ///< its message
  // What was judged.
  ModelKind model = ModelKind::kPmla;
  Scenario scenario;
  Metrics metrics;
  std::string standard, also_in, region, region_name, site;
  std::optional<double> area;
  // Figures beside the verdict.
  double model_effective_mass = 0;  ///< ModelEffectiveMass [kg]
  double iso_effective_mass = 0;    ///< m_H [kg]
  std::optional<double> energy;     ///< energy transferred [J] (when computed)
};

/// Resolves and checks the options against the data (unknown region or site, area <= 0,
/// another region without allow_other_region, transient contact not permitted): throws
/// InputError naming the field. Returns the region.
const BodyRegion& ResolveRegion(const IsoData& iso, const AssessOptions& options);

/// The verdict from a simulation's metrics (no simulation, no energy): the run checks,
/// then the peak force (and F/A) against the transient limits, the force at t_end (the
/// robot stopped and pressing: clamping; a pulling force counts as 0) against the
/// quasi-static limits. PASS when the run is valid and every criterion passes.
Assessment JudgeRun(const ModelParams& params, const Scenario& scenario, const SimResult& result,
                    const IsoData& iso, const AssessOptions& options);

/// Simulates `scenario` and judges it (JudgeRun), adding the informative energy
/// criteria (energy transferred against the governing ISO energy limit, and its density
/// against the soft-tissue threshold) when options.energy.
Assessment Assess(const ModelParams& params, const Scenario& scenario, const IsoData& iso,
                  const AssessOptions& options, SimData& ws);

/// The `assess --json` object of an assessment (pretty-printed with `indent` >= 0).
std::string AssessmentJson(const Assessment& a, int indent = 2);

/// Allocation-free summary of the verdict for per-row use (a sweep's pass/fail column):
/// the verdict and the smallest margin [%] over the same criteria as JudgeRun. Resolve
/// the region (ResolveRegion) and the site once.
struct VerdictSummary {
  Verdict verdict = Verdict::kInvalid;
  double margin = 0;  ///< smallest margin [%] (meaningless when kInvalid)
};
VerdictSummary JudgeSummary(ModelKind kind, const BodyRegion& region, const SpecificArea& site,
                            const Scenario& scenario, const Metrics& metrics,
                            std::optional<double> area);

// ---------------------------------------------------------------------- limit search

/// What a limit search varies: the decel motion's stop depth (LimitDepth) or the
/// reactive motion's contact speed (LimitSpeed).
enum class LimitSearched { kDepth, kSpeed };
/// "depth" / "speed".
std::string_view LimitSearchedName(LimitSearched s);

/// Result of LimitDepth and LimitSpeed.
struct LimitResult {
  LimitSearched searched = LimitSearched::kDepth;
  /// LimitDepth: the largest stop depth h [m] such that every depth in (0, h] passes;
  /// LimitSpeed: the depth reached (stop_depth) at `speed`. nullopt: none passes.
  std::optional<double> depth;
  /// LimitDepth: sqrt(2 a depth) [m/s]; LimitSpeed: the largest contact speed v such that
  /// every speed in [min_speed, v] passes [m/s]. nullopt: none passes.
  std::optional<double> speed;
  /// What lies beyond the limit: "fail" (a FAIL a hair beyond), "invalid" (no verdict
  /// beyond: truncated window or the geometry left), "range" (the whole search range
  /// passes: the limit is its upper end), "none" (its lower end does not pass).
  std::string bound;
  Assessment at;                     ///< the assessment at the limit (at the lower end for "none")
  std::optional<Assessment> beyond;  ///< the assessment just beyond the limit
  Verdict verdict = Verdict::kInvalid;  ///< the verdict of `at`
  double max_depth = 0;                 ///< LimitDepth: upper end of the search [m]
  double min_speed = 0;                 ///< LimitSpeed: lower end of the search [m/s]
  double max_speed = 0;                 ///< upper end as a contact speed [m/s]
  /// The search range reaches beyond the models' validated domain (DomainOf): an answer
  /// there is an extrapolation.
  bool extrapolated = false;
  int scan_points = 0;                ///< intervals of the scan
  double scan_step = 0;               ///< its resolution [m or m/s]
  double rel_tol = 0;                 ///< relative tolerance of the pass->fail edge
  ForceLimit force_limit;             ///< the transient force limit F_lim (for reference)
  double iso_speed_rigid_robot = 0;   ///< ISO's v = F_lim / sqrt(m_H k) for mu = m_H [m/s]
  int simulations = 0;                ///< simulations run
  SimStatus status = SimStatus::kOk;  ///< a failed simulation stops the search
  std::string message;
};

/// Options of LimitDepth and LimitSpeed.
struct LimitOptions {
  /// LimitDepth: upper end of the search [m] (field "max_depth"); 0: the validated
  /// domain's largest stop depth (DomainOf).
  double max_depth = 0;
  /// LimitSpeed: the search range [m/s] (fields "min_speed", "max_speed"); 0: the
  /// validated domain's contact speeds.
  double min_speed = 0, max_speed = 0;
  double rel_tol = 1e-3;  ///< width of the pass->fail edge relative to the limit
  int scan_points = 200;  ///< intervals of the scan over the search range
  /// true: each candidate gets the window SettledEndTime(its motion); false: the
  /// scenario's t_end for every candidate.
  bool settled_window = false;
};

/// The largest stop depth h in (0, max_depth] such that every depth in (0, h] has the
/// full verdict (JudgeRun: every criterion, transient and quasi-static, and the run
/// checks) PASS, for the scenario's deceleration, contact law and t_end (its depth is
/// ignored). Scans scan_points + 1 depths upward for the first that does not pass, then
/// narrows that pass->fail edge by regula falsi on the smallest margin (bisection where
/// an end has no verdict) until its width is <= rel_tol x depth. A fail island narrower
/// than the scan's step may be missed: the result states the step.
LimitResult LimitDepth(const ModelParams& params, const Scenario& scenario, const IsoData& iso,
                       const AssessOptions& options, const LimitOptions& limit,
                       const SimOptions& sim, SimData& ws);

/// The largest contact speed v in [min_speed, max_speed] of the scenario's reactive
/// motion such that every speed in [min_speed, v] passes, for its detection threshold,
/// latency, braking and after-stop behaviour (its speed is ignored). Same search as
/// LimitDepth (a reactive verdict need not be monotone in speed: slower, the robot may
/// detect late or never); with settled_window each candidate speed gets
/// SettledEndTime(its motion). Throws InputError ("motion: ...") unless reactive.
LimitResult LimitSpeed(const ModelParams& params, const Scenario& scenario, const IsoData& iso,
                       const AssessOptions& options, const LimitOptions& limit,
                       const SimOptions& sim, SimData& ws);

/// The `limit --json` object.
std::string LimitJson(const LimitResult& r, int indent = 2);

/// The `iso speed --json` object: the permissible speed `v` (IsoSpeed) of a robot of
/// `robot_mass` [kg] with `payload` [kg] against `region` of `iso`.
std::string PermissibleSpeedJson(const IsoData& iso, const BodyRegion& region, double robot_mass,
                                 double payload, const PermissibleSpeed& v, int indent = 2);

/// The object "iso_spring_model" that `assess --json` and `limit --json` (and Python's
/// assess/limit) add for a robot with finite mass: robot_mass (m_R), reduced_mass,
/// permissible_speed, governing, contact_speed, peak_force.
std::string SpringModelJson(const SpringModel& f, int indent = -1);

}  // namespace hrimpact
