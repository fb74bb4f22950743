// Core simulation: docs/model.md §8 conformance, analytic limits, energy balance, event timing,
// tolerance convergence, agreement with the independent reference (tools/reference).
#include "hrimpact/core/simulate.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace hrimpact {
namespace {

Scenario MakeScenario(double h, double a, Contact c = Contact::kBilateral, double t_end = 0.5) {
  Scenario sc;
  sc.robot.depth = h;
  sc.robot.decel = a;
  sc.contact = c;
  sc.t_end = t_end;
  return sc;
}

void ExpectRel(double value, double expected, double rel, const char* what) {
  EXPECT_LE(std::abs(value - expected), rel * std::abs(expected))
      << what << ": got " << value << ", expected " << expected;
}

// docs/model.md §8, to 0.05 %: peak F [N], its time [ms], max disp [mm], peak vel [m/s],
// F(t_end) [N].
struct ConformanceCase {
  ModelParams params;
  std::array<double, 5> want;
};
// gtest prints a parameter it cannot format as its raw bytes (padding included), which
// would put changing bytes into the ctest names.
void PrintTo(const ConformanceCase& c, std::ostream* os) { *os << ModelName(c.params.kind()); }
class Conformance : public testing::TestWithParam<ConformanceCase> {};
TEST_P(Conformance, H20A3) {
  SimData data;
  const Model model(GetParam().params);
  const auto& r = Simulate(model, MakeScenario(0.020, 3.0), {}, data);
  ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
  const Metrics& m = r.metrics;
  const std::array<double, 5> got{m.peak_force, m.t_peak_force * 1e3, m.max_disp * 1e3, m.peak_vel,
                                  m.final_force};
  const char* what[] = {"peak F", "t of peak", "max disp", "peak vel", "F(t_end)"};
  for (std::size_t i = 0; i < got.size(); ++i) ExpectRel(got[i], GetParam().want[i], 5e-4, what[i]);
}
INSTANTIATE_TEST_SUITE_P(Models, Conformance,
                         testing::Values(ConformanceCase{ModelParams(PmlaParams{}),
                                                         {35.656, 27.66, 20.170, 0.39887, -0.8507}},
                                         ConformanceCase{ModelParams(HumanParams{}),
                                                         {50.800, 28.10, 19.886, 0.33888, 1.0484}}),
                         [](const testing::TestParamInfo<ConformanceCase>& i) {
                           return std::string(ModelName(i.param.params.kind()));
                         });

// Kinematics (docs/model.md §1): s(t_imp) = h, s'(t_imp) = 0, v_init = sqrt(2ah).
TEST(Robot, StopsAtDepth) {
  for (double h : {0.005, 0.02, 0.03}) {
    for (double a : {1.0, 3.0, 5.0}) {
      const RobotMotion m = RobotMotion::Decel(h, a);
      const double ti = m.StopTime();
      EXPECT_NEAR(m.Position(ti), h, 1e-15);
      EXPECT_EQ(m.Speed(ti), 0.0);
      EXPECT_NEAR(m.ContactSpeed() * ti - 0.5 * a * ti * ti, h, 1e-15);
      EXPECT_NEAR(m.Speed(ti * (1 - 1e-9)), a * ti * 1e-9, 1e-12);
      EXPECT_DOUBLE_EQ(m.ContactSpeed(), std::sqrt(2 * a * h));
      EXPECT_EQ(m.Position(2 * ti), h);
    }
  }
}

TEST(Robot, SimulationRecordsStopEvent) {
  SimData ws;
  const auto sc = MakeScenario(0.01, 2.0);
  const auto& r = Simulate(ModelParams(PmlaParams{}), sc, {}, ws);
  ASSERT_EQ(r.status, SimStatus::kOk);
  int stops = 0;
  for (const auto& e : r.events)
    if (e.kind == Event::Kind::kRobotStop) {
      ++stops;
      EXPECT_NEAR(e.t, sc.robot.StopTime(), 1e-12);
    }
  EXPECT_EQ(stops, 1);
  for (const auto& s : r.samples) EXPECT_NEAR(s.s, sc.robot.Position(s.t), 1e-15);
}

// A stuck arm never moves (no joint, no displacement) and F follows Kr s + br s' exactly.
void ExpectStuckFollowsRobot(const SimResult& r, const Scenario& sc, double Kr, double br) {
  ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
  ASSERT_GT(r.samples.size(), 400u);
  for (const auto& s : r.samples) {
    EXPECT_EQ(s.phi1, 0.0);
    EXPECT_EQ(s.omega1, 0.0);
    EXPECT_EQ(s.phi2, 0.0);
    EXPECT_EQ(s.disp, 0.0);
    EXPECT_EQ(s.mode1, 0);
    const double f = Kr * sc.robot.Position(s.t) + br * sc.robot.Speed(s.t);
    EXPECT_NEAR(s.force, f, 1e-12 * std::max(1.0, std::abs(f)));
  }
}

TEST(Analytic, StuckPmlaFollowsRobot) {
  PmlaParams p;
  p.Kcoul = 1e9;
  SimData ws;
  const auto sc = MakeScenario(0.03, 2.0);
  const auto& r = Simulate(ModelParams(p), sc, {}, ws);
  ExpectStuckFollowsRobot(r, sc, p.Kr, p.br);
  // Continuous peak = analytic maximum of Kr s + br s' (at s' = 0 side or interior).
  // d/dt (Kr s + br s') = Kr s' - br a = 0 at s' = br a / Kr.
  const double a = sc.robot.decel, v0 = sc.robot.ContactSpeed();
  const double t_star = (v0 - p.br * a / p.Kr) / a;
  const double f_star = p.Kr * sc.robot.Position(t_star) + p.br * sc.robot.Speed(t_star);
  EXPECT_NEAR(r.metrics.peak_force, f_star, 1e-9 * f_star);
  EXPECT_NEAR(r.metrics.t_peak_force, t_star, 1e-9);
  EXPECT_EQ(r.metrics.max_disp, 0.0);
}

TEST(Analytic, StuckHumanFollowsRobot) {
  HumanParams p;
  p.K1 = 1e9;
  p.K2 = 1e9;
  SimData ws;
  const auto sc = MakeScenario(0.02, 3.0);
  ExpectStuckFollowsRobot(Simulate(ModelParams(p), sc, {}, ws), sc, p.Kr, p.br);
}

// Zero friction and damping: the PMLA's small-angle motion is the forced oscillator
// (J/r²) y'' + Kr y = Kr s(t), y = r φ, y(0) = y'(0) = 0, with the closed form below.
TEST(Analytic, FrictionlessPmlaIsForcedOscillator) {
  PmlaParams p;
  p.br = 1e-12;
  p.b = 1e-12;
  p.Kcoul = 1e-12;
  p.Kvisc = 1e-12;
  p.Kstat = 0;
  const double h = 2e-5, a = 2.0;  // tiny depth: φ ~ 2.5e-4 rad, sin φ = φ to 1e-8
  const auto sc = MakeScenario(h, a, Contact::kBilateral, 0.3);
  SimOptions opt;
  opt.rtol = 1e-10;
  opt.sampling = Sampling::Grid(1e-4);
  SimData ws;
  const auto& r = Simulate(ModelParams(p), sc, opt, ws);
  ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
  const double w = std::sqrt(p.Kr * p.r * p.r / p.J);
  const double v0 = sc.robot.ContactSpeed(), ti = sc.robot.StopTime();
  auto before = [&](double t, double& y, double& yd) {
    y = v0 * t - 0.5 * a * t * t + a / (w * w) - a / (w * w) * std::cos(w * t) -
        v0 / w * std::sin(w * t);
    yd = v0 - a * t + a / w * std::sin(w * t) - v0 * std::cos(w * t);
  };
  double yi, ydi;
  before(ti, yi, ydi);
  double max_err = 0;
  for (const auto& s : r.samples) {
    double y, yd;
    if (s.t < ti) {
      before(s.t, y, yd);
    } else {
      const double tau = s.t - ti;
      y = h + (yi - h) * std::cos(w * tau) + ydi / w * std::sin(w * tau);
    }
    max_err = std::max(max_err, std::abs(p.r * s.phi1 - y));
  }
  EXPECT_LT(max_err, 1e-6 * h) << "max |r φ - y| = " << max_err;
  EXPECT_GT(r.metrics.max_disp, 1.5 * h);  // it really oscillates (overshoot ~2h)
}

// Energy balance (PMLA): ∫ r F ω dt = ½ J ω² + ∫ b ω² dt + ∫ N ω dt, to 1e-6 relative.
TEST(Energy, PmlaBalanceHolds) {
  struct Case {
    double h, a;
    Contact c;
    double br;
  };
  for (const Case& k :
       {Case{0.02, 3.0, Contact::kBilateral, 20}, Case{0.005, 1.0, Contact::kBilateral, 20},
        Case{0.03, 5.0, Contact::kUnilateral, 20}, Case{0.03, 5.0, Contact::kBilateral, 200}}) {
    PmlaParams p;
    p.br = k.br;
    SimOptions opt;
    opt.track_energy = true;
    opt.sampling = Sampling::None();
    opt.rtol = 1e-10;
    SimData ws;
    const auto& r = Simulate(ModelParams(p), MakeScenario(k.h, k.a, k.c, 0.3), opt, ws);
    ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
    const Metrics& m = r.metrics;
    ASSERT_GT(m.work_robot, 1e-3);
    const double out = m.kinetic + m.dissipated_damper + m.dissipated_friction;
    EXPECT_NEAR(m.work_robot, out, 1e-6 * m.work_robot)
        << "h=" << k.h << " a=" << k.a << " W=" << m.work_robot << " out=" << out;
    EXPECT_GT(m.dissipated_friction, 0.0);
    EXPECT_GT(m.dissipated_damper, 0.0);
  }
}

// Event timing: the first stick→slip time against a bisection on the analytic force
// (while the elbow sticks φ = 0, so r F(t) = r (Kr s(t) + br s'(t)) exactly).
TEST(Events, StickToSlipTimeMatchesBisection) {
  for (double a : {1.0, 3.0, 5.0}) {
    PmlaParams p;
    const auto sc = MakeScenario(0.02, a);
    SimData ws;
    const auto& r = Simulate(ModelParams(p), sc, {}, ws);
    ASSERT_EQ(r.status, SimStatus::kOk);
    ASSERT_FALSE(r.events.empty());
    const Event& e = r.events.front();
    ASSERT_EQ(e.kind, Event::Kind::kStickToSlip);
    const double Ns = p.PL * p.Kcoul * (1 + p.Kstat);
    auto g = [&](double t) {
      return p.r * (p.Kr * sc.robot.Position(t) + p.br * sc.robot.Speed(t)) - Ns;
    };
    double lo = 0, hi = sc.robot.StopTime();
    ASSERT_LT(g(lo), 0);
    ASSERT_GT(g(hi), 0);
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (g(mid) < 0 ? lo : hi) = mid;
    }
    EXPECT_NEAR(e.t, hi, 1e-9) << "a = " << a;
  }
}

