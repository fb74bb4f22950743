// The models' simulations (src/models/models.hpp: SimulatePmla, SimulateHuman, reached
// through Simulate) under property tests over random valid parameters and scenarios, and
// the reporting of simulations that cannot meet their tolerance (status, message, exit 3,
// no output file). Fixed seed: the cases are the same on every run and every machine
// (mt19937_64's output is specified by the standard; the mapping to doubles is ours).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"
#include "test_files.hpp"

namespace hrimpact {
namespace {

// Deterministic uniform / log-uniform draws.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  double Uniform(double lo, double hi) {
    const double u = static_cast<double>(g_() >> 11) * 0x1.0p-53;
    return lo + (hi - lo) * u;
  }
  double LogUniform(double lo, double hi) { return std::exp(Uniform(std::log(lo), std::log(hi))); }
  bool Coin() { return (g_() >> 63) != 0; }

 private:
  std::mt19937_64 g_;
};

// A random valid parameter set: every parameter within a factor `spread` of its
// default (log-uniform); zero-allowed ones are sometimes exactly zero; the human
// geometry stays consistent (r <= l2).
ModelParams RandomParams(ModelKind kind, Rng& rng, double spread = 3.0) {
  ModelParams p(kind);
  const auto info = p.Info();
  for (std::size_t i = 0; i < info.size(); ++i) {
    const double d = p.Get(i);
    double v = d * rng.LogUniform(1.0 / spread, spread);
    if (info[i].allow_zero && rng.Uniform(0, 1) < 0.1) v = 0.0;
    p.Set(i, v);
  }
  if (kind == ModelKind::kHuman) {
    HumanParams& h = p.human();
    h.phi0 = rng.Uniform(0.3, 2.8);
    h.r = h.l2 * rng.Uniform(0.2, 1.0);
  }
  EXPECT_EQ(p.Validate(), "");
  return p;
}

Scenario RandomScenario(Rng& rng) {
  Scenario sc;
  sc.robot.depth = rng.LogUniform(0.002, 0.04);
  sc.robot.decel = rng.LogUniform(0.5, 8.0);
  sc.contact = rng.Coin() ? Contact::kBilateral : Contact::kUnilateral;
  sc.t_end = rng.Uniform(0.05, 0.6);
  return sc;
}

std::string Describe(const ModelParams& p, const Scenario& sc) {
  std::ostringstream os;
  os.precision(17);
  os << ModelName(p.kind()) << " h=" << sc.robot.depth << " a=" << sc.robot.decel
     << " contact=" << ContactName(sc.contact) << " t_end=" << sc.t_end << " params:";
  for (std::size_t i = 0; i < p.size(); ++i) os << " " << p.Info()[i].name << "=" << p.Get(i);
  return os.str();
}

bool SampleFinite(const Sample& s) {
  for (double v : {s.t, s.s, s.force, s.x, s.phi1, s.omega1, s.phi2, s.omega2, s.disp, s.vel})
    if (!std::isfinite(v)) return false;
  return true;
}

void ExpectMetricsFinite(const Metrics& m, const std::string& where) {
  for (double v : {m.v_init, m.t_imp, m.peak_force, m.t_peak_force, m.peak_vel, m.t_peak_vel,
                   m.max_disp, m.t_max_disp, m.final_force, m.final_disp, m.max_rotation,
                   m.work_robot, m.kinetic, m.dissipated_damper, m.dissipated_friction})
    EXPECT_TRUE(std::isfinite(v)) << where;
}

constexpr int kCases = 150;  // per model; each case runs a few simulations

