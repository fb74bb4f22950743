// Permissible-speed maps (robot_map.cpp): reachability, the masses and speeds at each
// point, independence of the thread count, the CSV.
#include <gtest/gtest.h>

#include <cmath>

#include "hrimpact/core/error.hpp"
#include "hrimpact/robot/map.hpp"
#include "robot_urdfs.hpp"

namespace hrimpact {
namespace {

const IsoData& Iso() {
  static const IsoData iso = LoadIsoData(DefaultIsoDataPath());
  return iso;
}

TEST(RobotMap, SliderMapHasTheMovingMassWhereverTheCarriageReaches) {
  const RobotModel robot = RobotModel::Parse(test::SliderUrdf(3.25), "slider.urdf");
  const ContactPoint c{.link = "carriage", .offset = {0, 0.1, 0}, .payload = 0.5};
  RobotMapOptions o;
  // The contact point is at x = 0.1 + q (|q| <= 1), y = 0.3, z = 0.3: x from -2 to 2.
  o.grid = {.lower = {-2, 0.3, 0.3}, .upper = {2, 0.3, 0.3}, .steps = {9, 1, 1}};
  o.direction = {1, 0, 0};
  o.seed = {0.0};
  o.iso.region = "hand";  // any region: ISO's speed holds for each
  const RobotMap map = BuildRobotMap(robot, c, Iso(), o);
  ASSERT_EQ(map.points.size(), 9u);
  const double v =
      IsoSpeedForMass(Iso().Region("hand"), "", ContactType::kTransient, 3.75, {}).speed;
  for (const RobotMapPoint& p : map.points) {
    const bool inside = std::abs(p.target[0] - 0.1) <= 1.0 + 1e-12;
    EXPECT_EQ(p.reachable, inside) << p.target[0] << " " << p.reason;
    if (!p.reachable) continue;
    EXPECT_NEAR(p.effective_mass, 3.75, 1e-12);
    EXPECT_NEAR(p.iso_speed, v, 1e-12);
    EXPECT_NEAR(p.q[0], p.target[0] - 0.1, 1e-7);
  }
  EXPECT_EQ(map.reachable, 4u);  // x = -0.5, 0, 0.5, 1
  EXPECT_NEAR(map.iso_mass, 3.25 / 2 + 0.5, 1e-15);
  EXPECT_EQ(map.region, "hand");
}

TEST(RobotMap, TwoLinkArmReachesItsAnnulusAndTheThreadCountChangesNothing) {
  const test::TwoLink arm;
  const RobotModel robot = RobotModel::Parse(test::TwoLinkUrdf(arm), "two_link.urdf");
  const ContactPoint c{.link = "fore", .offset = {0.3, 0, 0}};
  RobotMapOptions o;
  o.grid = {.lower = {-0.8, -0.8, 0}, .upper = {0.8, 0.8, 0}, .steps = {17, 17, 1}};
  o.direction = {0, 1, 0};
  o.seed = {0.3, 0.8};
  o.keep_orientation = false;  // two joints: the position alone
  const RobotMap one = BuildRobotMap(robot, c, Iso(), o);
  o.threads = 3;
  std::size_t calls = 0, last = 0;
  o.progress = [&](std::size_t done, std::size_t total) {
    ++calls;
    EXPECT_GE(done, last);
    EXPECT_EQ(total, 17u * 17u);
    last = done;
  };
  const RobotMap three = BuildRobotMap(robot, c, Iso(), o);
  EXPECT_EQ(RobotMapCsv(one), RobotMapCsv(three));
  EXPECT_EQ(last, 17u * 17u);
  EXPECT_GT(calls, 0u);
  RobotContact tip(robot, c);
  std::size_t inside = 0;
  for (const RobotMapPoint& p : one.points) {
    const double r = std::hypot(p.target[0], p.target[1]);
    // Joint 1 is limited to +-3.14, so a sliver near +-pi may be out of reach: only the
    // points well inside the annulus must be reached, and none outside it.
    if (r > arm.l1 + 0.3 + 1e-9 || r < arm.l1 - 0.3 - 1e-9) EXPECT_FALSE(p.reachable);
    if (!p.reachable) continue;
    ++inside;
    const Vec3 at = tip.Position(p.q);
    EXPECT_NEAR(at[0], p.target[0], 1e-7);
    EXPECT_NEAR(at[1], p.target[1], 1e-7);
    const EffectiveMass m = tip.Mass(p.q, {0, 1, 0});
    EXPECT_DOUBLE_EQ(p.effective_mass, m.effective_mass);
  }
  EXPECT_GT(inside, 100u);
}

TEST(RobotMap, CsvHasEmptyCellsForUnreachablePointsAndNoNaN) {
  const RobotModel robot = RobotModel::Parse(test::SliderUrdf(2.0), "slider.urdf");
  RobotMapOptions o;
  o.grid = {.lower = {-3, 0.2, 0.3}, .upper = {3, 0.2, 0.3}, .steps = {3, 1, 1}};
  o.direction = {1, 0, 0};
  o.seed = {0.0};
  const RobotMap map = BuildRobotMap(robot, {.link = "carriage"}, Iso(), o);
  const double v =
      IsoSpeedForMass(Iso().Region("lower-arm"), "", ContactType::kTransient, 2.0, {}).speed;
  const std::string csv = RobotMapCsv(map);
  EXPECT_EQ(csv, fmt::format("# robot map: robot=slider tip=carriage direction=1,0,0 "
                             "region=lower-arm site=forearm-muscle iso_mass=1 iso_speed={:.17g}\n"
                             "x,y,z,reachable,effective_mass,iso_speed,slide\n"
                             "-3,0.2,0.3,0,,,\n"
                             "0,0.2,0.3,1,2,{:.9g},-0.1\n"
                             "3,0.2,0.3,0,,,\n",
                             map.iso_speed, v));
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  // Read back: the same map, the same text.
  const RobotMap back = ParseRobotMapCsv(csv, "map.csv");
  EXPECT_EQ(RobotMapCsv(back), csv);
  EXPECT_EQ(back.reachable, 1u);
  EXPECT_EQ(back.grid.steps, (std::array<int, 3>{3, 1, 1}));
  try {
    ParseRobotMapCsv("x,y,z\n0,0,0\n", "other.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("other.csv:1: not a robot map", 0), 0u);
  }
}

TEST(RobotMap, RefusesBadGridsAndSeeds) {
  const RobotModel robot = RobotModel::Parse(test::SliderUrdf(2.0), "slider.urdf");
  RobotMapOptions o;
  o.direction = {1, 0, 0};
  o.seed = {0.0};
  auto message = [&](const RobotMapOptions& opt) {
    try {
      BuildRobotMap(robot, {.link = "carriage"}, Iso(), opt);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  o.grid = {.lower = {0, 0, 0}, .upper = {1, 0, 1}, .steps = {2, 1, 1}};
  EXPECT_EQ(message(o), "grid: one z step needs equal z bounds (a plane; got 0 and 1)");
  o.grid = {.lower = {1, 0, 0}, .upper = {0, 0, 0}, .steps = {2, 1, 1}};
  EXPECT_EQ(message(o), "grid: the x bounds must increase (got 1 to 0)");
  o.grid = {.lower = {0, 0, 0}, .upper = {1, 0, 0}, .steps = {2, 1, 1}};
  o.seed = {0.0, 1.0};
  EXPECT_EQ(message(o).rfind("q: slider.urdf has 1 moving joints (slide), got 2", 0), 0u);
  o.seed = {0.0};
  o.threads = 0;
  EXPECT_EQ(message(o), "threads: must be within 1 to 1024 (got 0)");
}

}  // namespace
}  // namespace hrimpact
