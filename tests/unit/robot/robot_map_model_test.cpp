// The model-based limit of permissible-speed maps (robot_map.cpp): at each reachable point
// the limit search of safety/assessment.hpp with the finite robot mass m_R = m_u.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "hrimpact/core/error.hpp"
#include "hrimpact/core/request.hpp"
#include "hrimpact/robot/map.hpp"
#include "robot_urdfs.hpp"

namespace hrimpact {
namespace {

const IsoData& Iso() {
  static const IsoData iso = LoadIsoData(DefaultIsoDataPath());
  return iso;
}

// The planar two-link arm over a line of contact points in its annulus: m_u in y changes
// from point to point.
RobotMapOptions ArmLine() {
  RobotMapOptions o;
  o.grid = {.lower = {-0.8, 0.2, 0}, .upper = {0.8, 0.2, 0}, .steps = {7, 1, 1}};
  o.direction = {0, 1, 0};
  o.seed = {0.3, 0.8};
  o.keep_orientation = false;
  return o;
}

const RobotModel& Arm() {
  static const RobotModel robot =
      RobotModel::Parse(test::TwoLinkUrdf(test::TwoLink{}), "two_link.urdf");
  return robot;
}
// A 3 kg payload: a lighter robot's slowest searched contact stays below the detection
// threshold (no verdict), so that no speed would pass.
const ContactPoint kTip{.link = "fore", .offset = {0.3, 0, 0}, .payload = 3.0};

// The reactive motion with a low detection threshold (the contact is detected at every
// searched speed), searched up to 5 m/s: the pass->fail edge lies inside the range.
MapModel Reactive(double max_speed = 5.0) {
  MapModel m;
  m.params = ModelParams(ModelKind::kPmla);
  m.scenario.robot = RobotMotion::Reactive({.speed = 1.0, .detect_force = 10, .brake = 5});
  m.limit.settled_window = true;
  m.limit.max_speed = max_speed;
  return m;
}

LimitResult LimitWithMass(const MapModel& m, double robot_mass) {
  Scenario sc = m.scenario;
  sc.robot.robot_mass = robot_mass;
  SimData ws;
  AssessOptions o;
  o.region = "lower-arm";
  return sc.robot.kind == MotionKind::kReactive
             ? LimitSpeed(m.params, sc, Iso(), o, m.limit, m.sim, ws)
             : LimitDepth(m.params, sc, Iso(), o, m.limit, m.sim, ws);
}

TEST(RobotMapModel, EachPointIsTheLimitSearchWithItsEffectiveMass) {
  RobotMapOptions o = ArmLine();
  o.model = Reactive();
  const RobotMap map = BuildRobotMap(Arm(), kTip, Iso(), o);
  EXPECT_EQ(map.model_motion, "reactive");
  std::vector<double> masses;
  for (const RobotMapPoint& p : map.points) {
    if (!p.reachable) continue;
    masses.push_back(p.effective_mass);
    const LimitResult lr = LimitWithMass(*o.model, p.effective_mass);
    ASSERT_TRUE(lr.speed);
    ASSERT_TRUE(p.model_speed) << p.model_bound;
    EXPECT_DOUBLE_EQ(*p.model_speed, *lr.speed);
    EXPECT_EQ(p.model_bound, lr.bound);
    EXPECT_EQ(p.model_status, SimStatus::kOk);
    // The edge is inside the range: the search narrowed it.
    EXPECT_LT(*p.model_speed, 5.0);
    EXPECT_NE(p.model_bound, "range");
  }
  ASSERT_GE(masses.size(), 4u);
  // The points differ in m_u, so the test is about the mass handed over, not a constant.
  EXPECT_GT(*std::max_element(masses.begin(), masses.end()),
            1.05 * *std::min_element(masses.begin(), masses.end()));
}

TEST(RobotMapModel, AHeavierRobotPassesNoHigherSpeed) {
  RobotMapOptions o = ArmLine();
  o.model = Reactive();
  const RobotMap light = BuildRobotMap(Arm(), kTip, Iso(), o);
  ContactPoint heavy_tip = kTip;
  heavy_tip.payload = 6.0;
  const RobotMap heavy = BuildRobotMap(Arm(), heavy_tip, Iso(), o);
  std::size_t compared = 0;
  for (std::size_t i = 0; i < light.points.size(); ++i) {
    const RobotMapPoint &a = light.points[i], &b = heavy.points[i];
    ASSERT_EQ(a.reachable, b.reachable);
    if (!a.reachable) continue;
    EXPECT_GT(b.effective_mass, a.effective_mass + 2.9);
    ASSERT_TRUE(a.model_speed && b.model_speed);
    EXPECT_LE(*b.model_speed, *a.model_speed * (1 + o.model->limit.rel_tol));
    ++compared;
  }
  EXPECT_GE(compared, 4u);
  // Along the line too: sorted by m_u, the light map's limits do not rise.
  std::vector<std::pair<double, double>> by_mass;
  for (const RobotMapPoint& p : light.points)
    if (p.reachable) by_mass.emplace_back(p.effective_mass, *p.model_speed);
  std::sort(by_mass.begin(), by_mass.end());
  for (std::size_t k = 1; k < by_mass.size(); ++k)
    EXPECT_LE(by_mass[k].second, by_mass[k - 1].second * (1 + o.model->limit.rel_tol))
        << "m_u " << by_mass[k - 1].first << " -> " << by_mass[k].first;
}

TEST(RobotMapModel, AWholeRangeThatPassesRecordsItsUpperEnd) {
  RobotMapOptions o = ArmLine();
  o.model = Reactive(0.3);  // far below the edge: every searched speed passes
  const RobotMap map = BuildRobotMap(Arm(), kTip, Iso(), o);
  std::size_t n = 0;
  for (const RobotMapPoint& p : map.points) {
    if (!p.reachable) continue;
    ASSERT_TRUE(p.model_speed);
    EXPECT_EQ(*p.model_speed, 0.3);
    EXPECT_EQ(p.model_bound, "range");
    ++n;
  }
  ASSERT_GT(n, 0u);
  const std::string csv = RobotMapCsv(map);
  EXPECT_NE(csv.find(",0.3,range,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  // The search's range is in the first line, 0.1 m/s the PMLA's validated lowest speed.
  EXPECT_NE(csv.find(" model=pmla motion=reactive search=0.1:0.3 extrapolated=0\n"),
            std::string::npos)
      << csv;
  const RobotMap back = ParseRobotMapCsv(csv, "m.csv");
  EXPECT_EQ(back.model, "pmla");
  EXPECT_EQ(back.model_motion, "reactive");
  EXPECT_EQ(back.model_max_speed, 0.3);
  EXPECT_FALSE(back.model_extrapolated);
  for (std::size_t i = 0; i < map.points.size(); ++i) {
    EXPECT_EQ(back.points[i].model_speed, map.points[i].model_speed);
    EXPECT_EQ(back.points[i].model_bound, map.points[i].model_bound);
  }
  EXPECT_EQ(RobotMapCsv(back), csv);
}

TEST(RobotMapModel, NoPassingSpeedIsAnEmptyCellAndBoundNone) {
  RobotMapOptions o = ArmLine();
  o.model = Reactive();
  // Detected only at 500 N: the slowest searched contact is never detected, its window
  // ends with the robot still pushing (no verdict), so no speed passes.
  o.model->scenario.robot.reactive.detect_force = 500;
  const RobotMap map = BuildRobotMap(Arm(), kTip, Iso(), o);
  std::size_t n = 0;
  for (const RobotMapPoint& p : map.points) {
    if (!p.reachable) continue;
    EXPECT_FALSE(p.model_speed);
    EXPECT_EQ(p.model_bound, "none");
    ++n;
  }
  ASSERT_GT(n, 0u);
  const std::string csv = RobotMapCsv(map);
  EXPECT_NE(csv.find(",,none,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_EQ(RobotMapCsv(ParseRobotMapCsv(csv, "m.csv")), csv);
}

TEST(RobotMapModel, DecelSearchesTheStopDepthWithTheEffectiveMass) {
  RobotMapOptions o = ArmLine();
  MapModel m;
  m.params = ModelParams(ModelKind::kPmla);
  m.scenario.robot = RobotMotion::Decel(0.02, 3.0);
  m.limit.settled_window = true;
  m.limit.max_depth = 0.3;
  o.model = m;
  const RobotMap map = BuildRobotMap(Arm(), kTip, Iso(), o);
  EXPECT_EQ(map.model_motion, "decel");
  std::size_t n = 0;
  for (const RobotMapPoint& p : map.points) {
    if (!p.reachable) continue;
    const LimitResult lr = LimitWithMass(m, p.effective_mass);
    ASSERT_TRUE(lr.speed && lr.depth);
    ASSERT_TRUE(p.model_speed);
    EXPECT_DOUBLE_EQ(*p.model_speed, *lr.speed);
    EXPECT_NEAR(*p.model_speed, std::sqrt(2 * 3.0 * *lr.depth), 1e-12);
    EXPECT_EQ(p.model_bound, lr.bound);
    ++n;
  }
  EXPECT_GT(n, 0u);
}

TEST(RobotMapModel, TheThreadCountChangesNothingAndProgressCountsEveryPoint) {
  RobotMapOptions o = ArmLine();
  o.grid = {.lower = {-0.8, -0.4, 0}, .upper = {0.8, 0.4, 0}, .steps = {6, 3, 1}};
  o.model = Reactive();
  const RobotMap one = BuildRobotMap(Arm(), kTip, Iso(), o);
  o.threads = 2;
  std::size_t last = 0;
  o.progress = [&](std::size_t done, std::size_t total) {
    EXPECT_GE(done, last);
    EXPECT_EQ(total, 18u);
    last = done;
  };
  const RobotMap two = BuildRobotMap(Arm(), kTip, Iso(), o);
  EXPECT_EQ(RobotMapCsv(one), RobotMapCsv(two));
  EXPECT_EQ(last, 18u);
}

TEST(RobotMapModel, TheDriveForceGoesWithTheEffectiveMass) {
  RobotMapOptions o = ArmLine();
  o.model = Reactive();
  // The human arm model, whose limit is the force limit (the PMLA's here: its geometry).
  o.model->params = ModelParams(ModelKind::kHuman);
  o.model->scenario.robot.drive_force = 20;  // the controller pushes until detection
  const RobotMap map = BuildRobotMap(Arm(), kTip, Iso(), o);
  RobotMapOptions coast = o;
  coast.model->scenario.robot.drive_force = 0;
  const RobotMap free = BuildRobotMap(Arm(), kTip, Iso(), coast);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < map.points.size(); ++i) {
    const RobotMapPoint& p = map.points[i];
    if (!p.reachable) continue;
    Scenario sc = o.model->scenario;
    sc.robot = WithRobotBody(sc.robot, p.effective_mass, 20.0);
    SimData ws;
    AssessOptions ao;
    ao.region = "lower-arm";
    const LimitResult lr = LimitSpeed(o.model->params, sc, Iso(), ao, o.model->limit, {}, ws);
    ASSERT_TRUE(lr.speed && p.model_speed);
    EXPECT_DOUBLE_EQ(*p.model_speed, *lr.speed);
    differ += *p.model_speed != *free.points[i].model_speed;
  }
  EXPECT_GT(differ, 0u);  // the force was handed over, not dropped
}

TEST(RobotMapModel, AMotionThatCannotBeABodyIsRefusedBeforeAnyPoint) {
  RobotMapOptions o = ArmLine();
  o.model = Reactive();
  o.model->scenario.robot.reactive.after = AfterStop::kRetract;
  o.model->scenario.robot.reactive.retract_speed = 0.1;
  std::size_t calls = 0;
  o.progress = [&](std::size_t, std::size_t) { ++calls; };
  EXPECT_THROW(BuildRobotMap(Arm(), kTip, Iso(), o), InputError);
  EXPECT_EQ(calls, 0u);
  o = ArmLine();
  o.model = Reactive();
  o.model->scenario.robot.drive_force = -1;
  EXPECT_THROW(BuildRobotMap(Arm(), kTip, Iso(), o), InputError);
}

TEST(RobotMapModel, AnErrorInAWorkerIsThrownToTheCaller) {
  RobotMapOptions o = ArmLine();
  o.model = Reactive();
  o.model->limit.rel_tol = 0;  // refused by the search, inside the workers
  o.threads = 2;
  try {
    BuildRobotMap(Arm(), kTip, Iso(), o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rel_tol"), std::string::npos) << e.what();
  }
  // The impact models are of a lower arm: another region needs allow_other_region.
  o = ArmLine();
  o.model = Reactive();
  o.iso.region = "hand";
  EXPECT_THROW(BuildRobotMap(Arm(), kTip, Iso(), o), InputError);
}

}  // namespace
}  // namespace hrimpact
