// The verdict function, the run checks and the limit search
// (include/hrimpact/safety/assessment.hpp).
#include "hrimpact/safety/assessment.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "hrimpact/core/error.hpp"
#include "hrimpact/core/metrics_json.hpp"
#include "param_name.hpp"

namespace hrimpact {
namespace {

const IsoData& Bundled() {
  static const IsoData d = LoadIsoData(std::string(HRIMPACT_DATA_DIR) + "/iso15066.toml");
  return d;
}

// A scenario and metrics of a valid, settled run (the robot stopped, F constant).
Scenario Settled(double depth = 0.02, double decel = 3.0) {
  Scenario sc;
  sc.robot = {.depth = depth, .decel = decel};
  sc.t_end = SettledEndTime(sc.robot);
  return sc;
}

SimResult Result(double peak, double final_force, double t_imp = 0.1) {
  SimResult r;
  r.metrics.peak_force = peak;
  r.metrics.final_force = final_force;
  r.metrics.t_imp = t_imp;
  r.metrics.max_rotation = 0.1;
  return r;
}

std::string Reasons(const Assessment& a) {
  std::string s;
  for (const auto& r : a.reasons) s += r + "; ";
  return s;
}

TEST(AssessJudge, MarginsVerdictAndSources) {
  const ModelParams p(ModelKind::kPmla);
  AssessOptions o{.region = "lower-arm"};
  Assessment a = JudgeRun(p, Settled(), Result(400, 40), Bundled(), o);
  ASSERT_EQ(a.criteria.size(), 2u);
  EXPECT_EQ(a.verdict, Verdict::kFail);
  EXPECT_NEAR(a.criteria[0].margin, -25.0, 1e-12);  // (320 - 400) / 320
  EXPECT_NEAR(a.criteria[1].margin, 75.0, 1e-12);   // (160 - 40) / 160
  EXPECT_EQ(a.governing, 0);
  EXPECT_NE(a.criteria[0].source.find("ISO/TS 15066:2016, Table A.2"), std::string::npos);
  ASSERT_EQ(a.reasons.size(), 1u);
  EXPECT_NE(a.reasons[0].find("transient force 400 N exceeds the limit 320 N"), std::string::npos);
  o.area = 0.25;
  a = JudgeRun(p, Settled(), Result(160, 40), Bundled(), o);  // 640 N/cm^2 > 360
  ASSERT_EQ(a.criteria.size(), 4u);
  EXPECT_EQ(a.criteria[1].id, "transient_pressure");
  EXPECT_FALSE(a.criteria[1].pass);
  EXPECT_NEAR(a.criteria[3].value, 160, 1e-12);  // clamping pressure 40 / 0.25
  EXPECT_EQ(a.verdict, Verdict::kFail);
  o.area = 1.0;
  a = JudgeRun(p, Settled(), Result(100, -3), Bundled(), o);  // pulling: no clamping
  EXPECT_EQ(a.verdict, Verdict::kPass);
  EXPECT_EQ(a.criteria[2].value, 0);
  EXPECT_TRUE(a.reasons.empty());
}

TEST(AssessJudge, SummaryMatchesTheFullVerdict) {
  const ModelParams p(ModelKind::kHuman);
  const IsoData& iso = Bundled();
  const BodyRegion& la = iso.Region("lower-arm");
  for (double peak : {50.0, 250.0, 330.0})
    for (double fin : {-2.0, 10.0, 161.0})
      for (double t_imp : {0.1, 5.0})
        for (std::optional<double> area : {std::optional<double>{}, std::optional<double>(0.5)}) {
          const Scenario sc = Settled();
          const SimResult r = Result(peak, fin, t_imp);
          const Assessment a = JudgeRun(p, sc, r, iso, {.region = "lower-arm", .area = area});
          const VerdictSummary s =
              JudgeSummary(ModelKind::kHuman, la, la.Site(""), sc, r.metrics, area);
          EXPECT_EQ(s.verdict, a.verdict);
          EXPECT_DOUBLE_EQ(s.margin, a.criteria[a.governing].margin);
        }
}

TEST(AssessRun, TruncatedWindowsGiveNoVerdict) {
  const ModelParams p(ModelKind::kPmla);
  SimData ws;
  Scenario sc = Settled();
  sc.t_end = 0.01;  // the robot stops at 115 ms
  const Assessment a = Assess(p, sc, Bundled(), {.region = "lower-arm"}, ws);
  EXPECT_EQ(a.verdict, Verdict::kInvalid);
  EXPECT_TRUE(a.run.truncated());
  EXPECT_NE(Reasons(a).find("the robot is still moving at the window's end"), std::string::npos)
      << Reasons(a);
  // The robot has stopped but F still rises (slow deceleration, window just past the stop).
  Metrics m;
  m.t_imp = 0.1;
  m.final_force = 10;
  m.peak_force = 10;
  m.final_force_rate = 50;
  sc.t_end = 0.2;
  RunChecks c = CheckRun(ModelKind::kPmla, sc, m);
  EXPECT_TRUE(c.truncated());
  EXPECT_FALSE(c.valid());
  EXPECT_NE(c.invalid[0].find("still rising"), std::string::npos);
  m.final_force_rate = -50;  // falling: the clamping force at t_end is an upper bound
  EXPECT_TRUE(CheckRun(ModelKind::kPmla, sc, m).valid());
  // A real run in a window past the stop and the settling: valid and settled.
  const SimResult& r = Simulate(p, Settled(), {}, ws);
  EXPECT_TRUE(CheckRun(ModelKind::kPmla, Settled(), r.metrics).valid());
  EXPECT_EQ(r.metrics.final_force_rate, 0);  // the elbow sticks: F is constant
}

TEST(AssessRun, SettledWindowCoversTheMotion) {
  RobotMotion slow{.depth = 0.02, .decel = 0.01};  // stops at 2 s
  EXPECT_NEAR(SettledEndTime(slow), 2.0 + kSettlingTime, 1e-12);
  EXPECT_NEAR(SettledEndTime({.depth = 0.02, .decel = 3}), std::sqrt(2 * 0.02 / 3) + 0.5, 1e-12);
  const ModelParams p(ModelKind::kHuman);
  SimData ws;
  Scenario sc;
  sc.robot = slow;
  sc.t_end = SettledEndTime(slow);
  const Assessment a = Assess(p, sc, Bundled(), {.region = "lower-arm"}, ws);
  EXPECT_FALSE(a.run.truncated()) << Reasons(a);
}

TEST(AssessRun, JointPastNinetyDegreesIsInvalid) {
  const ModelParams p(ModelKind::kPmla);
  SimData ws;
  Scenario sc;
  sc.robot.decel = 5;
  sc.robot.depth = 1.5 * 1.5 / (2 * 5);  // 1.5 m/s
  sc.t_end = SettledEndTime(sc.robot);
  const Assessment a = Assess(p, sc, Bundled(), {.region = "lower-arm"}, ws);
  ASSERT_EQ(a.status, SimStatus::kOk) << a.message;
  EXPECT_GT(a.metrics.max_rotation, std::numbers::pi / 2);
  EXPECT_EQ(a.verdict, Verdict::kInvalid);
  EXPECT_FALSE(a.run.geometry_valid());
  EXPECT_NE(Reasons(a).find("exceeds 90 deg"), std::string::npos) << Reasons(a);
}

TEST(AssessRun, DomainHasLowerAndUpperEdges) {
  Metrics m;
  m.max_rotation = 0.1;
  auto domain = [&](ModelKind k, double h, double a) {
    Scenario sc;
    sc.robot = {.depth = h, .decel = a};
    return CheckRun(k, sc, m).domain;
  };
  EXPECT_TRUE(domain(ModelKind::kPmla, 0.005, 1).empty());  // the grid's corners
  EXPECT_TRUE(domain(ModelKind::kPmla, 0.030, 5).empty());
  EXPECT_TRUE(domain(ModelKind::kHuman, 0.010, 1).empty());
  auto w = domain(ModelKind::kPmla, 0.001, 3);
  ASSERT_EQ(w.size(), 2u);  // depth and contact speed 0.077 m/s
  EXPECT_NE(w[0].find("stop depth 1 mm is below the validated 5 mm"), std::string::npos) << w[0];
  EXPECT_NE(w[1].find("below the validated 0.1 m/s"), std::string::npos) << w[1];
  w = domain(ModelKind::kHuman, 0.008, 2);  // inside for the PMLA, not for the human arm
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("below the validated 10 mm"), std::string::npos);
  EXPECT_TRUE(domain(ModelKind::kPmla, 0.008, 2).empty());
  w = domain(ModelKind::kPmla, 0.02, 0.2);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[0].find("deceleration 0.2 m/s^2 is below the validated 1 m/s^2"), std::string::npos);
  w = domain(ModelKind::kPmla, 0.031, 5.5);
  EXPECT_EQ(w.size(), 3u);  // depth, decel and speed above
  m.max_rotation = 0.8;     // > 45 deg: beyond the experiments, not yet invalid
  w = domain(ModelKind::kPmla, 0.02, 3);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("45 deg"), std::string::npos);
}