// Finite outputs, consistent samples, bounded switches, metrics >= sampled extrema.
TEST(PropertySimulate, FiniteOutputsAndBoundedSwitches) {
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    Rng rng(kind == ModelKind::kPmla ? 20240601 : 20240602);
    SimData ws;
    int ok = 0;
    for (int c = 0; c < kCases; ++c) {
      const ModelParams p = RandomParams(kind, rng);
      const Scenario sc = RandomScenario(rng);
      const std::string where = Describe(p, sc);
      SimOptions opt;
      opt.sampling = Sampling::Grid(2e-3);
      const SimResult& r = Simulate(p, sc, opt, ws);
      if (r.status != SimStatus::kOk) {
        // A failure must say why and when; it is not a valid-input case.
        EXPECT_NE(r.status, SimStatus::kInvalidInput) << where << ": " << r.message;
        EXPECT_NE(r.message.find("t ="), std::string::npos) << where << ": " << r.message;
        continue;
      }
      ++ok;
      ExpectMetricsFinite(r.metrics, where);
      ASSERT_FALSE(r.samples.empty()) << where;
      EXPECT_EQ(r.samples.front().t, 0.0) << where;
      EXPECT_DOUBLE_EQ(r.samples.back().t, sc.t_end) << where;
      double f_max = -INFINITY, d_max = -INFINITY, v_max = 0;
      for (std::size_t i = 0; i < r.samples.size(); ++i) {
        const Sample& s = r.samples[i];
        ASSERT_TRUE(SampleFinite(s)) << where << " sample " << i << " t=" << s.t;
        if (i > 0) ASSERT_GT(s.t, r.samples[i - 1].t) << where;
        EXPECT_TRUE(s.mode1 >= -1 && s.mode1 <= 1 && s.mode2 >= -1 && s.mode2 <= 1) << where;
        // A unilateral contact never pulls (also right after a dip inside one step).
        if (sc.contact == Contact::kUnilateral) EXPECT_GE(s.force, 0.0) << where << " t=" << s.t;
        f_max = std::max(f_max, s.force);
        d_max = std::max(d_max, s.disp);
        v_max = std::max(v_max, std::abs(s.vel));
      }
      // The metrics are on the continuous solution: never below what the samples show.
      const Metrics& m = r.metrics;
      const double tol = 1e-9;
      EXPECT_GE(m.peak_force, f_max - tol * (1 + std::abs(f_max))) << where;
      EXPECT_GE(m.max_disp, d_max - tol * (1 + std::abs(d_max))) << where;
      EXPECT_GE(m.peak_vel, v_max - tol * (1 + v_max)) << where;
      if (sc.contact == Contact::kUnilateral) EXPECT_GE(m.final_force, 0.0) << where;
      EXPECT_GE(m.t_peak_force, 0.0);
      EXPECT_LE(m.t_peak_force, sc.t_end) << where;
      // Switches: counted once per located event, and a single impact has a handful
      // (robot stop, a few stick/slip/contact transitions), far below the guard.
      EXPECT_EQ(static_cast<std::size_t>(m.switches), r.events.size()) << where;
      EXPECT_LE(m.switches, 60) << where;
      for (std::size_t i = 1; i < r.events.size(); ++i)
        EXPECT_GE(r.events[i].t, r.events[i - 1].t) << where;
      for (const Event& e : r.events) {
        EXPECT_GE(e.t, 0.0) << where;
        EXPECT_LE(e.t, sc.t_end) << where;
      }
    }
    // Valid parameters within a factor 3 of the defaults must nearly always simulate.
    EXPECT_GE(ok, kCases * 95 / 100) << ModelName(kind);
  }
}

// PMLA energy balance: work of the robot's torque = kinetic + damper + friction losses.
TEST(PropertySimulate, PmlaEnergyBalance) {
  Rng rng(777);
  SimData ws;
  int checked = 0;
  for (int c = 0; c < kCases; ++c) {
    const ModelParams p = RandomParams(ModelKind::kPmla, rng);
    const Scenario sc = RandomScenario(rng);
    const std::string where = Describe(p, sc);
    SimOptions opt;
    opt.track_energy = true;
    opt.sampling = Sampling::None();
    opt.rtol = 1e-10;
    const SimResult& r = Simulate(p, sc, opt, ws);
    ASSERT_EQ(r.status, SimStatus::kOk) << where << ": " << r.message;
    const Metrics& m = r.metrics;
    ExpectMetricsFinite(m, where);
    EXPECT_GE(m.kinetic, 0.0) << where;
    EXPECT_GE(m.dissipated_damper, 0.0) << where;
    EXPECT_GE(m.dissipated_friction, -1e-12) << where;  // friction opposes the slip
    const double out = m.kinetic + m.dissipated_damper + m.dissipated_friction;
    const double scale = std::max({std::abs(m.work_robot), out, 1e-9});
    EXPECT_LE(std::abs(m.work_robot - out), 1e-6 * scale)
        << where << "\n  W=" << m.work_robot << " K=" << m.kinetic << " Db=" << m.dissipated_damper
        << " Dfr=" << m.dissipated_friction;
    if (m.work_robot > 1e-6) ++checked;
  }
  EXPECT_GE(checked, kCases / 2);  // most cases do move the arm
}

