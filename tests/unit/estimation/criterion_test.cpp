// SimulateExperiment's retry policy and the criterion's simulation counts that follow it.
#include "hrimpact/estimation/criterion.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "hrimpact/data/campaign.hpp"

namespace hrimpact {
namespace {

// One SimData and one sample buffer, as a fit's thread holds them.
class SimulateExperimentTest : public ::testing::Test {
 protected:
  ExperimentRun Run(const ModelParams& p, const SimOptions& o) {
    Scenario sc;
    sc.robot = {.depth = 0.02, .decel = 3.0};
    sc.t_end = times.back();
    return SimulateExperiment(p, sc, times, o, ws, samples);
  }
  std::vector<double> times = [] {
    std::vector<double> t(31);
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = 0.01 * static_cast<double>(i);
    return t;
  }();
  SimData ws;
  std::vector<Sample> samples;
};

TEST_F(SimulateExperimentTest, SuccessRunsOnceAtTheGivenTolerance) {
  SimOptions o;
  o.rtol = 1e-7;
  const ExperimentRun run = Run(ModelParams(ModelKind::kPmla), o);
  EXPECT_TRUE(run.ok);
  EXPECT_EQ(run.attempts, 1);
  EXPECT_EQ(run.rtol, 1e-7);
  EXPECT_EQ(run.result, &ws.result);
  ASSERT_EQ(samples.size(), times.size());
  EXPECT_GT(run.result->metrics.peak_force, 0);
}

TEST_F(SimulateExperimentTest, InvalidInputIsNeverRetried) {
  ModelParams p(ModelKind::kPmla);
  p.Set("J", -1.0);
  const ExperimentRun run = Run(p, SimOptions{});
  EXPECT_FALSE(run.ok);
  EXPECT_EQ(run.attempts, 1);
  EXPECT_EQ(run.result->status, SimStatus::kInvalidInput);
}

TEST_F(SimulateExperimentTest, NumericalFailureIsRetriedOnceHundredTimesTighter) {
  const ModelParams p(ModelKind::kHuman);
  SimOptions o;
  o.max_steps = 3;  // a step budget no tolerance can meet: both attempts fail
  const ExperimentRun run = Run(p, o);
  EXPECT_FALSE(run.ok);
  EXPECT_EQ(run.attempts, 2);
  EXPECT_DOUBLE_EQ(run.rtol, 1e-10);
  EXPECT_EQ(run.result->status, SimStatus::kTooManySteps);
  // The retry's tolerance does not go below 1e-12.
  o.rtol = 1e-11;
  const ExperimentRun floor = Run(p, o);
  EXPECT_EQ(floor.attempts, 2);
  EXPECT_EQ(floor.rtol, 1e-12);
}

TEST(CriterionTest, CountsEveryAttemptAndEachExperimentThatFailedAfterIt) {
  const Campaign c = LoadCampaign(std::string(HRIMPACT_DATA_DIR) + "/campaigns/pmla");
  SimOptions o = Criterion::FitSimOptions();
  o.max_steps = 3;
  const Criterion crit(c, {0, 1, 2}, PresetCriterion(CriterionKind::kNormalized),
                       Contact::kBilateral, o);
  CriterionScratch s;
  EXPECT_GE(crit.Evaluate(ModelParams(ModelKind::kPmla), s), 3 * Criterion::kFailedValue);
  EXPECT_EQ(s.simulations, 6);
  EXPECT_EQ(s.failed_simulations, 3);
  // With the ordinary budget each experiment needs one simulation.
  const Criterion ok(c, {0, 1, 2}, PresetCriterion(CriterionKind::kNormalized));
  CriterionScratch t;
  EXPECT_LT(ok.Evaluate(ModelParams(ModelKind::kPmla), t), Criterion::kFailedValue);
  EXPECT_EQ(t.simulations, 3);
  EXPECT_EQ(t.failed_simulations, 0);
}

}  // namespace
}  // namespace hrimpact