// The metrics JSON's warnings take the validated domain from CheckRun for every motion
// (one source, the assessment's words), the motion's own findings after them.
TEST(AssessRun, ResultWarningsTakeTheDomainFromCheckRunForEveryMotion) {
  std::vector<Scenario> cases;
  Scenario fast;  // reactive at 0.7 m/s, braking at 0.5 m/s^2: speed, depth, braking outside
  fast.robot =
      RobotMotion::Reactive({.speed = 0.7, .detect_force = 40, .latency = 0.02, .brake = 0.5});
  fast.t_end = SettledEndTime(fast.robot);
  cases.push_back(fast);
  Scenario slow = fast;  // never detected: the motion's own warning follows the domain's
  slow.robot.reactive = {.speed = 0.05, .detect_force = 1e4, .brake = 3.0};
  slow.t_end = 0.3;
  cases.push_back(slow);
  Scenario prof;  // a profile reaching 40 mm at 0.6 m/s
  prof.robot = RobotMotion::Profile(MakeProfileKnots({0, 0.1, 0.2}, {0, 0.04, 0.04}, {0.6, 0, 0}));
  prof.t_end = 0.5;
  cases.push_back(prof);
  for (const Scenario& sc : cases) {
    SimData ws;
    SimOptions opt;
    opt.sampling = Sampling::None();
    const SimResult& r = Simulate(ModelParams(ModelKind::kPmla), sc, opt, ws);
    ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
    const std::vector<std::string> domain = CheckRun(ModelKind::kPmla, sc, r.metrics).domain;
    const std::vector<std::string> w = ResultWarnings(ModelKind::kPmla, sc, r);
    ASSERT_FALSE(domain.empty()) << MotionKindName(sc.robot.kind);
    ASSERT_GE(w.size(), domain.size());
    EXPECT_EQ(std::vector<std::string>(w.begin(), w.begin() + domain.size()), domain);
    for (std::size_t i = domain.size(); i < w.size(); ++i)
      EXPECT_EQ(w[i].find("validated"), std::string::npos) << w[i];
  }
}

