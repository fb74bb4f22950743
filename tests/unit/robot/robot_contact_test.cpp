// The effective mass, mass matrix, kinematics of robot_contact.cpp against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hrimpact/robot/robot.hpp"
#include "hrimpact/util/error.hpp"
#include "robot_urdfs.hpp"

namespace hrimpact {
namespace {

using test::TwoLink;

TEST(RobotContact, SinglePrismaticJointAlongUGivesTheMovingMass) {
  const RobotModel robot = RobotModel::Parse(test::SliderUrdf(3.25), "slider.urdf");
  ASSERT_EQ(robot.dof(), 1u);
  RobotContact tip(robot, {.link = "carriage", .offset = {0.3, -0.1, 0.2}});
  for (double q : {-0.5, 0.0, 0.7}) {
    const EffectiveMass m = tip.Mass(std::vector<double>{q}, {1, 0, 0});
    EXPECT_NEAR(m.effective_mass, 3.25, 1e-12) << q;
    EXPECT_NEAR(m.moving_mass, 3.25, 1e-15);
    EXPECT_NEAR(m.iso_mass, 3.25 / 2, 1e-15);
    // The contact point: joint origin + q along x + the offset.
    EXPECT_NEAR(m.position[0], 0.1 + q + 0.3, 1e-15);
    EXPECT_NEAR(m.position[1], 0.2 - 0.1, 1e-15);
    EXPECT_NEAR(m.position[2], 0.3 + 0.2, 1e-15);
  }
  // Along a slanted u the point moves along x only: m_u = m / cos^2.
  const EffectiveMass slanted = tip.Mass(std::vector<double>{0.1}, {1, 1, 0});
  EXPECT_NEAR(slanted.effective_mass, 3.25 * 2, 1e-12);
}

TEST(RobotContact, PayloadAddsExactlyItsMassAlongAPrismaticJoint) {
  const RobotModel robot = RobotModel::Parse(test::SliderUrdf(3.25), "slider.urdf");
  RobotContact tip(robot, {.link = "carriage", .offset = {0, 0.4, 0}, .payload = 0.8});
  const EffectiveMass m = tip.Mass(std::vector<double>{0.2}, {-1, 0, 0});
  EXPECT_NEAR(m.effective_mass, 3.25 + 0.8, 1e-12);
  EXPECT_NEAR(m.iso_mass, 3.25 / 2 + 0.8, 1e-15);
  EXPECT_DOUBLE_EQ(m.payload, 0.8);
}

TEST(RobotContact, ADirectionTheContactPointCannotMoveInIsSingular) {
  const RobotModel robot = RobotModel::Parse(test::SliderUrdf(1.0), "slider.urdf");
  RobotContact tip(robot, {.link = "carriage"});
  const EffectiveMass m = tip.Mass(std::vector<double>{0}, {0, 0, 1});
  EXPECT_FALSE(m.singular.empty());
  EXPECT_EQ(m.effective_mass, 0);
}

// The textbook planar arm: M11 = I1 + m1 c1^2 + I2 + m2 (l1^2 + c2^2 + 2 l1 c2 cos q2),
// M12 = I2 + m2 (c2^2 + l1 c2 cos q2), M22 = I2 + m2 c2^2.
TEST(RobotContact, PlanarTwoLinkArmHasTheClosedFormMassMatrix) {
  const TwoLink p;
  const RobotModel robot = RobotModel::Parse(test::TwoLinkUrdf(p), "two_link.urdf");
  ASSERT_EQ(robot.dof(), 2u);
  RobotContact tip(robot, {.link = "fore", .offset = {0.3, 0, 0}});
  for (const auto& q : {std::vector<double>{0, 0}, {0.4, -1.1}, {-2.0, 2.5}, {1.0, 3.0}}) {
    const std::vector<double> M = tip.MassMatrix(q);
    const double c = std::cos(q[1]);
    const double m11 =
        p.i1 + p.m1 * p.c1 * p.c1 + p.i2 + p.m2 * (p.l1 * p.l1 + p.c2 * p.c2 + 2 * p.l1 * p.c2 * c);
    const double m12 = p.i2 + p.m2 * (p.c2 * p.c2 + p.l1 * p.c2 * c);
    const double m22 = p.i2 + p.m2 * p.c2 * p.c2;
    EXPECT_NEAR(M[0], m11, 1e-12 * m11);
    EXPECT_NEAR(M[1], m12, 1e-12 * std::abs(m11));
    EXPECT_NEAR(M[2], m12, 1e-12 * std::abs(m11));
    EXPECT_NEAR(M[3], m22, 1e-12 * m22);
    // J_v of the point 0.3 m along the forearm, and m_u from the 2x2 closed forms.
    const double a = q[0], b = q[0] + q[1], r = 0.3;
    const double jx[2] = {-p.l1 * std::sin(a) - r * std::sin(b), -r * std::sin(b)};
    const double jy[2] = {p.l1 * std::cos(a) + r * std::cos(b), r * std::cos(b)};
    const std::vector<double> J = tip.Jacobian(q);
    EXPECT_NEAR(J[0], jx[0], 1e-14);
    EXPECT_NEAR(J[1], jx[1], 1e-14);
    EXPECT_NEAR(J[2], jy[0], 1e-14);
    EXPECT_NEAR(J[3], jy[1], 1e-14);
    EXPECT_NEAR(J[4], 0, 1e-14);
    const double det = m11 * m22 - m12 * m12;
    auto quad = [&](const double* x, const double* y) {  // x^T M^-1 y
      return (x[0] * (m22 * y[0] - m12 * y[1]) + x[1] * (-m12 * y[0] + m11 * y[1])) / det;
    };
    const double ux = 0.6, uy = -0.8;
    const double jd[2] = {ux * jx[0] + uy * jy[0], ux * jx[1] + uy * jy[1]};  // J^T u
    const EffectiveMass m = tip.Mass(q, {ux, uy, 0});
    if (std::abs(std::sin(q[1])) < 1e-9 && std::abs(quad(jd, jd)) < 1e-12) continue;
    EXPECT_NEAR(m.effective_mass, 1 / quad(jd, jd), 1e-10 / quad(jd, jd)) << q[0] << " " << q[1];
  }
}

Vec3 Rotate(const double R[3][3], const Vec3& v) {
  return {R[0][0] * v[0] + R[0][1] * v[1] + R[0][2] * v[2],
          R[1][0] * v[0] + R[1][1] * v[1] + R[1][2] * v[2],
          R[2][0] * v[0] + R[2][1] * v[1] + R[2][2] * v[2]};
}

TEST(RobotContact, EffectiveMassIsInvariantUnderARotatedBaseWithURotatedAlike) {
  const double r = 0.3, p = -0.5, y = 1.1;  // the mount's rpy: R = Rz(y) Ry(p) Rx(r)
  const double cr = std::cos(r), sr = std::sin(r), cp = std::cos(p), sp = std::sin(p),
               cy = std::cos(y), sy = std::sin(y);
  const double R[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                          {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                          {-sp, cp * sr, cp * cr}};
  const RobotModel plain = RobotModel::Parse(test::SpatialArmUrdf(), "spatial.urdf");
  const RobotModel turned =
      RobotModel::Parse(test::SpatialArmUrdf(fmt::format("{} {} {}", r, p, y)), "turned.urdf");
  ASSERT_EQ(plain.dof(), 4u);
  const ContactPoint c{.link = "tool", .offset = {0.05, 0.01, -0.02}, .payload = 0.5};
  RobotContact a(plain, c), b(turned, c);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-2.5, 2.5);
  for (int k = 0; k < 10; ++k) {
    const std::vector<double> q = {angle(rng), angle(rng), angle(rng), 0.05 * angle(rng)};
    const Vec3 u = UnitDirection({angle(rng), angle(rng), angle(rng)});
    const EffectiveMass ma = a.Mass(q, u), mb = b.Mass(q, Rotate(R, u));
    EXPECT_NEAR(mb.effective_mass, ma.effective_mass, 1e-11 * ma.effective_mass);
    // Positions: the same point seen from the rotated mount (mount at 0.3, -0.1, 0.2).
    const Vec3 pa = {ma.position[0] - 0.3, ma.position[1] + 0.1, ma.position[2] - 0.2};
    const Vec3 pb = Rotate(R, pa);
    EXPECT_NEAR(mb.position[0] - 0.3, pb[0], 1e-14);
    EXPECT_NEAR(mb.position[1] + 0.1, pb[1], 1e-14);
    EXPECT_NEAR(mb.position[2] - 0.2, pb[2], 1e-14);
  }
}

TEST(RobotContact, LinksBeyondTheContactPointCountInTheMassMatrix) {
  // The side slider hangs off l2 and does not carry the tool; it still moves with j1, j2.
  const RobotModel robot = RobotModel::Parse(test::SpatialArmUrdf(), "spatial.urdf");
  RobotContact tip(robot, {.link = "l2"});
  EXPECT_EQ(tip.chain_joints(), (std::vector<std::size_t>{0, 1}));
  const std::vector<double> q = {0.3, 0.4, 0.5, 0.0};
  const std::vector<double> M = tip.MassMatrix(q);
  EXPECT_GT(M[3 * 4 + 3], 0.5);  // the slider's own mass, 0.6 kg
  EXPECT_NE(M[0 * 4 + 3], 0.0);  // coupled to j1
  const std::vector<double> J = tip.Jacobian(q);
  for (int r = 0; r < 3; ++r) {
    EXPECT_EQ(J[r * 4 + 2], 0.0);  // j3 and side are not between the root and l2
    EXPECT_EQ(J[r * 4 + 3], 0.0);
  }
  EXPECT_NEAR(robot.moving_mass(), 1.7 + 2.2 + 1.7 + 0.4 + 0.6, 1e-12);
}

TEST(RobotContact, InverseKinematicsRoundTripsTheContactPoint) {
  const RobotModel robot = RobotModel::Parse(test::SpatialArmUrdf(), "spatial.urdf");
  RobotContact tip(robot, {.link = "tool", .offset = {0.05, 0, 0}});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-2.0, 2.0), small(-0.2, 0.2);
  int reached = 0;
  for (int k = 0; k < 20; ++k) {
    const std::vector<double> q = {angle(rng), angle(rng), angle(rng), 0.0};
    const Vec3 target = tip.Position(q);
    std::vector<double> seed = q;
    for (std::size_t i = 0; i < 3; ++i) seed[i] += small(rng);
    const ReachResult r = tip.Reach(target, seed, false);
    if (!r.reached) continue;
    ++reached;
    const Vec3 got = tip.Position(r.q);
    const double err = std::hypot(got[0] - target[0], got[1] - target[1], got[2] - target[2]);
    EXPECT_LE(err, 1e-9);
    EXPECT_NEAR(r.error, err, 1e-12);
    EXPECT_EQ(r.q[3], 0.0);  // not on the chain: kept at the seed
  }
  EXPECT_GE(reached, 18);
  // Unreachable: 5 m away.
  const ReachResult far = tip.Reach({5, 0, 0}, std::vector<double>(4, 0.1), false);
  EXPECT_FALSE(far.reached);
  EXPECT_EQ(far.reason, "no convergence");
}

TEST(RobotContact, RefusesBadContactsAndPositions) {
  const RobotModel robot = RobotModel::Parse(test::SpatialArmUrdf(), "spatial.urdf");
  auto message = [](auto f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([&] {
              RobotContact(robot, {.link = "hand"});
            }).rfind("tip: unknown link 'hand' in spatial.urdf (links: world, base, l1", 0),
            0u);
  EXPECT_EQ(message([&] { RobotContact(robot, {.link = "base"}); }),
            "tip: link 'base' is not moved by any joint (it is fixed to the root link 'world')");
  EXPECT_EQ(message([&] { RobotContact(robot, {.link = "l3", .payload = -1}); }),
            "payload: must be a finite number >= 0 [kg] (got -1)");
  RobotContact tip(robot, {.link = "l3"});
  EXPECT_EQ(message([&] {
              tip.Position(std::vector<double>{0, 0});
            }),
            "q: spatial.urdf has 4 moving joints (j1, j2, j3, side), got 2 joint positions");
  EXPECT_EQ(message([&] {
              tip.Mass(std::vector<double>(4, 0.0), {0, 0, 0});
            }),
            "direction: must be a finite, non-zero vector (got 0, 0, 0)");
}

}  // namespace
}  // namespace hrimpact