// Metrics do not depend on the output rate (or on storing samples at all): the
// integration steps are the solver's, samples come from its dense output.
TEST(PropertySimulate, MetricsIndependentOfOutputRate) {
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    Rng rng(kind == ModelKind::kPmla ? 99 : 100);
    SimData ws;
    for (int c = 0; c < kCases / 3; ++c) {
      const ModelParams p = RandomParams(kind, rng);
      const Scenario sc = RandomScenario(rng);
      const std::string where = Describe(p, sc);
      std::vector<Metrics> ms;
      std::vector<std::size_t> n_events;
      for (double dt : {0.0, 1e-3, 7.3e-4, 0.05}) {
        SimOptions opt;
        opt.sampling = dt > 0 ? Sampling::Grid(dt) : Sampling::None();
        const SimResult& r = Simulate(p, sc, opt, ws);
        ASSERT_EQ(r.status, SimStatus::kOk) << where << " dt=" << dt << ": " << r.message;
        ms.push_back(r.metrics);
        n_events.push_back(r.events.size());
      }
      for (std::size_t i = 1; i < ms.size(); ++i) {
        auto near = [&](double a, double b) {
          return std::abs(a - b) <= 1e-12 * (1 + std::abs(a));
        };
        EXPECT_TRUE(near(ms[i].peak_force, ms[0].peak_force)) << where << " run " << i;
        EXPECT_TRUE(near(ms[i].t_peak_force, ms[0].t_peak_force)) << where << " run " << i;
        EXPECT_TRUE(near(ms[i].peak_vel, ms[0].peak_vel)) << where << " run " << i;
        EXPECT_TRUE(near(ms[i].max_disp, ms[0].max_disp)) << where << " run " << i;
        EXPECT_TRUE(near(ms[i].final_force, ms[0].final_force)) << where << " run " << i;
        EXPECT_TRUE(near(ms[i].final_disp, ms[0].final_disp)) << where << " run " << i;
        EXPECT_EQ(ms[i].switches, ms[0].switches) << where << " run " << i;
        EXPECT_EQ(ms[i].steps, ms[0].steps) << where << " run " << i;
        EXPECT_EQ(n_events[i], n_events[0]) << where << " run " << i;
      }
    }
  }
}

// Samples at a coarse rate are the fine run's samples at the same times (dense output).
TEST(PropertySimulate, SamplesAgreeAcrossRates) {
  Rng rng(4242);
  SimData ws_fine, ws_coarse;
  for (int c = 0; c < 30; ++c) {
    const ModelKind kind = c % 2 ? ModelKind::kHuman : ModelKind::kPmla;
    const ModelParams p = RandomParams(kind, rng);
    const Scenario sc = RandomScenario(rng);
    SimOptions fine, coarse;
    fine.sampling = Sampling::Grid(1e-3);
    coarse.sampling = Sampling::Grid(1e-2);
    const SimResult& a = Simulate(p, sc, fine, ws_fine);
    const SimResult& b = Simulate(p, sc, coarse, ws_coarse);
    ASSERT_EQ(a.status, SimStatus::kOk) << a.message;
    ASSERT_EQ(b.status, SimStatus::kOk) << b.message;
    for (std::size_t k = 0; k + 1 < b.samples.size(); ++k) {
      const std::size_t j = k * 10;
      ASSERT_LT(j, a.samples.size());
      EXPECT_NEAR(a.samples[j].t, b.samples[k].t, 1e-12);
      EXPECT_NEAR(a.samples[j].force, b.samples[k].force, 1e-9 * (1 + std::abs(b.samples[k].force)))
          << Describe(p, sc) << " t=" << b.samples[k].t;
      EXPECT_NEAR(a.samples[j].disp, b.samples[k].disp, 1e-12) << Describe(p, sc);
    }
  }
}

