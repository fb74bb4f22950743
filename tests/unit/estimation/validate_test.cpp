// Validation report: errors vanish for the true parameters on clean data, train marking.
#include "hrimpact/estimation/validate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hrimpact/data/campaign.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/data/synth.hpp"
#include "test_files.hpp"

namespace hrimpact {
namespace {

TEST(ValidateTest, TrueParametersOnCleanDataGiveTinyErrors) {
  SynthOptions o;
  o.params = ModelParams(ModelKind::kHuman);
  o.params.Set("Kr", 7000.0);
  o.depths = {0.01, 0.03};
  o.decels = {2, 4};
  o.noise_force = o.noise_vel = o.noise_disp = 0;
  const auto d = testing::TempDir("validate_clean");
  ASSERT_TRUE(WriteSynthCampaign(d.string(), o).ok());
  const Campaign c = LoadCampaign(d.string());
  const ValidationReport r = Validate(c, o.params, {"h10_a2"});
  ASSERT_EQ(r.rows.size(), 4u);
  EXPECT_TRUE(r.rows[0].train);
  EXPECT_EQ(r.held_out.count, 3);
  EXPECT_LT(r.all.max_force, 0.5);
  EXPECT_LT(r.all.max_disp, 0.5);
  EXPECT_LT(r.all.max_vel, 1.0);
  // Wrong parameters are visible.
  const ValidationReport w = Validate(c, ModelParams(ModelKind::kHuman), {});
  EXPECT_GT(w.all.max_force, 3.0);
}

}  // namespace
}  // namespace hrimpact
