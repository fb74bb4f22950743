// The limit search (src/safety/limit_search.cpp), for the speed of the reactive motion
// (LimitSpeed, include/hrimpact/safety/assessment.hpp): the largest contact speed V such
// that every speed of the search range up to V has the full verdict PASS.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "hrimpact/core/error.hpp"
#include "hrimpact/safety/assessment.hpp"
#include "param_name.hpp"

namespace hrimpact {
namespace {

const IsoData& Bundled() {
  static const IsoData d = LoadIsoData(std::string(HRIMPACT_DATA_DIR) + "/iso15066.toml");
  return d;
}

ReactiveParams Reaction(double detect_force, double latency, double brake = 3.0) {
  ReactiveParams r;
  r.detect_force = detect_force;
  r.latency = latency;
  r.brake = brake;
  return r;
}

LimitResult Search(ModelKind kind, const ReactiveParams& r, std::optional<double> area,
                   double max_speed = 0, double min_speed = 0) {
  Scenario sc;
  sc.robot = RobotMotion::Reactive(r);
  LimitOptions lim;
  lim.max_speed = max_speed;
  lim.min_speed = min_speed;
  lim.settled_window = true;
  SimData ws;
  AssessOptions o;
  o.region = "lower-arm";
  o.area = area;
  return LimitSpeed(ModelParams(kind), sc, Bundled(), o, lim, {}, ws);
}

Assessment AssessAt(ModelKind kind, ReactiveParams r, double speed, std::optional<double> area) {
  r.speed = speed;
  Scenario sc;
  sc.robot = RobotMotion::Reactive(r);
  sc.t_end = SettledEndTime(sc.robot);
  SimData ws;
  AssessOptions o;
  o.region = "lower-arm";
  o.area = area;
  return Assess(ModelParams(kind), sc, Bundled(), o, ws);
}

struct SpeedCase {
  ModelKind kind;
  double detect_force, latency;
  std::optional<double> area;
};

// The test's name (tests/support/param_name.hpp).
void PrintTo(const SpeedCase& c, std::ostream* os) {
  *os << ModelName(c.kind) << "_Fdet" << c.detect_force << "N_latency"
      << std::lround(c.latency * 1e3) << "ms";
}

class LimitSpeedCases : public ::testing::TestWithParam<SpeedCase> {};

// Every speed from the range's lower end up to the reported one passes (checked off the
// scan's grid), and a hair (0.2 %) faster the verdict is not PASS.
TEST_P(LimitSpeedCases, EverySlowerSpeedPassesAndAHairBeyondDoesNot) {
  const SpeedCase c = GetParam();
  const ReactiveParams r = Reaction(c.detect_force, c.latency, 5.0);
  const LimitResult lr = Search(c.kind, r, c.area);
  ASSERT_EQ(lr.status, SimStatus::kOk) << lr.message;
  ASSERT_TRUE(lr.speed.has_value()) << lr.bound;
  EXPECT_EQ(lr.searched, LimitSearched::kSpeed);
  EXPECT_EQ(lr.bound, "fail");
  EXPECT_EQ(lr.verdict, Verdict::kPass);
  const ValidatedDomain d = DomainOf(c.kind);
  EXPECT_EQ(lr.min_speed, d.speed_min);  // the default range: the validated domain
  EXPECT_EQ(lr.max_speed, d.speed_max);
  EXPECT_FALSE(lr.extrapolated);
  EXPECT_EQ(lr.at.scenario.robot.reactive.speed, *lr.speed);
  EXPECT_EQ(*lr.depth, lr.at.metrics.stop_depth);  // the depth the limit speed reaches
  for (int i = 0; i <= 23; ++i) {                  // 23 intervals: off the scan's 200-step grid
    const double v = lr.min_speed + (*lr.speed - lr.min_speed) * i / 23;
    EXPECT_EQ(AssessAt(c.kind, r, v, c.area).verdict, Verdict::kPass) << v;
  }
  const Assessment beyond = AssessAt(c.kind, r, *lr.speed * 1.002, c.area);
  EXPECT_NE(beyond.verdict, Verdict::kPass) << (beyond.reasons.empty() ? "" : beyond.reasons[0]);
  EXPECT_LE(lr.simulations, lr.scan_points + 1 + 40);
}

INSTANTIATE_TEST_SUITE_P(Cases, LimitSpeedCases,
                         ::testing::Values(SpeedCase{ModelKind::kPmla, 20, 0.01, 0.1},
                                           SpeedCase{ModelKind::kHuman, 50, 0.01, 0.2}),
                         hrimpact::testing::PrintedName());

// A later detection (a higher threshold or a longer latency) never allows a faster robot.
TEST(LimitSpeedMonotone, DetectionThresholdAndLatency) {
  double last = 1e9;
  for (double f : {20.0, 35.0, 50.0}) {
    const LimitResult lr = Search(ModelKind::kHuman, Reaction(f, 0.01, 5.0), 0.2);
    ASSERT_TRUE(lr.speed.has_value()) << "F_det " << f << ": " << lr.bound;
    EXPECT_LE(*lr.speed, last * (1 + 2e-3)) << "F_det " << f;
    last = *lr.speed;
  }
  const LimitResult first = Search(ModelKind::kHuman, Reaction(50, 0.0, 5.0), 0.2);
  last = 1e9;
  for (double lat : {0.0, 0.01, 0.03}) {
    const LimitResult lr = Search(ModelKind::kHuman, Reaction(50, lat, 5.0), 0.2);
    ASSERT_TRUE(lr.speed.has_value()) << "latency " << lat << ": " << lr.bound;
    EXPECT_LE(*lr.speed, last * (1 + 2e-3)) << "latency " << lat;
    last = *lr.speed;
  }
  EXPECT_LT(last, *first.speed);  // 30 ms of latency costs speed
}

// The PMLA swings away from a 50 N threshold at slow speeds: the robot is never detected
// there and presses on (INVALID), so no speed can be signed off, even where faster ones
// pass. The old answer ("every speed up to 1 m/s passes") came from judging the top end.
TEST(LimitSpeedRun, NoSpeedPassesWhenSlowerOnesAreNeverDetected) {
  const ReactiveParams r = Reaction(50, 0.01, 5.0);
  const LimitResult lr = Search(ModelKind::kPmla, r, std::nullopt);
  ASSERT_EQ(lr.status, SimStatus::kOk) << lr.message;
  EXPECT_EQ(lr.bound, "none");
  EXPECT_NE(lr.verdict, Verdict::kPass);
  EXPECT_FALSE(lr.speed.has_value());
  EXPECT_EQ(AssessAt(ModelKind::kPmla, r, 0.3, std::nullopt).verdict, Verdict::kInvalid);
}

// A range beyond the validated domain is searched when asked, and the result says so.
TEST(LimitSpeedRange, ExtendedRangeIsAnExtrapolation) {
  const LimitResult lr = Search(ModelKind::kHuman, Reaction(50, 0.01, 5.0), 0.2, 1.0, 0.05);
  EXPECT_TRUE(lr.extrapolated);
  EXPECT_EQ(lr.min_speed, 0.05);
  EXPECT_EQ(lr.max_speed, 1.0);
  EXPECT_NEAR(lr.scan_step, 0.95 / lr.scan_points, 1e-15);
}

// A reactive robot that never detects the contact moves on: no verdict, however slowly it
// presses (its force may rise too slowly to count as rising).
TEST(LimitSpeedRun, UndetectedRobotIsNeverJudged) {
  for (double v : {1e-6, 0.02}) {
    const Assessment a = AssessAt(ModelKind::kPmla, Reaction(50, 0.01), v, std::nullopt);
    EXPECT_FALSE(a.metrics.t_detect.has_value()) << v;
    EXPECT_EQ(a.verdict, Verdict::kInvalid) << v;
    EXPECT_TRUE(a.run.flags & kRunRobotMoving) << v;
    ASSERT_FALSE(a.reasons.empty()) << v;
    EXPECT_NE(a.reasons.front().find("not detected"), std::string::npos) << a.reasons.front();
  }
}

TEST(LimitSpeedInput, RefusesOtherMotionsAndBadRanges) {
  Scenario sc;  // decel
  SimData ws;
  AssessOptions o;
  o.region = "lower-arm";
  EXPECT_THROW(LimitSpeed(ModelParams(ModelKind::kPmla), sc, Bundled(), o, {}, {}, ws), InputError);
  sc.robot = RobotMotion::Reactive(Reaction(50, 0.01));
  EXPECT_THROW(LimitDepth(ModelParams(ModelKind::kPmla), sc, Bundled(), o, {}, {}, ws), InputError);
  LimitOptions lim;
  lim.settled_window = true;
  for (double v : {-1.0, 1e3, std::numeric_limits<double>::quiet_NaN()}) {
    lim.max_speed = v;
    EXPECT_THROW(LimitSpeed(ModelParams(ModelKind::kPmla), sc, Bundled(), o, lim, {}, ws),
                 InputError)
        << v;
  }
}

TEST(LimitSpeedJson, SaysWhatWasSearched) {
  const LimitResult lr = Search(ModelKind::kHuman, Reaction(50, 0.01, 5.0), 0.2);
  const nlohmann::json j = nlohmann::json::parse(LimitJson(lr));
  EXPECT_EQ(j["searched"], "speed");
  EXPECT_EQ(j["motion"], "reactive");
  EXPECT_EQ(j["speed"], *lr.speed);
  EXPECT_EQ(j["min_speed"], 0.14);
  EXPECT_EQ(j["max_speed"], 0.55);
  EXPECT_EQ(j["extrapolated"], false);
  EXPECT_EQ(j["scan_points"], lr.scan_points);
  EXPECT_TRUE(j["max_depth"].is_null());
  EXPECT_TRUE(j["decel"].is_null());
  EXPECT_EQ(j["reactive"]["detect_force"], 50.0);
  EXPECT_EQ(j["reactive"]["latency"], 0.01);
  EXPECT_EQ(j["reactive"]["after"], "hold");
  EXPECT_EQ(j["verdict"], "PASS");
  EXPECT_EQ(j["assessment"]["verdict"], "PASS");
  EXPECT_EQ(j["beyond"]["verdict"], "FAIL");
  EXPECT_FALSE(j.contains("below"));
  for (const char* k : {"bound", "force_limit", "peak_force", "rel_tol", "simulations"})
    EXPECT_TRUE(j.contains(k)) << k;
}

// The depth search: every depth up to the limit passes, its default range is the
// validated domain's (30 mm).
TEST(LimitDepthRange, EveryShallowerDepthPasses) {
  Scenario sc;
  sc.robot.decel = 5;
  LimitOptions lim;
  lim.settled_window = true;
  SimData ws;
  AssessOptions o{.region = "lower-arm", .area = 0.2};
  const LimitResult lr = LimitDepth(ModelParams(ModelKind::kHuman), sc, Bundled(), o, lim, {}, ws);
  ASSERT_TRUE(lr.depth.has_value()) << lr.bound;
  EXPECT_EQ(lr.max_depth, 0.030);
  EXPECT_EQ(lr.bound, "fail");
  for (int i = 1; i <= 17; ++i) {
    Scenario at;
    at.robot = RobotMotion::Decel(*lr.depth * i / 17, 5);
    at.t_end = SettledEndTime(at.robot);
    EXPECT_EQ(Assess(ModelParams(ModelKind::kHuman), at, Bundled(), o, ws).verdict, Verdict::kPass)
        << at.robot.depth;
  }
}

}  // namespace
}  // namespace hrimpact