TEST(AssessEnergy, GoverningIsoLimitAndInformative) {
  const ModelParams p(ModelKind::kHuman);
  SimData ws;
  // 0.2 cm^2: pressure governs, F_lim = 360 x 0.2 = 72 N, E = 72^2 / (2 x 40000) = 0.0648 J.
  const Assessment a =
      Assess(p, Settled(0.015), Bundled(), {.region = "lower-arm", .area = 0.2}, ws);
  const SafetyCriterion* e = nullptr;
  const SafetyCriterion* d = nullptr;
  for (const auto& c : a.criteria) {
    if (c.id == "energy") e = &c;
    if (c.id == "energy_density") d = &c;
  }
  ASSERT_TRUE(e && d);
  EXPECT_NEAR(e->limit, 72.0 * 72.0 / 80000.0, 1e-12);
  EXPECT_TRUE(e->informative);
  EXPECT_TRUE(d->informative);
  EXPECT_NEAR(d->limit, 2.52, 0);
  // An informative excess is never silent beside the verdict.
  for (const SafetyCriterion* c : {e, d})
    if (!c->pass) {
      bool said = false;
      for (const auto& w : a.warnings) said = said || w.find(c->quantity) != std::string::npos;
      EXPECT_TRUE(said) << c->quantity;
    }
  // The informative criteria never decide the verdict: the same run without them.
  const Assessment b = Assess(p, Settled(0.015), Bundled(),
                              {.region = "lower-arm", .area = 0.2, .energy = false}, ws);
  EXPECT_EQ(a.verdict, b.verdict);
}

