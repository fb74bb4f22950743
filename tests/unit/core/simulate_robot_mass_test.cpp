// A robot with finite effective mass (docs/model.md §11) through Simulate
// (include/hrimpact/core/simulate.hpp): the limits the specification names — a very
// heavy robot is the prescribed motion, the robot's energy balance, a mass on the
// tissue spring of a stuck arm, the reduced mass of a free arm — its monotonicity and
// its checks.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "hrimpact/core/error.hpp"
#include "hrimpact/core/realtime.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact {
namespace {

SimResult RunSim(const ModelParams& p, const Scenario& sc, SimOptions o = {}) {
  SimData d;
  return Simulate(p, sc, o, d);
}

double Rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// A reactive motion that never detects (the robot coasts under F_drive throughout).
RobotMotion Coasting(double v, double mass) {
  RobotMotion m = RobotMotion::Reactive({.speed = v, .detect_force = 1e5, .brake = 5.0});
  m.robot_mass = mass;
  return m;
}

// A PMLA whose elbow never slips (Ns = PL Kcoul (1 + Kstat) = 300 N m) and whose tissue
// is a pure spring (br = 0).
PmlaParams StuckUndamped() { return {.br = 0.0, .Kcoul = 1e4}; }

struct HeavyCase {
  ModelKind model;
  ContactLaw law;
  MotionKind motion;
};

class HeavyRobot : public testing::TestWithParam<HeavyCase> {};

// m_R = 1e9 kg: the arm's force (< 100 N) changes s'' by < 1e-7 m/s², so every figure is
// the prescribed motion's to 1e-6.
TEST_P(HeavyRobot, IsThePrescribedMotion) {
  const HeavyCase c = GetParam();
  const ModelParams p(c.model, c.law);
  Scenario sc;
  sc.t_end = 0.3;
  if (c.motion == MotionKind::kReactive)
    sc.robot =
        RobotMotion::Reactive({.speed = 0.25, .detect_force = 20, .latency = 0.01, .brake = 4});
  const SimResult pres = RunSim(p, sc);
  sc.robot.robot_mass = 1e9;
  const SimResult body = RunSim(p, sc);
  ASSERT_EQ(pres.status, SimStatus::kOk) << pres.message;
  ASSERT_EQ(body.status, SimStatus::kOk) << body.message;
  const Metrics &a = body.metrics, &b = pres.metrics;
  EXPECT_LT(Rel(a.peak_force, b.peak_force), 1e-6);
  EXPECT_LT(Rel(a.t_peak_force, b.t_peak_force), 1e-6);
  EXPECT_LT(Rel(a.max_disp, b.max_disp), 1e-6);
  EXPECT_LT(Rel(a.stop_depth, b.stop_depth), 1e-6);
  EXPECT_LT(Rel(a.reached_depth, b.reached_depth), 1e-6);
  ASSERT_TRUE(a.t_stop && b.t_stop);
  EXPECT_LT(Rel(*a.t_stop, *b.t_stop), 1e-6);
  EXPECT_EQ(a.robot_mass, 1e9);
  EXPECT_TRUE(std::isinf(b.robot_mass));
  // The samples carry the robot's own s and s'.
  ASSERT_EQ(body.samples.size(), pres.samples.size());
  for (std::size_t i = 0; i < body.samples.size(); i += 25) {
    EXPECT_NEAR(body.samples[i].s, pres.samples[i].s, 1e-6 * b.stop_depth) << i;
    EXPECT_NEAR(body.samples[i].sdot, pres.samples[i].sdot, 1e-6 * b.v_init) << i;
    EXPECT_NEAR(body.samples[i].force, pres.samples[i].force, 1e-6 * b.peak_force) << i;
  }
}

std::string HeavyName(const testing::TestParamInfo<HeavyCase>& i) {
  std::string s = std::string(ModelName(i.param.model)) + "_" +
                  std::string(MotionKindName(i.param.motion)) + "_" +
                  std::string(ContactLawName(i.param.law));
  for (char& ch : s)
    if (ch == '-') ch = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(
    ModelsLawsMotions, HeavyRobot,
    testing::Values(HeavyCase{ModelKind::kPmla, ContactLaw::kKelvinVoigt, MotionKind::kDecel},
                    HeavyCase{ModelKind::kPmla, ContactLaw::kKelvinVoigt, MotionKind::kReactive},
                    HeavyCase{ModelKind::kPmla, ContactLaw::kHuntCrossley, MotionKind::kDecel},
                    HeavyCase{ModelKind::kHuman, ContactLaw::kKelvinVoigt, MotionKind::kDecel},
                    HeavyCase{ModelKind::kHuman, ContactLaw::kHuntCrossley, MotionKind::kReactive}),
    HeavyName);

// ½ m_R v² + ∫F_c ds = ∫F ds + ½ m_R s'² at every sample time (each a window's end):
// the force that slows the robot is the force on the arm.
TEST(RobotMass, EnergyBalanceHoldsAtEverySample) {
  const double m = 8.0, v = 0.3;
  for (ContactLaw law : {ContactLaw::kKelvinVoigt, ContactLaw::kHuntCrossley}) {
    Scenario sc;
    sc.robot =
        RobotMotion::Reactive({.speed = v, .detect_force = 15, .latency = 0.005, .brake = 5});
    sc.robot.robot_mass = m;
    sc.robot.drive_force = 4.0;
    SimOptions o;
    o.track_energy = true;
    o.sampling = Sampling::None();
    const double e0 = 0.5 * m * v * v;
    int checked = 0;
    for (double t_end = 0.002; t_end < 0.2; t_end += 0.004) {
      sc.t_end = t_end;
      const SimResult r = RunSim(ModelParams(ModelKind::kPmla, law), sc, o);
      ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
      const Metrics& x = r.metrics;
      EXPECT_NEAR(e0 + x.work_controller, x.work_contact + x.robot_kinetic, 1e-6 * e0)
          << ContactLawName(law) << " t = " << t_end;
      ++checked;
    }
    EXPECT_GT(checked, 40);
  }
}

// A stuck arm and an undamped tissue: before braking the robot is a mass on the spring
// Kr, F = Kr (v/ω) sin ωt with ω = sqrt(Kr/m_R): ISO/TS 15066 A.3's transient formula.
TEST(RobotMass, StuckArmIsAMassOnTheTissueSpring) {
  const PmlaParams p = StuckUndamped();
  for (double m : {2.0, 10.0, 40.0}) {
    Scenario sc;
    sc.robot = Coasting(0.3, m);
    sc.t_end = 0.5;
    const SimResult r = RunSim(ModelParams(p), sc);
    ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
    EXPECT_EQ(r.metrics.max_rotation, 0.0) << "the elbow must stay stuck";
    const double f_peak = 0.3 * std::sqrt(p.Kr * m);
    const double t_peak = std::numbers::pi / 2 * std::sqrt(m / p.Kr);
    EXPECT_LT(Rel(r.metrics.peak_force, f_peak), 1e-6) << m;
    EXPECT_LT(Rel(r.metrics.t_peak_force, t_peak), 1e-6) << m;
    EXPECT_NEAR(r.metrics.robot_speed_at_peak, 0.0, 1e-6 * 0.3);
  }
}

// A free, frictionless PMLA at small angles: the arm's mass at the impact point is
// m_H = J / r², and the peak force that of the reduced mass μ = 1/(1/m_R + 1/m_H).
TEST(RobotMass, FreeArmGivesTheReducedMassAtSmallAngles) {
  const PmlaParams p{.br = 0.0, .b = 1e-9, .PL = 1e-9, .Kvisc = 1e-9, .Kstat = 0};
  const double m_h = p.J / (p.r * p.r);
  for (double m : {0.5, 2.0, 8.0}) {
    Scenario sc;
    sc.robot = Coasting(0.05, m);
    sc.t_end = 0.2;
    const SimResult r = RunSim(ModelParams(p), sc);
    ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
    ASSERT_LT(r.metrics.max_rotation, 0.1);
    const double mu = 1 / (1 / m + 1 / m_h);
    EXPECT_LT(Rel(r.metrics.peak_force, 0.05 * std::sqrt(p.Kr * mu)), 0.02) << m;
  }
}

// A heavier robot or a faster contact never lowers the peak force (the prescribed robot,
// m_R = inf, is the heaviest).
TEST(RobotMass, PeakForceRisesWithMassAndSpeed) {
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    std::vector<double> prev_by_mass;
    for (double v : {0.1, 0.2, 0.3}) {
      double prev = 0;
      std::vector<double> by_mass;
      for (double m : {2.0, 5.0, 10.0, 20.0, std::numeric_limits<double>::infinity()}) {
        Scenario sc;
        sc.robot =
            RobotMotion::Reactive({.speed = v, .detect_force = 30, .latency = 0.01, .brake = 5});
        sc.robot.robot_mass = m;
        const SimResult r = RunSim(ModelParams(kind), sc);
        ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
        EXPECT_GE(r.metrics.peak_force, prev) << ModelName(kind) << " v " << v << " m " << m;
        prev = r.metrics.peak_force;
        by_mass.push_back(prev);
      }
      for (std::size_t i = 0; i < prev_by_mass.size(); ++i)
        EXPECT_GE(by_mass[i], prev_by_mass[i]) << ModelName(kind) << " v " << v << " #" << i;
      prev_by_mass = by_mass;
    }
  }
}

// decel with a finite mass brakes at a from t = 0; the arm slows it more, so it stops
// sooner and shallower than the unloaded robot, and its samples say so (s' column).
TEST(RobotMass, DecelStopsShortOfTheUnloadedDepth) {
  Scenario sc;
  sc.robot = RobotMotion::Decel(0.02, 3.0);
  sc.robot.robot_mass = 10.0;
  const SimResult r = RunSim(ModelParams(ModelKind::kPmla), sc);
  ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
  const Metrics& m = r.metrics;
  ASSERT_TRUE(m.t_stop);
  EXPECT_LT(*m.t_stop, sc.robot.StopTime());
  EXPECT_EQ(m.t_imp, *m.t_stop);
  EXPECT_LT(m.stop_depth, 0.02);
  EXPECT_GT(m.stop_depth, 0.005);
  EXPECT_EQ(m.reached_depth, m.stop_depth);
  ASSERT_TRUE(m.t_react);
  EXPECT_EQ(*m.t_react, 0.0);
  EXPECT_GT(m.robot_speed_at_peak, 0.0);
  EXPECT_LT(m.robot_speed_at_peak, m.v_init);
  int stops = 0;
  for (const Event& e : r.events) stops += e.kind == Event::Kind::kRobotStop;
  EXPECT_EQ(stops, 1);
  for (const Sample& s : r.samples) {
    if (s.t >= *m.t_stop) {
      EXPECT_EQ(s.sdot, 0.0) << s.t;
      EXPECT_EQ(s.s, m.stop_depth) << s.t;
    } else {
      EXPECT_GT(s.sdot, 0.0) << s.t;
    }
  }
}

// A coasting robot (F_drive = 0) that the arm stops before any reaction turns back
// freely (no event); with unilateral contact it separates and moves away. Its depth
// reached is the turn's, and as it never stopped, the stop depth is that depth too.
TEST(RobotMass, CoastingRobotTurnsBackWithoutAnEvent) {
  Scenario sc;
  sc.robot = Coasting(0.2, 5.0);
  sc.contact = Contact::kUnilateral;
  sc.t_end = 0.3;
  const SimResult r = RunSim(ModelParams(StuckUndamped()), sc);
  ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
  const PmlaParams p = StuckUndamped();
  const double depth = 0.2 * std::sqrt(5.0 / p.Kr);  // v / ω of the mass on the spring
  EXPECT_LT(Rel(r.metrics.reached_depth, depth), 1e-6);
  EXPECT_EQ(r.metrics.stop_depth, r.metrics.reached_depth);
  EXPECT_FALSE(r.metrics.t_stop);
  EXPECT_FALSE(r.metrics.t_detect);
  for (const Event& e : r.events)
    EXPECT_TRUE(e.kind == Event::Kind::kContactLost || e.kind == Event::Kind::kContactRegained)
        << EventKindName(e.kind);
  // The spring gives back all it took: the robot leaves at -v.
  EXPECT_NEAR(r.samples.back().sdot, -0.2, 1e-6 * 0.2);
  EXPECT_LT(r.samples.back().s, 0.0);
}

// With F_drive the controller keeps pushing in phase A: a deeper impact than coasting.
TEST(RobotMass, DriveForcePushesDeeper) {
  Scenario sc;
  sc.robot = Coasting(0.2, 5.0);
  sc.t_end = 0.2;
  const SimResult coast = RunSim(ModelParams(ModelKind::kPmla), sc);
  sc.robot.drive_force = 20.0;
  const SimResult drive = RunSim(ModelParams(ModelKind::kPmla), sc);
  ASSERT_EQ(coast.status, SimStatus::kOk) << coast.message;
  ASSERT_EQ(drive.status, SimStatus::kOk) << drive.message;
  EXPECT_GT(drive.metrics.peak_force, coast.metrics.peak_force);
  EXPECT_GT(drive.metrics.reached_depth, coast.metrics.reached_depth);
}

// The checks name the field: a mass <= 0 or NaN, a mass on a profile or a retracting
// motion, a drive force without a mass; a session refuses a finite mass.
TEST(RobotMass, BadValuesNameTheField) {
  auto why = [](RobotMotion m) {
    Scenario sc;
    sc.robot = std::move(m);
    return ValidateScenario(sc);
  };
  for (double bad : {0.0, -1.0, std::nan("")}) {
    RobotMotion m;
    m.robot_mass = bad;
    EXPECT_NE(why(m).find("robot_mass must be > 0"), std::string::npos) << bad;
  }
  RobotMotion prof = RobotMotion::Profile(MakeProfileKnots({0, 0.1}, {0, 0.01}));
  prof.robot_mass = 10;
  EXPECT_NE(why(prof).find("robot_mass: a profile motion is prescribed"), std::string::npos);
  RobotMotion ret = RobotMotion::Reactive({.after = AfterStop::kRetract});
  ret.robot_mass = 10;
  EXPECT_NE(why(ret).find("robot_mass:"), std::string::npos) << why(ret);
  RobotMotion drive;
  drive.drive_force = 5;
  EXPECT_NE(why(drive).find("drive_force needs a finite robot_mass"), std::string::npos);
  drive.robot_mass = 10;
  EXPECT_EQ(why(drive), "");
  drive.drive_force = -1;
  EXPECT_NE(why(drive).find("drive_force must be"), std::string::npos);

  Scenario sc;
  sc.robot.robot_mass = -3;
  const SimResult r = RunSim(ModelParams(ModelKind::kHuman), sc);
  EXPECT_EQ(r.status, SimStatus::kInvalidInput);
  EXPECT_NE(r.message.find("robot_mass"), std::string::npos);

  RealtimeConfig cfg;
  cfg.motion.robot_mass = 10;
  try {
    RealtimeSession s(cfg);
    ADD_FAILURE() << "a session took a finite robot mass";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot_mass"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hrimpact
