// ISO/TS 15066 data, formulas, verdicts and the limit search (include/hrimpact/iso.hpp).
#include "hrimpact/iso.hpp"

#include <cmath>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "hrimpact/error.hpp"

namespace hrimpact {
namespace {

const IsoData& Bundled() {
  static const IsoData d = LoadIsoData(std::string(HRIMPACT_DATA_DIR) + "/iso15066.toml");
  return d;
}

std::string ErrorOf(std::string_view text) {
  try {
    ParseIsoText(text, "bad.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(IsoData, BundledFileHasTheArmRegions) {
  const IsoData& d = Bundled();
  EXPECT_EQ(d.standard, "ISO/TS 15066:2016");
  EXPECT_NE(d.tables.find("Table A.2"), std::string::npos);
  const BodyRegion& la = d.Region("lower-arm");
  EXPECT_EQ(la.force_qs, 160);
  EXPECT_EQ(la.stiffness, 40000);  // 40 N/mm in the file
  EXPECT_EQ(la.mass, 2);
  EXPECT_EQ(la.ForceLimit(ContactType::kTransient), 320);
  EXPECT_EQ(la.Site("radial-bone").pressure_qs, 190);
  EXPECT_EQ(la.Site("radial-bone").number, 14);
  EXPECT_EQ(la.PressureLimit(ContactType::kTransient, la.Site("arm-nerve")), 360);
  const BodyRegion& ua = d.Region("upper-arm");
  EXPECT_EQ(ua.force_qs, 150);
  EXPECT_EQ(ua.stiffness, 30000);
  EXPECT_EQ(ua.mass, 3);
  EXPECT_EQ(ua.Site("humerus").pressure_qs, 220);
  const BodyRegion& h = d.Region("hand");
  EXPECT_EQ(h.force_qs, 140);
  EXPECT_EQ(h.stiffness, 75000);
  EXPECT_DOUBLE_EQ(h.mass, 0.6);
  EXPECT_EQ(h.Site("forefinger-pad").pressure_qs, 300);
  // The region can be named as in Table A.2 too.
  EXPECT_EQ(&d.Region("upper arm and elbow joint"), &ua);
}

TEST(IsoData, LowestPressureIsTheDefaultSite) {
  const IsoData& d = Bundled();
  EXPECT_EQ(d.Region("lower-arm").Site("").id, "forearm-muscle");  // 180 (first of the ties)
  EXPECT_EQ(d.Region("upper-arm").Site("").id, "deltoid-muscle");  // 190 < 220
  EXPECT_EQ(d.Region("hand").Site("").pressure_qs, 200);
  EXPECT_EQ(d.Region("hand").Site("").id, "thenar-eminence");
}

TEST(IsoData, UnknownRegionAndSiteNameTheChoices) {
  const IsoData& d = Bundled();
  try {
    d.Region("elbow");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--region: unknown body region 'elbow'"), std::string::npos) << m;
    EXPECT_NE(m.find("lower-arm"), std::string::npos) << m;
  }
  try {
    d.Region("lower-arm").Site("humerus");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--site: unknown specific area 'humerus'"), std::string::npos) << m;
    EXPECT_NE(m.find("radial-bone"), std::string::npos) << m;
  }
}

constexpr std::string_view kGood = R"(standard = "ISO/TS 15066:2016"
[region.r]
force_qs = 100
stiffness = 10
mass = 1.0
[[region.r.site]]
id = "a"
pressure_qs = 50
)";

TEST(IsoData, ParserAcceptsAMinimalFile) {
  const IsoData d = ParseIsoText(kGood, "ok.toml");
  ASSERT_EQ(d.regions.size(), 1u);
  EXPECT_EQ(d.regions[0].name, "r");
  EXPECT_EQ(d.regions[0].stiffness, 10000);
  EXPECT_EQ(d.regions[0].Site("").id, "a");
}

TEST(IsoData, ParserErrorsNameFileLineColumn) {
  // Unknown key in a region (line 6).
  std::string t(kGood);
  t.insert(t.find("[[region.r.site]]"), "stifness = 3\n");
  EXPECT_NE(ErrorOf(t).find("bad.toml:6:1: unknown key 'stifness' in [region.r]"), std::string::npos)
      << ErrorOf(t);
  // Bad value (line 3, column 12).
  t = kGood;
  t.replace(t.find("force_qs = 100"), 14, "force_qs = -100");
  EXPECT_NE(ErrorOf(t).find("bad.toml:3:12: force_qs must be a finite number > 0"), std::string::npos)
      << ErrorOf(t);
  // Wrong type.
  t = kGood;
  t.replace(t.find("mass = 1.0"), 10, "mass = \"2 kg\"");
  EXPECT_NE(ErrorOf(t).find("bad.toml:5:8: mass must be a number"), std::string::npos) << ErrorOf(t);
  // Unknown key in a site, unknown top-level key, missing key, malformed TOML.
  t = kGood;
  t += "pressure = 3\n";
  EXPECT_NE(ErrorOf(t).find("bad.toml:9:1: unknown key 'pressure' in [[region.r.site]]"),
            std::string::npos)
      << ErrorOf(t);
  EXPECT_NE(ErrorOf(std::string("colour = 1\n") + std::string(kGood))
                .find("bad.toml:1:1: unknown key 'colour'"),
            std::string::npos);
  t = kGood;
  t.erase(t.find("mass = 1.0\n"), 11);
  EXPECT_NE(ErrorOf(t).find("is missing key 'mass'"), std::string::npos) << ErrorOf(t);
  EXPECT_NE(ErrorOf("standard = \"x\"\n[region.r\n").find("bad.toml:2:"), std::string::npos);
  EXPECT_NE(ErrorOf("standard = \"x\"\n").find("no body regions"), std::string::npos);
  EXPECT_NE(ErrorOf("[region.r]\n").find("missing key 'standard'"), std::string::npos);
}

TEST(IsoData, MissingFileIsAnInputError) {
  EXPECT_THROW(LoadIsoData("/nonexistent/iso.toml"), InputError);
}

// ---------------------------------------------------------------------------- formulas

TEST(IsoSpeed, CheckValuesLowerArmTransient) {
  const BodyRegion& la = Bundled().Region("lower-arm");
  const PermissibleSpeed v10 = IsoSpeed(la, "", ContactType::kTransient, 10, 0, std::nullopt);
  EXPECT_DOUBLE_EQ(v10.robot_effective_mass, 5);
  EXPECT_NEAR(v10.reduced_mass, 1.0 / (0.5 + 0.2), 1e-12);
  EXPECT_NEAR(v10.speed, 1.339, 5e-4);
  EXPECT_EQ(v10.governing, "force");
  EXPECT_NEAR(v10.energy, 1.28, 1e-12);
  const PermissibleSpeed v20 = IsoSpeed(la, "", ContactType::kTransient, 20, 0, std::nullopt);
  EXPECT_NEAR(v20.speed, 1.239, 5e-4);
  // m_R = 20 kg through the payload: M/2 + m_L.
  const PermissibleSpeed v40 = IsoSpeed(la, "", ContactType::kTransient, 20, 10, std::nullopt);
  EXPECT_DOUBLE_EQ(v40.robot_effective_mass, 20);
  EXPECT_NEAR(v40.speed, 1.187, 5e-4);
  const PermissibleSpeed vinf = IsoSpeed(la, "", ContactType::kTransient, 1e12, 0, std::nullopt);
  EXPECT_NEAR(vinf.speed, 1.131, 5e-4);
  // Energy consistency: E = F^2/(2k) = ½ mu v^2 at the permissible speed.
  EXPECT_NEAR(0.5 * v10.reduced_mass * v10.speed * v10.speed, v10.energy, 1e-12);
}

TEST(IsoSpeed, PressureGovernsForSmallAreas) {
  const BodyRegion& la = Bundled().Region("lower-arm");
  const double root = std::sqrt((1.0 / 0.7) * 40000.0);
  const PermissibleSpeed small = IsoSpeed(la, "", ContactType::kTransient, 10, 0, 0.5);
  EXPECT_EQ(small.governing, "pressure");
  EXPECT_NEAR(small.speed, 360 * 0.5 / root, 1e-12);  // 0.753 m/s
  EXPECT_NEAR(small.speed, 0.7530, 1e-4);
  EXPECT_NEAR(small.energy, 180.0 * 180.0 / 80000.0, 1e-12);
  EXPECT_NEAR(small.speed_force, 1.339, 5e-4);
  // At 1 cm^2 the pressure limit (360 N) exceeds the force limit (320 N).
  const PermissibleSpeed big = IsoSpeed(la, "", ContactType::kTransient, 10, 0, 1.0);
  EXPECT_EQ(big.governing, "force");
  EXPECT_NEAR(big.speed, 1.339, 5e-4);
  // A named site with a higher pressure (radial bone 190 -> 380 N/cm^2).
  const PermissibleSpeed radial = IsoSpeed(la, "radial-bone", ContactType::kTransient, 10, 0, 0.5);
  EXPECT_NEAR(radial.speed, 380 * 0.5 / root, 1e-12);
  // Quasi-static: half the limits.
  const PermissibleSpeed qs = IsoSpeed(la, "", ContactType::kQuasiStatic, 10, 0, 0.5);
  EXPECT_NEAR(qs.speed, 180 * 0.5 / root, 1e-12);
  EXPECT_THROW(IsoSpeed(la, "", ContactType::kTransient, 0, 0, std::nullopt), InputError);
  EXPECT_THROW(IsoSpeed(la, "", ContactType::kTransient, 10, -1, std::nullopt), InputError);
  EXPECT_THROW(IsoSpeed(la, "", ContactType::kTransient, 10, 0, 0.0), InputError);
}

TEST(IsoLimit, TransientForceLimitIsTheMinimum) {
  const BodyRegion& ua = Bundled().Region("upper-arm");
  EXPECT_EQ(TransientForceLimit(ua, "", std::nullopt).value, 300);
  EXPECT_EQ(TransientForceLimit(ua, "", std::nullopt).governing, "force");
  const ForceLimit p = TransientForceLimit(ua, "", 0.5);  // 380 N/cm^2 x 0.5 = 190 N
  EXPECT_EQ(p.governing, "pressure");
  EXPECT_DOUBLE_EQ(p.value, 190);
  EXPECT_DOUBLE_EQ(TransientForceLimit(ua, "humerus", 0.5).value, 220);
}

TEST(IsoJudge, MarginsAndVerdict) {
  const BodyRegion& la = Bundled().Region("lower-arm");
  Metrics m;
  m.peak_force = 400;
  m.final_force = 40;
  SafetyVerdict v = Judge(la, m, std::nullopt);
  ASSERT_EQ(v.checks.size(), 2u);
  EXPECT_FALSE(v.pass);
  EXPECT_FALSE(v.checks[0].pass);
  EXPECT_NEAR(v.checks[0].margin, -25.0, 1e-12);  // (320 - 400) / 320
  EXPECT_TRUE(v.checks[1].pass);
  EXPECT_NEAR(v.checks[1].margin, 75.0, 1e-12);  // (160 - 40) / 160
  EXPECT_EQ(v.governing, 0u);
  m.peak_force = 160;
  v = Judge(la, m, 0.25);  // 640 N/cm^2 peak pressure > 360: pressure fails
  ASSERT_EQ(v.checks.size(), 4u);
  EXPECT_TRUE(v.checks[0].pass);
  EXPECT_EQ(v.checks[1].quantity, "transient pressure");
  EXPECT_NEAR(v.checks[1].value, 640, 1e-12);
  EXPECT_FALSE(v.checks[1].pass);
  EXPECT_EQ(v.governing, 1u);
  EXPECT_FALSE(v.pass);
  EXPECT_NEAR(v.checks[3].value, 160, 1e-12);  // clamping pressure 40 / 0.25
  m.peak_force = 100;
  m.final_force = -3;  // pulling: no clamping
  v = Judge(la, m, 1.0);
  EXPECT_TRUE(v.pass);
  EXPECT_EQ(v.checks[2].value, 0);
}

TEST(IsoJudge, SummaryMatchesTheFullVerdict) {
  const BodyRegion& ua = Bundled().Region("upper-arm");
  for (double peak : {50.0, 250.0, 310.0})
    for (double fin : {-2.0, 10.0, 151.0})
      for (std::optional<double> area : {std::optional<double>{}, std::optional<double>(0.5),
                                         std::optional<double>(2.0)}) {
        Metrics m;
        m.peak_force = peak;
        m.final_force = fin;
        const SafetyVerdict v = Judge(ua, m, area, "humerus");
        const VerdictSummary s = JudgeSummary(ua, ua.Site("humerus"), m, area);
        EXPECT_EQ(s.pass, v.pass);
        EXPECT_DOUBLE_EQ(s.margin, v.checks[v.governing].margin);
      }
}

// ------------------------------------------------------------------------ model side

TEST(IsoModel, EffectiveMassPmlaIsJOverR2) {
  ModelParams p(ModelKind::kPmla);
  EXPECT_NEAR(ModelEffectiveMass(p), 0.040 / (0.16 * 0.16), 1e-12);
}

// Independent: numeric Jacobian of Py (eq. 19) and the model's diagonal inertia.
double ChainMass(const HumanParams& p, double phi1, double phi2) {
  const double Rx = -p.l1 * std::cos(p.phi0), Ry = -p.l1 * std::sin(p.phi0);
  auto py = [&](double a, double b) {
    return -std::sin(a) * (Rx + p.r * std::cos(b)) + std::cos(a) * (Ry - p.r * std::sin(b));
  };
  const double h = 1e-6;
  Eigen::RowVector2d jac((py(phi1 + h, phi2) - py(phi1 - h, phi2)) / (2 * h),
                         (py(phi1, phi2 + h) - py(phi1, phi2 - h)) / (2 * h));
  const double j_sh = 0.25 * (p.m1 * p.r1 * p.r1 + p.m2 * p.r2 * p.r2) + p.m1 * p.l1 * p.l1 / 3 +
                      p.m2 * p.l2 * p.l2 / 12 +
                      p.m2 * (p.l1 * p.l1 + p.l2 * p.l2 / 4 - p.l1 * p.l2 * std::cos(p.phi0 + phi2));
  const double j_el = 0.25 * p.m2 * p.r2 * p.r2 + p.m2 * p.l2 * p.l2 / 3;
  Eigen::Matrix2d minv = Eigen::Vector2d(1 / j_sh, 1 / j_el).asDiagonal();
  return 1.0 / (jac * minv * jac.transpose())(0, 0);
}

TEST(IsoModel, EffectiveMassHumanIsTheChainsApparentMass) {
  ModelParams p(ModelKind::kHuman);
  EXPECT_NEAR(ModelEffectiveMass(p), ChainMass(p.human(), 0, 0), 1e-6);
  EXPECT_NEAR(ModelEffectiveMass(p, 0.1, -0.3), ChainMass(p.human(), 0.1, -0.3), 1e-6);
  EXPECT_GT(std::abs(ModelEffectiveMass(p, 0.1, -0.3) - ModelEffectiveMass(p)), 1e-3);
  p.human().phi0 = 2.0;  // another elbow angle at rest: Px != r
  EXPECT_NEAR(ModelEffectiveMass(p), ChainMass(p.human(), 0, 0), 1e-6);
}

TEST(IsoModel, EnergyOfAStuckArmIsSpringPlusDamper) {
  // A PMLA that never breaks away: the tissue takes the whole motion, x = s, and
  // ∫ F s' dt = ½ Kr h^2 + br ∫ s'^2 dt = ½ Kr h^2 + br v0^3 / (3 a).
  PmlaParams pp;
  pp.Kcoul = 1e7;
  const ModelParams p(pp);
  Scenario sc;
  sc.robot = {.depth = 0.02, .decel = 3.0};
  Workspace ws;
  const EnergyResult e = EnergyTransferred(p, sc, {}, ws);
  ASSERT_EQ(e.status, SimStatus::kOk) << e.message;
  const double v0 = sc.robot.ContactSpeed();
  const double expected = 0.5 * pp.Kr * 0.02 * 0.02 + pp.br * v0 * v0 * v0 / (3 * 3.0);
  EXPECT_NEAR(e.work, expected, 1e-6 * expected);
}

TEST(IsoModel, EnergyBalancesThePmlaWorkAndTheTissue) {
  // Default PMLA: robot work = work on the tissue + work on the arm. With the track_energy
  // bookkeeping (work of r F ω) and the small-angle surface speed r cos φ ω ≈ r ω, the two
  // differ only by the tissue's share, which is positive and below the robot's work.
  const ModelParams p(ModelKind::kPmla);
  Scenario sc;
  Workspace ws;
  const EnergyResult e = EnergyTransferred(p, sc, {}, ws);
  ASSERT_EQ(e.status, SimStatus::kOk);
  SimOptions opt;
  opt.track_energy = true;
  opt.store_samples = false;
  const double arm = Simulate(p, sc, opt, ws).metrics.work_robot;
  EXPECT_GT(e.work, arm);
  EXPECT_GT(arm, 0.5 * e.work);
}

TEST(IsoDomain, WarningsForEachLimit) {
  Scenario sc;
  sc.robot = {.depth = 0.03, .decel = 5.0};
  Metrics m;
  m.max_rotation = 0.7;  // < 45 deg = 0.785 rad
  EXPECT_TRUE(DomainWarnings(sc, &m).empty());
  sc.robot = {.depth = 0.031, .decel = 5.5};
  m.max_rotation = 0.8;
  const auto w = DomainWarnings(sc, &m);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_NE(w[0].find("31 mm"), std::string::npos);
  EXPECT_NE(w[1].find("5.5 m/s^2"), std::string::npos);
  EXPECT_NE(w[2].find("45 deg"), std::string::npos);
  EXPECT_EQ(DomainWarnings(sc, nullptr).size(), 2u);
}

// ---------------------------------------------------------------------- limit search

// Independent bisection on the peak force to a tight tolerance.
double Bisect(const ModelParams& p, double decel, double f_lim, double lo, double hi) {
  Workspace ws;
  SimOptions opt;
  opt.store_samples = false;
  Scenario sc;
  sc.robot.decel = decel;
  auto peak = [&](double h) {
    sc.robot.depth = h;
    const SimResult& r = Simulate(p, sc, opt, ws);
    EXPECT_EQ(r.status, SimStatus::kOk);
    return r.metrics.peak_force;
  };
  EXPECT_LT(peak(lo), f_lim);
  EXPECT_GT(peak(hi), f_lim);
  while (hi - lo > 1e-7 * hi) {
    const double mid = 0.5 * (lo + hi);
    (peak(mid) <= f_lim ? lo : hi) = mid;
  }
  return lo;
}

struct LimitCase {
  ModelKind kind;
  double decel;
  double f_lim;
  double Kr;  // 0: default
};

class IsoLimitDepth : public ::testing::TestWithParam<LimitCase> {};

TEST_P(IsoLimitDepth, AgreesWithAnIndependentBisection) {
  const LimitCase c = GetParam();
  ModelParams p(c.kind);
  if (c.Kr > 0) p.Set("Kr", c.Kr);
  Scenario sc;
  sc.robot.decel = c.decel;
  Workspace ws;
  const LimitResult r = LimitDepth(p, sc, c.f_lim, 0.05, {}, ws);
  ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
  ASSERT_TRUE(r.depth.has_value());
  const double ref = Bisect(p, c.decel, c.f_lim, 1e-4, 0.05);
  EXPECT_NEAR(*r.depth, ref, 5e-3 * ref) << "limit " << *r.depth << " vs bisection " << ref;
  EXPECT_NEAR(*r.depth, ref, 1e-3 * ref);  // the search's own tolerance
  EXPECT_LE(r.peak_force, c.f_lim);
  EXPECT_NEAR(*r.speed, std::sqrt(2 * c.decel * *r.depth), 1e-12);
  EXPECT_LT(r.simulations, 40);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, IsoLimitDepth,
    ::testing::Values(LimitCase{ModelKind::kHuman, 5.0, 72.0, 0},     // lower arm, 0.2 cm^2
                      LimitCase{ModelKind::kPmla, 3.0, 40.0, 0},      // pressure-like limit
                      LimitCase{ModelKind::kHuman, 3.0, 150.0, 40000},  // ISO's k
                      LimitCase{ModelKind::kPmla, 5.0, 280.0, 1.5e5}));  // hand, force

TEST(IsoLimitDepthRange, NotReachedGivesNoDepth) {
  const ModelParams p(ModelKind::kPmla);
  Scenario sc;
  sc.robot.decel = 3.0;
  Workspace ws;
  const LimitResult r = LimitDepth(p, sc, 320.0, 0.05, {}, ws);
  EXPECT_EQ(r.status, SimStatus::kOk);
  EXPECT_FALSE(r.depth.has_value());
  EXPECT_FALSE(r.speed.has_value());
  EXPECT_GT(r.peak_force, 10.0);
  EXPECT_LT(r.peak_force, 320.0);
  EXPECT_THROW(LimitDepth(p, sc, 320.0, 0.0, {}, ws), InputError);
}

}  // namespace
}  // namespace hrimpact