// Every slip→stick event has ω = 0 and a torque inside the static limit right after.
TEST(Events, SlipToStickIsConsistent) {
  PmlaParams p;
  SimData ws;
  SimOptions opt;
  opt.sampling = Sampling::Grid(1e-5);
  const auto& r = Simulate(ModelParams(p), MakeScenario(0.03, 2.0), opt, ws);
  ASSERT_EQ(r.status, SimStatus::kOk);
  int sticks = 0;
  for (const auto& e : r.events) sticks += e.kind == Event::Kind::kSlipToStick;
  EXPECT_GE(sticks, 1);
  // Samples in stick mode have ω exactly 0 (no chattering, no tiny drift).
  for (const auto& s : r.samples)
    if (s.mode1 == 0) EXPECT_EQ(s.omega1, 0.0);
  EXPECT_LT(r.metrics.switches, 20);
}

// Halving rtol changes the peak force by less than the tolerance.
TEST(Convergence, HalvingRtol) {
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    for (double rtol : {1e-6, 1e-8, 1e-10}) {
      SimOptions o1, o2;
      o1.rtol = rtol;
      o2.rtol = rtol / 2;
      o1.sampling = o2.sampling = Sampling::None();
      SimData ws;
      const double f1 =
          Simulate(ModelParams(kind), MakeScenario(0.02, 3.0), o1, ws).metrics.peak_force;
      const double f2 =
          Simulate(ModelParams(kind), MakeScenario(0.02, 3.0), o2, ws).metrics.peak_force;
      EXPECT_LT(std::abs(f1 - f2), rtol * std::abs(f2)) << ModelName(kind) << " rtol " << rtol;
    }
  }
}

