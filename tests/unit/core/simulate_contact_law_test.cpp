// The contact laws (docs/model.md §12) through Simulate (include/hrimpact/core/simulate.hpp)
// and the parameter set (include/hrimpact/core/params.hpp): Hunt–Crossley's force starts at
// 0, never pulls, conserves energy without damping and dissipates as its restitution
// relation says; its parameters are checked by name; Kelvin–Voigt may now be undamped.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hrimpact/core/error.hpp"
#include "hrimpact/core/model.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact {
namespace {

SimResult RunSim(const ModelParams& p, const Scenario& sc, SimOptions o = {}) {
  SimData d;
  return Simulate(p, sc, o, d);
}

ModelParams HuntCrossley(ModelKind kind) { return ModelParams(kind, ContactLaw::kHuntCrossley); }

// A robot of mass m coasting at v into a PMLA whose elbow never slips (Hunt–Crossley with
// damping lambda): it bounces off; returns its speed after the contact.
double ReboundSpeed(double v, double lambda, double m = 5.0) {
  ModelParams p = HuntCrossley(ModelKind::kPmla);
  p.pmla().Kcoul = 1e4;  // Ns = 300 N m: stuck
  p.pmla().hc.lambda = lambda;
  Scenario sc;
  sc.robot = RobotMotion::Reactive({.speed = v, .detect_force = 1e5, .brake = 5.0});
  sc.robot.robot_mass = m;
  sc.t_end = 0.3;
  SimOptions o;
  o.rtol = 1e-10;
  const SimResult r = RunSim(p, sc, o);
  EXPECT_EQ(r.status, SimStatus::kOk) << r.message;
  EXPECT_EQ(r.metrics.max_rotation, 0.0);
  bool lost = false;
  for (const Event& e : r.events) lost |= e.kind == Event::Kind::kContactLost;
  EXPECT_TRUE(lost) << "the robot must leave the arm";
  EXPECT_LT(r.samples.back().s, 0.0);
  return r.samples.back().sdot;
}

TEST(HuntCrossley, ForceStartsAtZeroAndNeverPulls) {
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    // A retracting robot pulls on a Kelvin–Voigt bilateral tissue; Hunt–Crossley separates.
    Scenario sc;
    sc.robot = RobotMotion::Reactive({.speed = 0.3,
                                      .detect_force = 20,
                                      .latency = 0.005,
                                      .brake = 5,
                                      .after = AfterStop::kRetract,
                                      .retract_speed = 0.2});
    sc.t_end = 0.4;
    SimOptions o;
    o.sampling = Sampling::Grid(1e-4);
    const SimResult kv = RunSim(ModelParams(kind), sc, o);
    const SimResult hc = RunSim(HuntCrossley(kind), sc, o);
    ASSERT_EQ(kv.status, SimStatus::kOk) << kv.message;
    ASSERT_EQ(hc.status, SimStatus::kOk) << hc.message;
    EXPECT_GT(kv.samples.front().force, 0.0) << "Kelvin–Voigt jumps to br v at contact";
    EXPECT_LT(kv.metrics.final_force, 0.0) << "and pulls at the retract";
    EXPECT_EQ(hc.samples.front().force, 0.0) << ModelName(kind);
    // Continuous at contact: after 0.1 ms the force is that of x ≈ v t only.
    EXPECT_LT(hc.samples[1].force, 0.1) << ModelName(kind);
    bool lost = false;
    for (const Sample& s : hc.samples) EXPECT_GE(s.force, 0.0) << ModelName(kind) << " " << s.t;
    for (const Event& e : hc.events) lost |= e.kind == Event::Kind::kContactLost;
    EXPECT_TRUE(lost) << ModelName(kind);
    EXPECT_EQ(hc.metrics.final_force, 0.0);
  }
}

// lambda = 0: the tissue is a nonlinear spring; the robot leaves at the speed it came.
TEST(HuntCrossley, UndampedContactConservesEnergy) {
  for (double v : {0.1, 0.3}) EXPECT_NEAR(ReboundSpeed(v, 0.0), -v, 1e-6 * v) << v;
}

// lambda = 3 (1 - e) / (2 v) at impact speed v (Hunt and Crossley's relation, first order
// in lambda v: exact as the speed goes to 0): at low speeds the coefficient of restitution
// the contact gives is the relation's, within 5 % on 1 - e (the PMLA's default lambda).
TEST(HuntCrossley, DampingGivesTheRestitutionOfItsRelationAtLowSpeed) {
  const double lambda = PmlaParams{}.hc.lambda;
  for (double v : {0.02, 0.05}) {
    const double e = 1 - 2 * lambda * v / 3;
    const double e_sim = -ReboundSpeed(v, lambda) / v;
    EXPECT_NEAR((1 - e_sim) / (1 - e), 1.0, 0.05) << "v = " << v << ": e = " << e_sim;
    EXPECT_LT(e_sim, 1.0);
  }
}

