// The human arm (src/models/human.cpp, docs/model.md §4) against its static limits: muscle
// torques that never break away keep both joints stuck (the tissue takes the whole depth,
// F = Kr h), and without them the damped arm comes to rest where the tissue is relaxed.
#include <gtest/gtest.h>

#include <cmath>

#include "decel_runs.hpp"

namespace hrimpact {
namespace {

using testing::SimulateDecel;

constexpr HumanParams kStuck{.K1 = 1e6, .K2 = 1e6};

TEST(Human, StuckJointsLeaveTheWholeDepthToTheTissue) {
  const double h = 0.02;
  const SimResult res = SimulateDecel(ModelParams(kStuck), h, 3.0, 0.3);
  ASSERT_EQ(res.status, SimStatus::kOk) << res.message;
  EXPECT_NEAR(res.metrics.final_force, kStuck.Kr * h, 1e-9 * kStuck.Kr * h);
  EXPECT_EQ(res.metrics.max_disp, 0.0);
  EXPECT_EQ(res.metrics.max_rotation, 0.0);
  for (const Sample& s : res.samples) {
    EXPECT_EQ(s.mode1, 0) << "t = " << s.t;
    EXPECT_EQ(s.mode2, 0) << "t = " << s.t;
  }
}

// Static equilibrium without muscle torque: the only force on the arm is the tissue's, so
// at rest F = 0 and the impact point has moved by the robot's depth.
TEST(Human, ArmWithoutMuscleTorqueSettlesWhereTheTissueIsRelaxed) {
  const HumanParams p{.K1 = 1e-9, .K2 = 1e-9};  // > 0 (validated), negligible
  const double h = 2e-3;
  const SimResult res = SimulateDecel(ModelParams(p), h, 3.0, 5.0);
  ASSERT_EQ(res.status, SimStatus::kOk) << res.message;
  EXPECT_NEAR(res.metrics.final_force, 0.0, 1e-3 * p.Kr * h);
  EXPECT_NEAR(res.metrics.final_disp, h, 1e-3 * h);
  EXPECT_GT(res.metrics.max_rotation, 0.0);
}

// The stuck arm's force is linear in the tissue stiffness (the quasi-static limit).
TEST(Human, StuckArmForceIsLinearInTissueStiffness) {
  HumanParams p = kStuck;
  const double f1 = SimulateDecel(ModelParams(p), 0.01, 2.0, 0.3).metrics.final_force;
  p.Kr *= 3;
  const double f3 = SimulateDecel(ModelParams(p), 0.01, 2.0, 0.3).metrics.final_force;
  EXPECT_NEAR(f3 / f1, 3.0, 1e-9);
}

}  // namespace
}  // namespace hrimpact