// Found by the property search over the default fit bounds: a stiff PMLA
// (J = 1.09e-3 kg m^2, r = 0.5 m, Kr = 3.9e4 N/m, Kstri = 209 s/rad, all inside
// ParamInfo's fit bounds) sticks for 6.4 ms, during which the step size grows to
// max_step (the RHS is zero while stuck). The first slip step then starts at 5 ms and
// the Stribeck exp() overflows inside the trial step: its error estimate is NaN, which
// the test err > 1 lets through, so a stepper that accepted it reported kNonFinite at
// t = 0.01142 s. The steppers reject a non-finite trial step (src/engine/dopri5.hpp,
// dop853.hpp); the run must match one with max_step = 1e-5 (peak F = 136.6 N).
TEST(PropertySimulate, StiffSlipAfterLongStickIsIntegrated) {
  const PmlaParams p{0.00108825, 0.499286, 38773.3, 13.8543,   0.00129941,
                     0.176044,   364.43,   25.2775, 0.0409123, 209.162};
  Scenario sc;
  sc.robot.depth = 0.0157299;
  sc.robot.decel = 9.28096;
  sc.t_end = 0.2;
  ASSERT_EQ(ModelParams(p).Validate(), "");
  SimOptions small;
  small.max_step = 1e-5;
  small.max_steps = 10000000;
  small.sampling = Sampling::None();
  SimData ws;
  const SimResult& ref = Simulate(ModelParams(p), sc, small, ws);
  ASSERT_EQ(ref.status, SimStatus::kOk) << ref.message;
  const Metrics want = ref.metrics;
  SimOptions def;
  def.sampling = Sampling::None();
  const SimResult& r = Simulate(ModelParams(p), sc, def, ws);
  ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
  EXPECT_NEAR(r.metrics.peak_force, want.peak_force, 1e-5 * want.peak_force);
  EXPECT_NEAR(r.metrics.max_disp, want.max_disp, 1e-5 * want.max_disp);
  EXPECT_EQ(r.metrics.switches, want.switches);
}

// ---- Simulations that cannot meet their tolerance ---------------------------------

TEST(SimFailure, EveryGuardGivesAStatusAndAMessageWithTheTime) {
  const ModelParams p(ModelKind::kPmla);
  Scenario sc;
  SimData ws;
  {
    SimOptions o;
    o.max_steps = 5;
    const SimResult& r = Simulate(p, sc, o, ws);
    EXPECT_EQ(r.status, SimStatus::kTooManySteps);
    EXPECT_NE(r.message.find("more than 5 integration steps at t = "), std::string::npos)
        << r.message;
  }
  {
    SimOptions o;
    o.max_switches = 0;
    const SimResult& r = Simulate(p, sc, o, ws);
    EXPECT_EQ(r.status, SimStatus::kTooManySwitches);
    EXPECT_NE(r.message.find("chattering"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("t = "), std::string::npos) << r.message;
  }
  {
    SimOptions o;
    o.max_step = 1e-300;  // no step can make progress in t
    const SimResult& r = Simulate(p, sc, o, ws);
    EXPECT_EQ(r.status, SimStatus::kStepUnderflow) << r.message;
    EXPECT_NE(r.message.find("underflow"), std::string::npos) << r.message;
  }
  {
    ModelParams stiff = p;
    stiff.pmla().Kr = 1e11;  // a stiffness no step budget can resolve
    const SimResult& r = Simulate(stiff, sc, {}, ws);
    EXPECT_NE(r.status, SimStatus::kOk);
    EXPECT_NE(r.message.find("t = "), std::string::npos) << r.message;
  }
}

TEST(SimFailure, InvalidInputIsNotSimulated) {
  SimData ws;
  ModelParams p(ModelKind::kPmla);
  p.pmla().Kr = std::nan("");
  EXPECT_EQ(Simulate(p, {}, {}, ws).status, SimStatus::kInvalidInput);
  Scenario sc;
  sc.t_end = -1;
  EXPECT_EQ(Simulate(ModelParams(ModelKind::kHuman), sc, {}, ws).status, SimStatus::kInvalidInput);
  SimOptions o;
  o.rtol = std::nan("");
  EXPECT_EQ(Simulate(ModelParams(ModelKind::kHuman), {}, o, ws).status, SimStatus::kInvalidInput);
}

}  // namespace
}  // namespace hrimpact
