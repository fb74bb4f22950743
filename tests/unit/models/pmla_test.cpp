// The PMLA (src/models/pmla.cpp, docs/model.md §3) against analytic limits: without
// friction and at small angles the arm and tissue are a linear spring-damper
// (J φ'' + (br r² + b) φ' + Kr r² φ = r Kr s), and with a friction that never breaks
// away the arm does not move at all.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "decel_runs.hpp"

namespace hrimpact {
namespace {

using testing::SimulateDecel;

// Friction parameters must be > 0: 1e-9 N leaves a torque of 1e-11 N m, nothing next to r F.
constexpr PmlaParams kFrictionless{.br = 2.0, .b = 0.01, .Kcoul = 1e-9, .Kvisc = 1e-9, .Kstat = 0};

// After the robot stops at depth h the compression x = h − r sin φ obeys the homogeneous
// equation J x'' + c x' + k x = 0 (k = Kr r², c = br r² + b): its zeros are π/ω_d apart
// and successive maxima shrink by exp(−c/(2J) · 2π/ω_d).
TEST(Pmla, FrictionlessFreeResponseIsTheLinearSpringDamper) {
  const PmlaParams p = kFrictionless;
  SimOptions o;
  o.sampling = Sampling::Grid(1e-4);
  o.rtol = 1e-10;
  // 0.5 mm: φ ≈ h/r = 3 mrad, where sin φ = φ to 1e-6.
  const SimResult res = SimulateDecel(ModelParams(p), 0.5e-3, 3.0, 0.8, o);
  ASSERT_EQ(res.status, SimStatus::kOk) << res.message;
  const double k = p.Kr * p.r * p.r, c = p.br * p.r * p.r + p.b;
  const double wn = std::sqrt(k / p.J), zeta = c / (2 * std::sqrt(k * p.J));
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  std::vector<double> zeros, maxima;
  const auto& s = res.samples;
  for (std::size_t i = 1; i + 1 < s.size(); ++i) {
    if (s[i].t <= res.metrics.t_imp + 1e-3) continue;
    if ((s[i].x > 0) != (s[i + 1].x > 0))
      zeros.push_back(s[i].t + (s[i + 1].t - s[i].t) * s[i].x / (s[i].x - s[i + 1].x));
    if (s[i].x > s[i - 1].x && s[i].x >= s[i + 1].x && s[i].x > 0) maxima.push_back(s[i].x);
  }
  ASSERT_GE(zeros.size(), 8u);
  ASSERT_GE(maxima.size(), 4u);
  const double half_period = std::numbers::pi / wd;
  for (std::size_t i = 1; i < zeros.size(); ++i)
    EXPECT_NEAR(zeros[i] - zeros[i - 1], half_period, 1e-3 * half_period) << "zero " << i;
  const double ratio = std::exp(-c / (2 * p.J) * 2 * half_period);
  for (std::size_t i = 1; i < maxima.size(); ++i)
    EXPECT_NEAR(maxima[i] / maxima[i - 1], ratio, 2e-3) << "maximum " << i;
}

// With the static friction torque far above r F the elbow stays stuck: the tissue takes
// the robot's whole motion, F(t_end) = Kr h, and the impact point never moves.
TEST(Pmla, StuckElbowLeavesTheWholeDepthToTheTissue) {
  const PmlaParams p{.Kcoul = 1e6};
  const double h = 0.02, a = 3.0;
  const SimResult res = SimulateDecel(ModelParams(p), h, a, 0.3);
  ASSERT_EQ(res.status, SimStatus::kOk) << res.message;
  EXPECT_NEAR(res.metrics.final_force, p.Kr * h, 1e-9 * p.Kr * h);
  EXPECT_EQ(res.metrics.max_disp, 0.0);
  EXPECT_EQ(res.metrics.max_rotation, 0.0);
  EXPECT_NEAR(res.metrics.v_init, std::sqrt(2 * a * h), 1e-12);
  for (const Sample& smp : res.samples) EXPECT_EQ(smp.mode1, 0) << "t = " << smp.t;
}

// Damping only dissipates: once at rest the frictionless arm has followed the robot
// (F → 0, the impact point displaced by the depth: x = h − r sin φ = 0).
TEST(Pmla, FrictionlessArmSettlesWhereTheTissueIsRelaxed) {
  PmlaParams p = kFrictionless;
  p.b = 0.5;  // settles within the window
  const double h = 1e-3;
  const SimResult res = SimulateDecel(ModelParams(p), h, 3.0, 3.0);
  ASSERT_EQ(res.status, SimStatus::kOk) << res.message;
  EXPECT_NEAR(res.metrics.final_force, 0.0, 1e-4 * p.Kr * h);
  EXPECT_NEAR(res.metrics.final_disp, h, 1e-4 * h);
}

}  // namespace
}  // namespace hrimpact
