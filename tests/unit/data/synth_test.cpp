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
  const auto e = Synthesize(o);
  ASSERT_EQ(e.size(), 30u);
  EXPECT_EQ(e.front().name, "h5_a1");
  EXPECT_EQ(e.back().name, "h30_a5");
  EXPECT_EQ(e[13].name, "h15_a4");
  o.params = ModelParams(ModelKind::kHuman);
  EXPECT_EQ(Synthesize(o).size(), 15u);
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

}  // namespace
}  // namespace hrimpact