// Metrics come from the continuous solution: they do not depend on the output rate, and
// the peak is never below any sample.
TEST(Metrics, IndependentOfOutputRate) {
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    SimOptions coarse, fine, none;
    coarse.sampling = Sampling::Grid(2e-2);
    fine.sampling = Sampling::Grid(1e-5);
    none.sampling = Sampling::None();
    SimData w1, w2, w3;
    const auto sc = MakeScenario(0.025, 4.0, Contact::kUnilateral);
    const auto& a = Simulate(ModelParams(kind), sc, coarse, w1);
    const auto& b = Simulate(ModelParams(kind), sc, fine, w2);
    const auto& c = Simulate(ModelParams(kind), sc, none, w3);
    EXPECT_EQ(a.metrics.peak_force, b.metrics.peak_force);
    EXPECT_EQ(a.metrics.max_disp, c.metrics.max_disp);
    EXPECT_EQ(a.metrics.peak_vel, c.metrics.peak_vel);
    EXPECT_EQ(a.metrics.steps, b.metrics.steps);
    double max_sample = -1e300;
    for (const auto& s : b.samples) max_sample = std::max(max_sample, s.force);
    EXPECT_GE(a.metrics.peak_force, max_sample - 1e-9);
    EXPECT_LT(a.metrics.peak_force - max_sample, 1e-3);  // 10 µs samples nearly touch it
    EXPECT_TRUE(c.samples.empty());
    ASSERT_FALSE(b.samples.empty());
    EXPECT_DOUBLE_EQ(b.samples.back().t, sc.t_end);
  }
}

