// Synthetic campaigns: determinism, grid, marking.
#include "hrimpact/data/synth.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "hrimpact/data/campaign.hpp"
#include "synth_campaign.hpp"
#include "test_files.hpp"

namespace hrimpact {
namespace {

using testing::Slurp;

TEST(SynthTest, PaperGridAndNames) {
  SynthOptions o;
  o.params = ModelParams(ModelKind::kPmla);
  o.duration = 0.05;
  const SynthResult r = Synthesize(o);
  ASSERT_TRUE(r.ok()) << r.message;
  const auto& e = r.experiments;
  ASSERT_EQ(e.size(), 30u);
  EXPECT_EQ(e.front().name, "h5_a1");
  EXPECT_EQ(e.back().name, "h30_a5");
  EXPECT_EQ(e[13].name, "h15_a4");
  o.params = ModelParams(ModelKind::kHuman);
  EXPECT_EQ(Synthesize(o).experiments.size(), 15u);
}

TEST(SynthTest, NoiseFreeDataMatchTheModel) {
  const Campaign c = testing::SynthCampaign(
      "synth_clean", testing::SynthOf(ModelParams(ModelKind::kPmla), 1, true, true));
  ASSERT_EQ(c.experiments.size(), 1u);
  EXPECT_TRUE(c.synthetic);
  const auto& f = c.experiments[0].Get(Channel::kForce);
  const double peak = *std::max_element(f.begin(), f.end());
  EXPECT_NEAR(peak, 35.656, 0.05);  // docs/model.md §8 (sampled at 1 kHz: within 0.15 %)
}

// A failed simulation is the result's status, naming the experiment, cause and time (a
// numerical outcome, not bad input); WriteSynthCampaign then writes nothing.
TEST(SynthTest, FailedSimulationIsAStatus) {
  SynthOptions o;
  o.params = ModelParams(ModelKind::kPmla);
  o.params.Set("Kr", 1e11);
  o.depths = {0.02};
  o.decels = {3};
  o.duration = 0.1;
  const SynthResult r = Synthesize(o);
  EXPECT_EQ(r.status, SimStatus::kTooManySteps);
  EXPECT_EQ(r.message.rfind("simulation of h20_a3 failed (too_many_steps): ", 0), 0u) << r.message;
  EXPECT_NE(r.message.find("at t = "), std::string::npos) << r.message;
  EXPECT_TRUE(r.experiments.empty());
  const auto d = testing::TempDir("synth_fail_unit");
  const auto out = d / "camp";
  EXPECT_EQ(WriteSynthCampaign(out.string(), o).status, SimStatus::kTooManySteps);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_TRUE(std::filesystem::is_empty(d));
}

}  // namespace
}  // namespace hrimpact
