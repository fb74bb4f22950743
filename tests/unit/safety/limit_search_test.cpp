// The limit search (src/safety/limit_search.cpp), for the speed of the reactive motion
// (LimitSpeed, include/hrimpact/safety/assessment.hpp): the largest contact speed whose
// full verdict is PASS.
#include <gtest/gtest.h>

#include <cmath>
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
                   double max_speed = 1.0) {
  Scenario sc;
  sc.robot = RobotMotion::Reactive(r);
  LimitOptions lim;
  lim.max_speed = max_speed;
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

// At the reported speed the full verdict is PASS; a hair (0.2 %) faster it is FAIL.
TEST_P(LimitSpeedCases, PassAtTheLimitFailAHairBeyond) {
  const SpeedCase c = GetParam();
  const ReactiveParams r = Reaction(c.detect_force, c.latency);
  const LimitResult lr = Search(c.kind, r, c.area);
  ASSERT_EQ(lr.status, SimStatus::kOk) << lr.message;
  ASSERT_TRUE(lr.speed.has_value()) << lr.bound;
  EXPECT_EQ(lr.searched, LimitSearched::kSpeed);
  EXPECT_EQ(lr.bound, "fail");
  EXPECT_EQ(lr.verdict, Verdict::kPass);
  EXPECT_EQ(lr.at.scenario.robot.reactive.speed, *lr.speed);
  EXPECT_EQ(*lr.depth, lr.at.metrics.stop_depth);  // the depth the limit speed reaches
  EXPECT_EQ(AssessAt(c.kind, r, *lr.speed, c.area).verdict, Verdict::kPass);
  const Assessment beyond = AssessAt(c.kind, r, *lr.speed * 1.002, c.area);
  EXPECT_EQ(beyond.verdict, Verdict::kFail) << (beyond.reasons.empty() ? "" : beyond.reasons[0]);
  EXPECT_LT(lr.simulations, 40);
}

INSTANTIATE_TEST_SUITE_P(Cases, LimitSpeedCases,
                         ::testing::Values(SpeedCase{ModelKind::kPmla, 50, 0.01, 0.2},
                                           SpeedCase{ModelKind::kHuman, 50, 0.02, 0.2}),
                         hrimpact::testing::PrintedName());

// A later detection (a higher threshold or a longer latency) never allows a faster robot.
TEST(LimitSpeedMonotone, DetectionThresholdAndLatency) {
  double last = 1e9;
  for (double f : {20.0, 35.0, 50.0}) {
    const LimitResult lr = Search(ModelKind::kPmla, Reaction(f, 0.01), 0.2);
    ASSERT_TRUE(lr.speed.has_value()) << "F_det " << f << ": " << lr.bound;
    EXPECT_LE(*lr.speed, last * (1 + 2e-3)) << "F_det " << f;
    last = *lr.speed;
  }
  const LimitResult first = Search(ModelKind::kPmla, Reaction(50, 0.0), 0.2);
  last = 1e9;
  for (double lat : {0.0, 0.01, 0.03}) {
    const LimitResult lr = Search(ModelKind::kPmla, Reaction(50, lat), 0.2);
    ASSERT_TRUE(lr.speed.has_value()) << "latency " << lat << ": " << lr.bound;
    EXPECT_LE(*lr.speed, last * (1 + 2e-3)) << "latency " << lat;
    last = *lr.speed;
  }
  EXPECT_LT(last, *first.speed);  // 30 ms of latency costs speed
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
  for (double v : {0.0, -1.0, 1e3}) {
    lim.max_speed = v;
    EXPECT_THROW(LimitSpeed(ModelParams(ModelKind::kPmla), sc, Bundled(), o, lim, {}, ws),
                 InputError)
        << v;
  }
}

TEST(LimitSpeedJson, SaysWhatWasSearched) {
  const LimitResult lr = Search(ModelKind::kPmla, Reaction(50, 0.01), 0.2);
  const nlohmann::json j = nlohmann::json::parse(LimitJson(lr));
  EXPECT_EQ(j["searched"], "speed");
  EXPECT_EQ(j["motion"], "reactive");
  EXPECT_EQ(j["speed"], *lr.speed);
  EXPECT_EQ(j["max_speed"], 1.0);
  EXPECT_TRUE(j["max_depth"].is_null());
  EXPECT_TRUE(j["decel"].is_null());
  EXPECT_EQ(j["reactive"]["detect_force"], 50.0);
  EXPECT_EQ(j["reactive"]["latency"], 0.01);
  EXPECT_EQ(j["reactive"]["after"], "hold");
  EXPECT_EQ(j["verdict"], "PASS");
  EXPECT_EQ(j["assessment"]["verdict"], "PASS");
  EXPECT_EQ(j["beyond"]["verdict"], "FAIL");
  // Slower, this PMLA swings away before the threshold is reached: not every slower
  // speed passes, and the result says so.
  ASSERT_TRUE(lr.below.has_value());
  EXPECT_LT(lr.below->scenario.robot.reactive.speed, *lr.speed);
  EXPECT_NE(j["below"]["verdict"], "PASS");
  for (const char* k : {"bound", "force_limit", "peak_force", "rel_tol", "simulations"})
    EXPECT_TRUE(j.contains(k)) << k;
}

}  // namespace
}  // namespace hrimpact