// Unilateral contact: the force is never negative; contact losses are located events.
TEST(Contact, UnilateralNeverPulls) {
  PmlaParams p;
  p.Kcoul = 20;  // a loosely held arm swings away from the robot and loses contact
  SimData ws;
  SimOptions opt;
  opt.sampling = Sampling::Grid(1e-4);
  const auto& r = Simulate(ModelParams(p), MakeScenario(0.03, 5.0, Contact::kUnilateral), opt, ws);
  ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
  int lost = 0;
  for (const auto& e : r.events) lost += e.kind == Event::Kind::kContactLost;
  EXPECT_GE(lost, 1);
  for (const auto& s : r.samples) EXPECT_GE(s.force, 0.0);
  // Bilateral in the same scenario pulls (negative force) at some point.
  const auto& rb = Simulate(ModelParams(p), MakeScenario(0.03, 5.0, Contact::kBilateral), opt, ws);
  double fmin = 1e300;
  for (const auto& s : rb.samples) fmin = std::min(fmin, s.force);
  EXPECT_LT(fmin, 0.0);
}

// Found by a 20 000-scenario random sweep: after the robot stops, the arm moves back
// towards it and the contact force dips below zero for 2 ms — inside one 4.6 ms step
// whose ends both have F > 0, so the sign test at the step's ends missed the loss of
// contact; the run reported F < 0 in 12 samples and F(t_end) = -0.066 N. The contact
// (unilateral: it never pulls) must be lost right after the stop.
TEST(Contact, UnilateralContactLossInsideOneStepIsFound) {
  HumanParams h;
  h.Kr = 11283.907295724975;
  h.K1 = 0.4963615101490837;
  h.K2 = 0.7410216098179543;
  h.b1 = 52.011989917840076;
  SimData ws;
  SimOptions opt;
  opt.rtol = 1e-6;
  opt.sampling = Sampling::Grid(1e-4);
  const auto& r =
      Simulate(ModelParams(h),
               MakeScenario(0.02005243071153772, 4.152004400149067, Contact::kUnilateral), opt, ws);
  ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
  EXPECT_GE(r.metrics.final_force, 0.0);
  for (const auto& smp : r.samples) EXPECT_GE(smp.force, 0.0) << smp.t;
  double t_stop = -1, t_lost = -1;
  for (const auto& e : r.events) {
    if (e.kind == Event::Kind::kRobotStop) t_stop = e.t;
    if (e.kind == Event::Kind::kContactLost && t_lost < 0) t_lost = e.t;
  }
  ASSERT_GT(t_stop, 0);
  ASSERT_GT(t_lost, t_stop);
  EXPECT_LT(t_lost, t_stop + 1e-3);
  // The force is zero at the located time (to the event tolerance's effect on F).
  std::vector<Sample> at;
  const double times[] = {t_lost - 1e-6, t_lost + 1e-6};
  SimulateAt(ModelParams(h),
             MakeScenario(0.02005243071153772, 4.152004400149067, Contact::kUnilateral), opt, ws,
             times, at);
  ASSERT_EQ(at.size(), 2u);
  EXPECT_GT(at[0].force, 0.0);
  EXPECT_EQ(at[1].force, 0.0);
}

