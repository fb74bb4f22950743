// Model (compiled, validated, immutable) and ModelParams holding exactly one kind.
#include "hrimpact/core/model.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <thread>

#include "hrimpact/core/simulate.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact {
namespace {

// The other model's parameters are a programming error, not a silent default set.
TEST(ModelParams, WrongKindThrows) {
  ModelParams pmla(ModelKind::kPmla);
  ModelParams human(ModelKind::kHuman);
  const ModelParams& cpmla = pmla;
  const ModelParams& chuman = human;
  EXPECT_THROW((void)pmla.human(), std::logic_error);
  EXPECT_THROW((void)cpmla.human(), std::logic_error);
  EXPECT_THROW((void)human.pmla(), std::logic_error);
  EXPECT_THROW((void)chuman.pmla(), std::logic_error);
  EXPECT_EQ(cpmla.pmla().J, PmlaParams{}.J);
  EXPECT_EQ(chuman.human().m1, HumanParams{}.m1);
  try {
    (void)human.pmla();
  } catch (const std::logic_error& e) {
    EXPECT_EQ(std::string(e.what()), "pmla parameters asked of a human model");
  }
}

TEST(Model, KeepsValidatedParameters) {
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    ModelParams p(kind);
    p.Set("Kr", 4321.0);
    const Model model(p);
    EXPECT_EQ(model.kind(), kind);
    EXPECT_EQ(model.params().Get("Kr"), 4321.0);
  }
  const Model pmla(ModelParams(PmlaParams{.J = 0.05}));
  EXPECT_EQ(pmla.pmla_constants().inv_J, 1.0 / 0.05);
  EXPECT_THROW((void)pmla.human_constants(), std::bad_variant_access);
}

TEST(Model, InvalidParametersThrowNamingTheField) {
  ModelParams p(ModelKind::kPmla);
  p.Set("Kcoul", -1.0);
  try {
    const Model model(p);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Kcoul"), std::string::npos) << e.what();
  }
  ModelParams h(ModelKind::kHuman);
  h.Set("r", 0.5);  // beyond the lower arm
  EXPECT_THROW(Model{h}, InputError);
}

// The parameters' convenience is the Model's entry point, bit for bit, and its
// InputError becomes the kInvalidInput status with the same reason.
TEST(Model, ParamsConvenienceIsTheModelsEntryPoint) {
  const Scenario sc{.robot = RobotMotion::Decel(0.02, 3.0), .contact = Contact::kUnilateral};
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    SimData a, b;
    const SimResult& ra = Simulate(Model(ModelParams(kind)), sc, {}, a);
    const SimResult& rb = Simulate(ModelParams(kind), sc, {}, b);
    ASSERT_EQ(ra.status, SimStatus::kOk) << ra.message;
    EXPECT_EQ(ra.metrics.peak_force, rb.metrics.peak_force);
    EXPECT_EQ(ra.metrics.rhs_evals, rb.metrics.rhs_evals);
    ASSERT_EQ(ra.samples.size(), rb.samples.size());
    EXPECT_EQ(ra.samples.back().force, rb.samples.back().force);
  }
  ModelParams bad(ModelKind::kHuman);
  bad.Set("K1", 0.0);
  SimData data;
  const SimResult& r = Simulate(bad, sc, {}, data);
  EXPECT_EQ(r.status, SimStatus::kInvalidInput);
  std::string thrown;
  try {
    (void)Model(bad);
  } catch (const InputError& e) {
    thrown = e.what();
  }
  EXPECT_EQ(r.message, thrown);
  EXPECT_EQ(r.metrics.v_init, sc.robot.ContactSpeed());
}

// One immutable Model, one SimData per thread: the same figures on every thread.
TEST(Model, SharedByThreads) {
  const Model model(ModelParams(ModelKind::kHuman));
  const Scenario sc{.robot = RobotMotion::Decel(0.03, 4.0)};
  SimData main_data;
  const double want = Simulate(model, sc, {}, main_data).metrics.peak_force;
  double got[2] = {0, 0};
  std::thread t0([&] {
    SimData d;
    got[0] = Simulate(model, sc, {}, d).metrics.peak_force;
  });
  std::thread t1([&] {
    SimData d;
    got[1] = Simulate(model, sc, {}, d).metrics.peak_force;
  });
  t0.join();
  t1.join();
  EXPECT_EQ(got[0], want);
  EXPECT_EQ(got[1], want);
}

}  // namespace
}  // namespace hrimpact
