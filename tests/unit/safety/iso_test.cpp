// ISO/TS 15066 data, formulas, verdicts and the limit search (include/hrimpact/safety/iso.hpp).
#include "hrimpact/safety/iso.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "hrimpact/util/error.hpp"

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
  EXPECT_EQ(h.Site("forefinger-pad-dominant").pressure_qs, 300);
  EXPECT_EQ(h.Site("forefinger-pad-non-dominant").pressure_qs, 270);
  // The region can be named as in Table A.2 too.
  EXPECT_EQ(&d.Region("upper arm and elbow joint"), &ua);
}

TEST(IsoData, BundledFileHasAllOfTablesA2AndA3) {
  const IsoData& d = Bundled();
  ASSERT_EQ(d.regions.size(), 12u);
  std::size_t sites = 0;
  for (const auto& r : d.regions) {
    sites += r.sites.size();
    EXPECT_EQ(r.edition, "ISO/TS 15066:2016") << r.id;
    for (const auto& s : r.sites) EXPECT_TRUE(s.number.has_value()) << s.id;
  }
  EXPECT_EQ(sites, 29u);
  EXPECT_NE(d.also_in.find("ISO 10218-2:2025"), std::string::npos);
  EXPECT_GE(d.sources.size(), 3u);
  for (const auto& src : d.sources) EXPECT_EQ(src.find('/'), std::string::npos) << src;
  // Spot checks against Table A.2/A.3, one per region.
  EXPECT_EQ(d.Region("skull-forehead").Site("temple").pressure_qs, 110);
  EXPECT_EQ(d.Region("face").force_qs, 65);
  EXPECT_EQ(d.Region("neck").Site("seventh-neck-muscle").number, 5);
  EXPECT_EQ(d.Region("back-shoulders").force_qs, 210);
  EXPECT_EQ(d.Region("chest").Site("sternum").pressure_qs, 120);
  EXPECT_EQ(d.Region("abdomen").stiffness, 10000);
  EXPECT_EQ(d.Region("pelvis").mass, 40);
  EXPECT_EQ(d.Region("thighs-knees").Site("kneecap").pressure_qs, 220);
  EXPECT_EQ(d.Region("lower-legs").Site("calf-muscle").number, 29);
  EXPECT_EQ(d.Region("lower-legs").stiffness, 60000);
  const BodyRegion& hand = d.Region("hand");
  EXPECT_EQ(hand.Site("forefinger-end-joint-non-dominant").pressure_qs, 220);
  EXPECT_EQ(hand.Site("back-of-hand-non-dominant").number, 25);
  EXPECT_FALSE(d.Region("skull-forehead").transient_allowed);
  EXPECT_FALSE(d.Region("face").transient_allowed);
  EXPECT_TRUE(d.Region("neck").transient_allowed);
}

TEST(IsoSpeed, EveryRegionHasOneAndSkullAndFaceRefuseTransient) {
  for (const auto& r : Bundled().regions) {
    const PermissibleSpeed qs = IsoSpeed(r, "", ContactType::kQuasiStatic, 10, 0, 1.0);
    EXPECT_GT(qs.speed, 0) << r.id;
    EXPECT_NEAR(qs.speed_force, r.force_qs / std::sqrt(qs.reduced_mass * r.stiffness), 1e-12);
    if (r.transient_allowed) {
      EXPECT_NEAR(IsoSpeed(r, "", ContactType::kTransient, 10, 0, std::nullopt).speed,
                  2 * r.force_qs / std::sqrt(ReducedMass(r.mass, 5) * r.stiffness), 1e-12);
      continue;
    }
    try {
      IsoSpeed(r, "", ContactType::kTransient, 10, 0, std::nullopt);
      ADD_FAILURE() << r.id << ": transient speed given";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("transient contact with the"), std::string::npos);
      EXPECT_NE(std::string(e.what()).find("not permitted"), std::string::npos);
    }
    EXPECT_THROW(TransientForceLimit(r, "", std::nullopt), InputError);
    EXPECT_THROW(r.ForceLimit(ContactType::kTransient), InputError);
  }
}

TEST(IsoData, LowestPressureIsTheDefaultSite) {
  const IsoData& d = Bundled();
  EXPECT_EQ(d.Region("lower-arm").Site("").id, "forearm-muscle");  // 180 (first of the ties)
  EXPECT_EQ(d.Region("upper-arm").Site("").id, "deltoid-muscle");  // 190 < 220
  EXPECT_EQ(d.Region("hand").Site("").pressure_qs, 190);
  EXPECT_EQ(d.Region("hand").Site("").id, "back-of-hand-non-dominant");
}

TEST(IsoData, UnknownRegionAndSiteNameTheChoices) {
  const IsoData& d = Bundled();
  try {
    d.Region("elbow");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("region: unknown body region 'elbow'"), std::string::npos) << m;
    EXPECT_NE(m.find("lower-arm"), std::string::npos) << m;
  }
  try {
    d.Region("lower-arm").Site("humerus");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("site: unknown specific area 'humerus'"), std::string::npos) << m;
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
  EXPECT_NE(ErrorOf(t).find("bad.toml:6:1: unknown key 'stifness' in [region.r]"),
            std::string::npos)
      << ErrorOf(t);
  // Bad value (line 3, column 12).
  t = kGood;
  t.replace(t.find("force_qs = 100"), 14, "force_qs = -100");
  EXPECT_NE(ErrorOf(t).find("bad.toml:3:12: force_qs must be a finite number > 0"),
            std::string::npos)
      << ErrorOf(t);
  // Wrong type.
  t = kGood;
  t.replace(t.find("mass = 1.0"), 10, "mass = \"2 kg\"");
  EXPECT_NE(ErrorOf(t).find("bad.toml:5:8: mass must be a number"), std::string::npos)
      << ErrorOf(t);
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
  const double j_sh =
      0.25 * (p.m1 * p.r1 * p.r1 + p.m2 * p.r2 * p.r2) + p.m1 * p.l1 * p.l1 / 3 +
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
  SimData ws;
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
  SimData ws;
  const EnergyResult e = EnergyTransferred(p, sc, {}, ws);
  ASSERT_EQ(e.status, SimStatus::kOk);
  SimOptions opt;
  opt.track_energy = true;
  opt.sampling = Sampling::None();
  const double arm = Simulate(p, sc, opt, ws).metrics.work_robot;
  EXPECT_GT(e.work, arm);
  EXPECT_GT(arm, 0.5 * e.work);
}

}  // namespace
}  // namespace hrimpact