// The five runs (of 80 000 random ones) in which the session-start driver missed an
// event that a fine reference (max_step 0.1 ms, rtol 1e-8) sees: four unilateral losses
// of contact inside one step, one shoulder breakaway inside a step that also held a
// reversal. The default settings must find the same sequence of events.
TEST(Events, SameSequenceAsAFineReferenceOnFoundCases) {
  struct Case {
    Contact contact;
    double depth, decel, Kr, K1, K2, b1;
  };
  const Case cases[] = {
      {Contact::kBilateral, 0.021672045512178523, 6.977222179319273, 11675.94680340961,
       1.757826447229775, 0.7878882811447592, 30.93488771796938},
      {Contact::kUnilateral, 0.02005243071153772, 4.152004400149067, 11283.907295724975,
       0.4963615101490837, 0.7410216098179543, 52.011989917840076},
      {Contact::kUnilateral, 0.027928202258990453, 5.878390483137157, 10764.933862959391,
       1.2574961482653981, 1.3214416536546698, 61.476490655593985},
      {Contact::kUnilateral, 0.026412122415297265, 6.1676447752728505, 10658.854549762715,
       0.4043913902011851, 1.6245718597504937, 36.393127957621374},
      {Contact::kUnilateral, 0.026345286052842573, 6.034073399014256, 10625.464408217367,
       1.2701748696364077, 1.7138085888326833, 73.05252361680553},
  };
  for (const Case& c : cases) {
    HumanParams h;
    h.Kr = c.Kr;
    h.K1 = c.K1;
    h.K2 = c.K2;
    h.b1 = c.b1;
    const Scenario sc = MakeScenario(c.depth, c.decel, c.contact);
    SimOptions def;
    def.rtol = 1e-6;
    def.sampling = Sampling::None();
    SimOptions fine = def;
    fine.rtol = 1e-8;
    fine.max_step = 1e-4;
    SimData ws;
    ASSERT_EQ(Simulate(ModelParams(h), sc, fine, ws).status, SimStatus::kOk);
    const std::vector<Event> want = ws.result.events;
    ASSERT_EQ(Simulate(ModelParams(h), sc, def, ws).status, SimStatus::kOk);
    const std::vector<Event>& got = ws.result.events;
    ASSERT_EQ(got.size(), want.size()) << "Kr " << c.Kr;
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].kind, want[i].kind) << "Kr " << c.Kr << " event " << i;
      EXPECT_EQ(got[i].joint, want[i].joint) << "Kr " << c.Kr << " event " << i;
      EXPECT_NEAR(got[i].t, want[i].t, 1e-5) << "Kr " << c.Kr << " event " << i;
    }
  }
}