TEST(AssessRegion, OtherRegionsNeedTheOptionAndSaySo) {
  const ModelParams p(ModelKind::kHuman);
  SimData ws;
  try {
    Assess(p, Settled(), Bundled(), {.region = "hand"}, ws);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("region: the impact models are of a lower arm"), std::string::npos) << m;
    EXPECT_NE(m.find("allow_other_region"), std::string::npos) << m;
  }
  const Assessment a =
      Assess(p, Settled(), Bundled(), {.region = "hand", .allow_other_region = true}, ws);
  ASSERT_FALSE(a.warnings.empty());
  EXPECT_NE(a.warnings[0].find("lower arm"), std::string::npos);
  EXPECT_NE(a.warnings[0].find("0.6 kg"), std::string::npos) << a.warnings[0];
  // Transient contact with the skull or the face is refused, whatever the option.
  for (const char* r : {"skull-forehead", "face"})
    EXPECT_THROW(Assess(p, Settled(), Bundled(), {.region = r, .allow_other_region = true}, ws),
                 InputError);
  EXPECT_THROW(Assess(p, Settled(), Bundled(), {.region = "lower-arm", .area = -1}, ws),
               InputError);
}

TEST(AssessJson, KeysOfTheContract) {
  const ModelParams p(ModelKind::kPmla);
  SimData ws;
  const Assessment a = Assess(p, Settled(), Bundled(), {.region = "lower-arm", .area = 1}, ws);
  const auto j = nlohmann::json::parse(AssessmentJson(a));
  EXPECT_EQ(j["verdict"], "PASS");
  EXPECT_TRUE(j["reasons"].is_array());
  EXPECT_EQ(j["criteria"].size(), a.criteria.size());
  EXPECT_EQ(j["criteria"][0]["id"], "transient_force");
  EXPECT_EQ(j["criteria"].back()["informative"], true);
  EXPECT_EQ(j["standard"], "ISO/TS 15066:2016");
  EXPECT_EQ(j["run"]["in_domain"], true);
  EXPECT_EQ(j["run"]["truncated"], false);
}

// A reactive motion's assessment names its motion and the depth it reached; the decel
// motion's stop depth and deceleration, which it does not use, are null.
TEST(AssessJson, ReactiveMotionIsNamedAndHasNoDecelInputs) {
  const ModelParams p(ModelKind::kPmla);
  SimData ws;
  Scenario sc = Settled();
  sc.robot =
      RobotMotion::Reactive({.speed = 0.25, .detect_force = 25, .latency = 0.01, .brake = 3});
  sc.contact = Contact::kUnilateral;
  sc.t_end = SettledEndTime(sc.robot);
  const Assessment a = Assess(p, sc, Bundled(), {.region = "lower-arm"}, ws);
  const auto j = nlohmann::json::parse(AssessmentJson(a));
  EXPECT_EQ(j["motion"], "reactive");
  EXPECT_TRUE(j["depth"].is_null());
  EXPECT_TRUE(j["decel"].is_null());
  EXPECT_GT(j["stop_depth"].get<double>(), 0);
  EXPECT_EQ(j["stop_depth"].get<double>(), a.metrics.stop_depth);
  const auto d = nlohmann::json::parse(
      AssessmentJson(Assess(p, Settled(), Bundled(), {.region = "lower-arm"}, ws)));
  EXPECT_EQ(d["motion"], "decel");
  EXPECT_EQ(d["depth"].get<double>(), Settled().robot.depth);
}

// ---------------------------------------------------------------------- limit search

struct LimitCase {
  ModelKind kind;
  double decel;
  std::optional<double> area;
  const char* governs;  // the criterion expected to govern at the limit
  double kcoul = 0;     // > 0: the PMLA elbow's Coulomb friction (1e7: it never slips)
};
// The test's name (tests/support/param_name.hpp):
// the model and the criterion expected to govern.
void PrintTo(const LimitCase& c, std::ostream* os) {
  *os << ModelName(c.kind) << '_';
  for (const char* p = c.governs; *p; ++p)
    *os << (std::isalnum(static_cast<unsigned char>(*p)) ? *p : '_');
}

class AssessLimit : public ::testing::TestWithParam<LimitCase> {};