// docs/model.md §12's defaults: within 10 % of Kelvin–Voigt's peak force at the
// conformance point (h = 20 mm, a = 3 m/s²; 35.656 N, 50.800 N, §8).
TEST(HuntCrossley, DefaultsMatchKelvinVoigtAtTheConformancePoint) {
  Scenario sc;
  sc.robot = RobotMotion::Decel(0.02, 3.0);
  for (auto [kind, f_kv] : {std::pair{ModelKind::kPmla, 35.656}, {ModelKind::kHuman, 50.800}}) {
    const SimResult r = RunSim(HuntCrossley(kind), sc);
    ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
    EXPECT_NEAR(r.metrics.peak_force / f_kv, 1.0, 0.10) << ModelName(kind);
  }
  const HuntCrossleyParams d = PmlaParams{}.hc;
  EXPECT_EQ(d.n, 1.5);
}

// The set names the law's parameters: Kh, n, lambda in the place of Kr, br.
TEST(HuntCrossley, ParametersAreAddressedByName) {
  ModelParams p = HuntCrossley(ModelKind::kPmla);
  EXPECT_EQ(p.IndexOf("Kr"), -1);
  EXPECT_EQ(p.IndexOf("Kh"), 2);
  EXPECT_EQ(p.IndexOf("n"), 3);
  EXPECT_EQ(p.IndexOf("lambda"), 4);
  EXPECT_EQ(p.Info()[2].unit, "N/m^n");
  p.Set("Kh", 1234.0);
  EXPECT_EQ(p.pmla().hc.Kh, 1234.0);
  EXPECT_EQ(p.Get("Kh"), 1234.0);
  EXPECT_EQ(p.Get("b"), PmlaParams{}.b);
  std::vector<std::string_view> fitted = p.FittedNames();
  EXPECT_NE(std::find(fitted.begin(), fitted.end(), "lambda"), fitted.end());
  EXPECT_EQ(std::find(fitted.begin(), fitted.end(), "n"), fitted.end()) << "n is known";
  ModelParams h = HuntCrossley(ModelKind::kHuman);
  EXPECT_EQ(h.size(), ModelParams(ModelKind::kHuman).size() + 1);
  EXPECT_EQ(h.Get("lambda"), HumanParams{}.hc.lambda);
  // Switching back keeps both laws' values.
  p.set_contact_law(ContactLaw::kKelvinVoigt);
  EXPECT_EQ(p.Get("Kr"), PmlaParams{}.Kr);
  EXPECT_EQ(ParseContactLaw("hunt-crossley"), ContactLaw::kHuntCrossley);
  EXPECT_EQ(ContactLawName(ContactLaw::kKelvinVoigt), "kelvin-voigt");
  EXPECT_FALSE(ParseContactLaw("hertz"));
}

TEST(HuntCrossley, BadValuesNameTheParameter) {
  auto why = [](const char* name, double v) {
    ModelParams p = HuntCrossley(ModelKind::kHuman);
    p.Set(name, v);
    return p.Validate();
  };
  EXPECT_NE(why("n", 0.5).find("parameter n = 0.5 [1] must be in [1, 3]"), std::string::npos);
  EXPECT_NE(why("n", 3.5).find("parameter n"), std::string::npos);
  EXPECT_NE(why("lambda", -0.1).find("parameter lambda = -0.1 [s/m] must be >= 0"),
            std::string::npos);
  EXPECT_NE(why("Kh", 0.0).find("parameter Kh"), std::string::npos);
  EXPECT_EQ(why("lambda", 0.0), "");
  EXPECT_EQ(why("n", 1.0), "");
  EXPECT_EQ(why("n", 3.0), "");
  ModelParams bad = HuntCrossley(ModelKind::kPmla);
  bad.Set("n", 0.9);
  EXPECT_THROW(Model{bad}, InputError);
}

// br >= 0: an undamped Kelvin–Voigt tissue is a model like any other (both models).
TEST(KelvinVoigt, UndampedTissueIsAllowed) {
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    ModelParams p(kind);
    p.Set("br", 0.0);
    EXPECT_EQ(p.Validate(), "");
    Scenario sc;
    const SimResult r = RunSim(p, sc);
    ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
    EXPECT_EQ(r.samples.front().force, 0.0) << "no damper: no force jump at contact";
    p.Set("br", -1.0);
    EXPECT_NE(p.Validate().find("parameter br = -1 [N s/m] must be >= 0"), std::string::npos);
  }
}

}  // namespace
}  // namespace hrimpact