TEST(Status, InvalidInputIsReportedNotThrown) {
  SimData ws;
  Scenario sc = MakeScenario(-0.01, 3.0);
  EXPECT_EQ(Simulate(ModelParams(PmlaParams{}), sc, {}, ws).status, SimStatus::kInvalidInput);
  sc = MakeScenario(0.01, std::nan(""));
  EXPECT_EQ(Simulate(ModelParams(PmlaParams{}), sc, {}, ws).status, SimStatus::kInvalidInput);
  PmlaParams p;
  p.Kr = -1;
  const auto& r = Simulate(ModelParams(p), MakeScenario(0.01, 3.0), {}, ws);
  EXPECT_EQ(r.status, SimStatus::kInvalidInput);
  EXPECT_NE(r.message.find("Kr"), std::string::npos);
}

TEST(Status, StepBudgetIsAStatus) {
  SimOptions opt;
  opt.max_steps = 5;
  SimData ws;
  const auto& r = Simulate(ModelParams(PmlaParams{}), MakeScenario(0.02, 3.0), opt, ws);
  EXPECT_EQ(r.status, SimStatus::kTooManySteps);
  EXPECT_NE(r.message.find("t ="), std::string::npos);
}

// Agreement with the independent Python/scipy implementation over the paper's whole grid,
// both models and both contact laws (tools/reference/grid_reference.csv, rtol 1e-11).
TEST(Reference, WholeGridAgrees) {
  std::ifstream in(std::string(HRIMPACT_SOURCE_DIR) + "/tools/reference/grid_reference.csv");
  ASSERT_TRUE(in) << "missing tools/reference/grid_reference.csv";
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) header.push_back(c);
  }
  auto col = [&](const char* name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return std::size_t{0};
  };
  int rows = 0;
  SimData ws;
  SimOptions opt;
  opt.sampling = Sampling::None();
  opt.rtol = 1e-10;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    const ModelKind kind = *ParseModelKind(f[col("model")]);
    const Contact contact = *ParseContact(f[col("contact")]);
    const auto sc = MakeScenario(std::stod(f[col("depth")]), std::stod(f[col("decel")]), contact);
    const auto& r = Simulate(ModelParams(kind), sc, opt, ws);
    ASSERT_EQ(r.status, SimStatus::kOk) << line;
    auto near = [&](double v, const char* name, double scale) {
      const double ref = std::stod(f[col(name)]);
      EXPECT_NEAR(v, ref, 1e-5 * std::max(std::abs(ref), scale)) << name << " in " << line;
    };
    near(r.metrics.peak_force, "peak_force", 1.0);
    near(r.metrics.t_peak_force, "t_peak_force", 1e-3);
    near(r.metrics.peak_vel, "peak_vel", 1e-3);
    near(r.metrics.max_disp, "max_disp", 1e-4);
    near(r.metrics.final_force, "final_force", 1.0);
    near(r.metrics.final_disp, "final_disp", 1e-4);
    ++rows;
  }
  EXPECT_EQ(rows, 90);
}

}  // namespace
}  // namespace hrimpact

