// Typed sweep axes (src/sweep/sweep_axes.cpp, CheckSweepAxis): what each motion requires
// and refuses, each range's checks, named by the request's field.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "hrimpact/sweep/sweep.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact {
namespace {

std::string Refusal(const MotionAxes& m, bool random = false) {
  SweepPlan plan;
  plan.base = ModelParams(ModelKind::kPmla);
  try {
    AddMotionAxes(m, ModelKind::kPmla, random, plan);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

SweepAxis Range(double lo, double hi, double step) { return {"", lo, hi, step}; }

TEST(MotionAxes, DecelAxesEqualTheParsedTexts) {
  MotionAxes m;
  m.depth = Range(0.005, 0.03, 0.005);
  m.decel = Range(1, 5, 2);
  SweepPlan typed, text;
  typed.base = text.base = ModelParams(ModelKind::kPmla);
  AddMotionAxes(m, ModelKind::kPmla, false, typed);
  text.axes = {ParseSweepAxis("depth", "5mm:30mm:5mm", ModelKind::kPmla, false, "--depth"),
               ParseSweepAxis("decel", "1:5:2", ModelKind::kPmla, false, "--decel")};
  ASSERT_EQ(typed.axes.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(typed.axes[i].name, text.axes[i].name);
    EXPECT_EQ(typed.axes[i].Count(), text.axes[i].Count());
    EXPECT_EQ(typed.axes[i].lo, text.axes[i].lo);
  }
  EXPECT_EQ(typed.size(), 18u);
  EXPECT_EQ(typed.Validate(), "");
}

TEST(MotionAxes, RobotMassIsAnAxisOfEitherMotion) {
  MotionAxes m;
  m.depth = Range(0.02, 0.02, 0);
  m.decel = Range(3, 3, 0);
  m.robot_mass = Range(5, 20, 5);
  SweepPlan plan;
  plan.base = ModelParams(ModelKind::kPmla);
  AddMotionAxes(m, ModelKind::kPmla, false, plan);
  ASSERT_EQ(plan.axes.size(), 3u);
  EXPECT_EQ(plan.axes[2].name, "robot_mass");
  EXPECT_EQ(plan.Validate(), "");
  ModelParams p;
  Scenario sc;
  std::array<double, kMaxSweepAxes> in{};
  plan.PointAt(3, p, sc, in);
  EXPECT_EQ(sc.robot.robot_mass, 20);
  EXPECT_EQ(sc.robot.depth, 0.02);
  // The text axis reads a mass with its unit.
  EXPECT_EQ(
      ParseSweepAxis("robot_mass", "5kg:20kg:5kg", ModelKind::kPmla, false, "--robot-mass").hi, 20);
  m.robot_mass = Range(0, 20, 5);
  EXPECT_EQ(Refusal(m), "robot_mass: values must be > 0 (got 0)");
  m.robot_mass.reset();
  m.drive_force = Range(0, 10, 5);
  EXPECT_TRUE(Refusal(m).starts_with("drive_force: needs a finite robot_mass")) << Refusal(m);
  MotionAxes r;
  r.kind = MotionKind::kReactive;
  r.after = AfterStop::kRetract;
  r.speed = r.detect_force = r.brake = r.retract_speed = Range(0.1, 0.1, 0);
  r.robot_mass = Range(10, 10, 0);
  EXPECT_TRUE(Refusal(r).starts_with("robot_mass: a finite robot mass holds")) << Refusal(r);
}

TEST(MotionAxes, ReactiveSetsTheMotionAndItsAxes) {
  MotionAxes m;
  m.kind = MotionKind::kReactive;
  m.after = AfterStop::kRetract;
  m.speed = Range(0.1, 0.3, 0.1);
  m.detect_force = Range(30, 30, 0);
  m.brake = Range(5, 5, 0);
  m.retract_speed = Range(0.1, 0.1, 0);
  SweepPlan plan;
  plan.base = ModelParams(ModelKind::kHuman);
  AddMotionAxes(m, ModelKind::kHuman, false, plan);
  EXPECT_EQ(plan.motion.kind, MotionKind::kReactive);
  EXPECT_EQ(plan.motion.reactive.after, AfterStop::kRetract);
  ASSERT_EQ(plan.axes.size(), 4u);
  EXPECT_EQ(plan.axes[3].name, "retract_speed");
  EXPECT_EQ(plan.size(), 3u);
}

TEST(MotionAxes, RefusalsNameTheField) {
  MotionAxes decel;
  decel.depth = Range(0.01, 0.02, 0.01);
  decel.decel = Range(3, 3, 0);
  MotionAxes m = decel;
  m.brake = Range(3, 3, 0);
  EXPECT_EQ(Refusal(m), "brake: not used by motion decel");
  m = decel;
  m.decel.reset();
  EXPECT_EQ(Refusal(m), "decel: required by motion decel");
  m = decel;
  m.kind = MotionKind::kProfile;
  EXPECT_EQ(Refusal(m).rfind("motion: a profile cannot be swept", 0), 0u);
  m = decel;
  m.depth = Range(0.02, 0.01, 0.01);
  EXPECT_EQ(Refusal(m), "depth: the end 0.01 is below the start 0.02");
  m.depth = Range(0.01, 0.02, 0);
  EXPECT_EQ(Refusal(m), "depth: a grid range needs a step, (lo, hi, step)");
  m.depth = Range(0.01, 0.02, 0.01);
  EXPECT_EQ(Refusal(m, true).rfind("depth: a Monte Carlo range is (lo, hi)", 0), 0u);
  m.depth = Range(-0.01, 0.02, 0.01);
  EXPECT_EQ(Refusal(m), "depth: values must be > 0 (got -0.01)");
  m.depth = Range(0.01, std::nan(""), 0.01);
  EXPECT_EQ(Refusal(m).rfind("depth: the range must be finite", 0), 0u);
  m.depth = Range(0.01, 2.0, 0.01);  // a corner beyond the motion's check
  EXPECT_EQ(Refusal(m).rfind("depth/decel: ", 0), 0u);
  MotionAxes r;
  r.kind = MotionKind::kReactive;
  r.speed = Range(0.2, 0.2, 0);
  r.detect_force = Range(30, 30, 0);
  EXPECT_EQ(Refusal(r), "brake: required by motion reactive");
  r.brake = Range(3, 3, 0);
  r.retract_speed = Range(0.1, 0.1, 0);
  EXPECT_EQ(Refusal(r), "retract_speed: only with after retract");
  r.retract_speed.reset();
  r.latency = Range(-1, 0, 1);
  EXPECT_EQ(Refusal(r), "latency: values must be >= 0 (got -1)");
}

TEST(CheckSweepAxis, ParameterAxes) {
  EXPECT_NO_THROW(CheckSweepAxis({"Kr", 4000, 6000, 500}, ModelKind::kPmla, false, "axes['Kr']"));
  try {
    CheckSweepAxis({"Kx", 1, 1, 0}, ModelKind::kPmla, false, "axes['Kx']");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("axes['Kx']: unknown pmla parameter 'Kx'", 0), 0u);
  }
}

}  // namespace
}  // namespace hrimpact
