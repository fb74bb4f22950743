// The request layer: typed motions to scenarios, one default window, field-named errors,
// physical plausibility of every requested quantity.
#include "hrimpact/core/request.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "hrimpact/util/error.hpp"

namespace hrimpact {
namespace {

// The message of the InputError `f` throws ("" when it does not throw).
template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

MotionSpec Reactive(double v) {
  MotionSpec m;
  m.kind = MotionKind::kReactive;
  m.speed = v;
  m.detect_force = 50;
  m.brake = 5;
  m.latency = 0.01;
  return m;
}

TEST(Request, DecelFromDepthOrSpeed) {
  MotionSpec m;
  m.depth = 0.02;
  m.decel = 3;
  const RobotMotion a = ResolveMotion(m);
  EXPECT_EQ(a.kind, MotionKind::kDecel);
  EXPECT_DOUBLE_EQ(a.depth, 0.02);
  m.depth.reset();
  m.speed = std::sqrt(2 * 3 * 0.02);
  EXPECT_NEAR(ResolveMotion(m).depth, 0.02, 1e-15);
  m.depth = 0.02;
  EXPECT_EQ(ErrorOf([&] { ResolveMotion(m); }),
            "depth: give the stop depth or the speed, not both");
}

TEST(Request, ErrorsNameTheField) {
  MotionSpec m;
  m.depth = 0.02;
  EXPECT_EQ(ErrorOf([&] { ResolveMotion(m); }), "decel: required by motion decel");
  m.decel = 3;
  m.brake = 5;
  EXPECT_EQ(ErrorOf([&] { ResolveMotion(m); }), "brake: not used by motion decel");
  MotionSpec r = Reactive(0.25);
  r.detect_force.reset();
  EXPECT_EQ(ErrorOf([&] { ResolveMotion(r); }), "detect_force: required by motion reactive");
  r = Reactive(std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(ErrorOf([&] { ResolveMotion(r); }).starts_with("speed: must be a finite number"));
  r = Reactive(1e308);
  EXPECT_TRUE(ErrorOf([&] { ResolveMotion(r); }).starts_with("speed: 1e+308 m/s is implausible"));
  r = Reactive(0.25);
  r.retract_speed = 0.1;
  EXPECT_EQ(ErrorOf([&] { ResolveMotion(r); }), "retract_speed: only with after retract");
  r.after = AfterStop::kRetract;
  EXPECT_EQ(ResolveMotion(r).reactive.retract_speed, 0.1);
  r.retract_speed.reset();
  EXPECT_EQ(ErrorOf([&] { ResolveMotion(r); }), "retract_speed: required by after retract");
}

TEST(Request, RobotBodyIsCheckedByTheMotionAndNamesTheField) {
  MotionSpec m = Reactive(0.3);
  EXPECT_FALSE(ResolveMotion(m).finite_mass());  // not given: prescribed
  m.robot_mass = 10;
  m.drive_force = 20;
  const RobotMotion body = ResolveMotion(m);
  EXPECT_EQ(body.robot_mass, 10);
  EXPECT_EQ(body.drive_force, 20);
  EXPECT_EQ(body.reactive.speed, 0.3);
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    m.robot_mass = bad;
    EXPECT_TRUE(ErrorOf([&] { ResolveMotion(m); }).starts_with("robot_mass: must be > 0 kg"))
        << bad;
  }
  m.robot_mass = 1e13;
  EXPECT_TRUE(
      ErrorOf([&] { ResolveMotion(m); }).starts_with("robot_mass: 1e+13 kg is implausible"));
  m.robot_mass = 10;
  m.drive_force = -1;
  EXPECT_TRUE(ErrorOf([&] { ResolveMotion(m); }).starts_with("drive_force: must be finite"));
  m.robot_mass.reset();
  m.drive_force = 5;
  EXPECT_TRUE(
      ErrorOf([&] { ResolveMotion(m); }).starts_with("drive_force: needs a finite robot_mass"));
  m.robot_mass = 10;
  m.after = AfterStop::kRetract;
  m.retract_speed = 0.1;
  EXPECT_TRUE(
      ErrorOf([&] { ResolveMotion(m); }).starts_with("robot_mass: a finite robot mass holds"));
  MotionSpec p;
  p.kind = MotionKind::kProfile;
  p.profile = std::make_shared<const ProfileKnots>(MakeProfileKnots({0, 0.1}, {0, 0.01}));
  p.robot_mass = 10;
  EXPECT_TRUE(
      ErrorOf([&] { ResolveMotion(p); }).starts_with("robot_mass: a profile motion is prescribed"));
  MotionSpec d;
  d.depth = 0.02;
  d.decel = 3;
  d.robot_mass = 5;
  const Scenario sc = Resolve({.motion = d});
  EXPECT_EQ(sc.robot.robot_mass, 5);
  EXPECT_GT(sc.t_end, 0);
}

TEST(Request, DefaultWindowIsTheSettledOne) {
  ScenarioSpec s;
  s.motion = Reactive(0.25);
  const Scenario sc = Resolve(s);
  // Detection allowance + latency + braking v/a_b + settling.
  EXPECT_DOUBLE_EQ(sc.t_end, kDetectionWindow + 0.01 + 0.25 / 5 + kSettlingTime);
  s.motion = MotionSpec{};
  s.motion.depth = 0.02;
  s.motion.decel = 3;
  EXPECT_DOUBLE_EQ(Resolve(s).t_end, std::sqrt(2 * 0.02 / 3) + kSettlingTime);
  s.t_end = 0.3;
  EXPECT_DOUBLE_EQ(Resolve(s).t_end, 0.3);
  s.t_end = -1;
  EXPECT_TRUE(ErrorOf([&] { Resolve(s); }).starts_with("t_end: "));
  s.t_end = 1e3;
  EXPECT_TRUE(ErrorOf([&] { Resolve(s); }).starts_with("t_end: "));
}

TEST(Request, ImpossibleProfilesAreRefused) {
  MotionSpec m;
  m.kind = MotionKind::kProfile;
  // Knots 1e-301 s apart: a speed of ~1e299 m/s.
  // Knots 1e-301 s apart (a speed of ~1e299 m/s): refused when built, and when built by
  // hand and requested.
  EXPECT_TRUE(ErrorOf([&] {
                MakeProfileKnots({0, 1e-301, 2e-301}, {0, 0.01, 0.02}, {}, "log");
              }).starts_with("log: row 2: knot spacing"));
  auto knots = std::make_shared<ProfileKnots>();
  knots->t = {0, 1e-301, 2e-301};
  knots->s = {0, 0.01, 0.02};
  knots->v = {0, 0, 0};
  m.profile = knots;
  EXPECT_TRUE(ErrorOf([&] { ResolveMotion(m); }).starts_with("profile: row 2: knot spacing"));
  EXPECT_TRUE(ErrorOf([&] {
                MakeProfileKnots({0, 0.1}, {0, 2.0});
              }).find("implausible") != std::string::npos);
  EXPECT_TRUE(ErrorOf([&] {
                MakeProfileKnots({0, 0.01}, {0, 0.5});
              }).find("would move at 50") != std::string::npos);
  EXPECT_TRUE(ErrorOf([&] {
                MakeProfileKnots({0, 200}, {0, 0.01});
              }).find("beyond the longest profile") != std::string::npos);
  m.profile = std::make_shared<const ProfileKnots>(MakeProfileKnots({0, 0.1}, {0, 0.01}));
  EXPECT_EQ(ErrorOf([&] { ResolveMotion(m); }), "");
  m.speed = 0.1;
  EXPECT_EQ(ErrorOf([&] { ResolveMotion(m); }), "speed: not used by motion profile");
}

TEST(Request, ProfileEndSpeed) {
  // Uniform braking to rest at t_n, without a v column: the end slope is 0 (not the last
  // difference's half-interval speed).
  std::vector<double> t, s;
  const double v0 = 0.3, a = 3, ts = v0 / a;
  for (int i = 0; i <= 10; ++i) {
    const double ti = ts * i / 10;
    t.push_back(ti);
    s.push_back(v0 * ti - 0.5 * a * ti * ti);
  }
  EXPECT_NEAR(ProfileEndSpeed(MakeProfileKnots(t, s)), 0, 1e-12);
  // Cut off at half the braking: moving at v0/2.
  t.resize(6);
  s.resize(6);
  EXPECT_NEAR(ProfileEndSpeed(MakeProfileKnots(t, s)), v0 / 2, 1e-12);
  // A v column whose last speed says it still moves.
  EXPECT_DOUBLE_EQ(ProfileEndSpeed(MakeProfileKnots({0, 0.1}, {0, 0.01}, {0.1, 0.455})), 0.455);
}

}  // namespace
}  // namespace hrimpact