// At the reported limit the full verdict is PASS; a hair (0.2 %) beyond it is FAIL.
TEST_P(AssessLimit, PassAtTheLimitFailAHairBeyond) {
  const LimitCase c = GetParam();
  ModelParams p(c.kind);
  if (c.kcoul > 0) p.Set("Kcoul", c.kcoul);
  const AssessOptions o{.region = "lower-arm", .area = c.area};
  Scenario sc;
  sc.robot.decel = c.decel;
  SimData ws;
  const LimitResult r =
      LimitDepth(p, sc, Bundled(), o, {.max_depth = 0.05, .settled_window = true}, {}, ws);
  ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
  ASSERT_TRUE(r.depth.has_value()) << r.bound;
  EXPECT_EQ(r.bound, "fail");
  EXPECT_EQ(r.verdict, Verdict::kPass);
  EXPECT_EQ(r.at.criteria[r.at.governing].quantity, c.governs);
  for (double f : {1.0, 1.002}) {
    sc.robot.depth = *r.depth * f;
    sc.t_end = SettledEndTime(sc.robot);
    const Assessment a = Assess(p, sc, Bundled(), o, ws);
    EXPECT_EQ(a.verdict, f == 1.0 ? Verdict::kPass : Verdict::kFail)
        << "depth " << sc.robot.depth << ": " << Reasons(a);
  }
  EXPECT_LE(r.simulations, r.scan_points + 1 + 40);  // the scan, then the edge
  if (c.kcoul > 0) {  // a stuck arm: the tissue takes the whole depth, F(t_end) = Kr h
    const double kr = p.pmla().Kr;
    EXPECT_NEAR(*r.depth, 160.0 / kr, 1e-3 * 160.0 / kr);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, AssessLimit,
    ::testing::Values(
        // Quasi-static pressure governs: the elbow sticks and keeps pressing.
        LimitCase{ModelKind::kPmla, 3.0, 0.03, "quasi-static pressure"},
        // Transient pressure governs (the arm gives way, no clamping).
        LimitCase{ModelKind::kHuman, 5.0, 0.2, "transient pressure"},
        // Force governs (no area): an elbow that never slips clamps with F = Kr h.
        LimitCase{ModelKind::kPmla, 3.0, std::nullopt, "quasi-static force", 1e7}),
    hrimpact::testing::PrintedName());

TEST(AssessLimitRange, TruncatedWindowNeverGivesALimit) {
  const ModelParams p(ModelKind::kPmla);
  Scenario sc;
  sc.robot.decel = 3;
  sc.t_end = 0.01;
  SimData ws;
  const LimitResult r = LimitDepth(p, sc, Bundled(), {.region = "lower-arm"}, {}, {}, ws);
  ASSERT_EQ(r.status, SimStatus::kOk);
  EXPECT_NE(r.bound, "range");  // not "the limit is not reached"
  if (r.depth) {
    EXPECT_EQ(r.bound, "invalid");
    EXPECT_FALSE(r.at.run.truncated());
  } else {
    EXPECT_EQ(r.verdict, Verdict::kInvalid);
  }
}

// The lower-arm limit of `kind` at deceleration `decel` over depths up to `max_depth`
// (settled window).
LimitResult LowerArmLimit(ModelKind kind, double decel, double max_depth) {
  Scenario sc;
  sc.robot.decel = decel;
  SimData ws;
  return LimitDepth(ModelParams(kind), sc, Bundled(), {.region = "lower-arm"},
                    {.max_depth = max_depth, .settled_window = true}, {}, ws);
}

TEST(AssessLimitRange, GeometryBoundIsNotAFailLimit) {
  const LimitResult r = LowerArmLimit(ModelKind::kPmla, 5, 0.3);
  ASSERT_EQ(r.status, SimStatus::kOk);
  ASSERT_TRUE(r.depth.has_value());
  ASSERT_TRUE(r.beyond.has_value());
  EXPECT_LE(r.at.metrics.max_rotation, std::numbers::pi / 2);
  if (r.bound == "invalid")
    EXPECT_FALSE(r.beyond->run.geometry_valid());
  else
    EXPECT_EQ(r.beyond->verdict, Verdict::kFail);
}

// A range that passes whole: the limit is its upper end (every depth up to it passes).
TEST(AssessLimitRange, WholeRangePassingGivesItsUpperEnd) {
  const LimitResult r = LowerArmLimit(ModelKind::kHuman, 3, 0.02);
  EXPECT_EQ(r.bound, "range");
  ASSERT_TRUE(r.depth.has_value());
  EXPECT_EQ(*r.depth, 0.02);
  EXPECT_EQ(r.verdict, Verdict::kPass);
  EXPECT_EQ(LowerArmLimit(ModelKind::kHuman, 3, 0).max_depth, 0.030);  // 0: the domain's
  EXPECT_THROW(LowerArmLimit(ModelKind::kHuman, 3, -1), InputError);
  EXPECT_THROW(LowerArmLimit(ModelKind::kHuman, 3, 2.0), InputError);
}

}  // namespace
}  // namespace hrimpact