namespace hrimpact {
namespace {

// Regression: a reversal whose excess torque vanishes within ~0.1 µs (ω leaves 0 and
// returns within one step) once tripped the chattering guard. Fitted PMLA parameters
// (fminsearch on a synthetic campaign), h = 30 mm, a = 5 m/s².
TEST(Events, ShortReversalExcursionDoesNotChatter) {
  const PmlaParams p{.Kr = 6442.06,
                     .br = 19.4621,
                     .b = 0.234012,
                     .PL = 0.0197221,
                     .Kcoul = 79.9761,
                     .Kvisc = 5.15783,
                     .Kstat = 0.490115,
                     .Kstri = 9.08523};
  double peak_ref = 0;
  for (double rtol : {1e-10, 1e-8, 1e-7, 1e-6}) {
    SimOptions opt;
    opt.rtol = rtol;
    SimData ws;
    const auto& r = Simulate(ModelParams(p), MakeScenario(0.03, 5.0), opt, ws);
    ASSERT_EQ(r.status, SimStatus::kOk) << "rtol " << rtol << ": " << r.message;
    EXPECT_LE(r.metrics.switches, 6) << "rtol " << rtol;
    bool reversal = false;
    for (const auto& e : r.events) reversal |= e.kind == Event::Kind::kReversal;
    // The excess over the static limit is ~1e-4 relative: at rtol 1e-6 it may go unseen.
    if (rtol <= 1e-7) EXPECT_TRUE(reversal) << "rtol " << rtol;
    if (peak_ref == 0) peak_ref = r.metrics.peak_force;
    EXPECT_NEAR(r.metrics.peak_force, peak_ref, 10 * rtol * peak_ref);
  }
}

// Sampling is one option: a grid, given times (before contact: the rest state), or none;
// the metrics do not depend on it.
TEST(Sampling, GridTimesNone) {
  const Model model(ModelParams(ModelKind::kHuman));
  const Scenario sc = MakeScenario(0.02, 3.0, Contact::kUnilateral);
  SimData grid_data, at_data, none_data;
  SimOptions opt;
  opt.sampling = Sampling::Grid(1e-3);
  const SimResult& grid = Simulate(model, sc, opt, grid_data);
  ASSERT_EQ(grid.status, SimStatus::kOk) << grid.message;
  EXPECT_EQ(grid.samples.size(), 501u);
  const std::vector<double> times{-0.002, -0.001, 0.0, 0.1, 0.25, 0.5};
  opt.sampling = Sampling::At(times);
  const SimResult& at = Simulate(model, sc, opt, at_data);
  ASSERT_EQ(at.samples.size(), times.size());
  EXPECT_EQ(at.samples[0].force, 0.0);
  EXPECT_EQ(at.samples[0].s, -0.002 * sc.robot.ContactSpeed());
  for (std::size_t i = 2; i < times.size(); ++i) {
    const Sample& g = grid.samples[static_cast<std::size_t>(std::lround(times[i] * 1e3))];
    EXPECT_EQ(at.samples[i].t, times[i]);
    EXPECT_EQ(at.samples[i].force, g.force) << times[i];
    EXPECT_EQ(at.samples[i].phi2, g.phi2) << times[i];
  }
  opt.sampling = Sampling::None();
  const SimResult& none = Simulate(model, sc, opt, none_data);
  EXPECT_TRUE(none.samples.empty());
  for (const SimResult* r : {&at, &none}) {
    EXPECT_EQ(r->metrics.peak_force, grid.metrics.peak_force);
    EXPECT_EQ(r->metrics.steps, grid.metrics.steps);
  }
}

TEST(Sampling, InvalidIsRefused) {
  const Model model(ModelParams(ModelKind::kPmla));
  const Scenario sc = MakeScenario(0.02, 3.0);
  const std::vector<double> unsorted{0.2, 0.1}, late{0.1, 0.6}, nan_inside{0.0, std::nan(""), 0.1},
      inf_last{0.0, 0.1, HUGE_VAL};
  const std::pair<Sampling, const char*> cases[] = {
      {Sampling::Grid(0.0), "sample dt must be finite and > 0 s"},
      {Sampling::Grid(std::nan("")), "sample dt must be finite"},
      {Sampling::Grid(1e-9), "samples is too many"},
      {Sampling::At(unsorted), "sample times must be sorted ascending"},
      {Sampling::At(late), "sample time 0.6 s is beyond t_end = 0.5 s"},
      {Sampling::At(nan_inside), "sample time nan s (times[1]) is not finite"},
      {Sampling::At(inf_last), "sample time inf s (times[2]) is not finite"}};
  SimData data;
  for (const auto& [sampling, why] : cases) {
    SimOptions opt;
    opt.sampling = sampling;
    const SimResult& r = Simulate(model, sc, opt, data);
    EXPECT_EQ(r.status, SimStatus::kInvalidInput) << why;
    EXPECT_NE(r.message.find(why), std::string::npos) << r.message;
  }
}

}  // namespace
}  // namespace hrimpact
