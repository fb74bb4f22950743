// Validation report: errors vanish for the true parameters on clean data, train marking.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "hrimpact/campaign.hpp"
#include "hrimpact/params_io.hpp"
#include "hrimpact/synth.hpp"
#include "hrimpact/validate.hpp"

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
  WriteSynthCampaign(d.string(), o);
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

TEST(ValidateTest, CliJsonHasRowsAndSummary) {
  const auto d = testing::TempDir("validate_cli");
  ASSERT_EQ(testing::RunCli("synth --model pmla --depths 10mm,20mm --decels 3 --out " + d.string()).code, 0);
  const auto p = d / "p.toml";
  WriteFileAtomic(p.string(), FormatParamFile(ModelParams(ModelKind::kPmla)));
  const auto r = testing::RunCli("validate --json --train h20_a3 --campaign " + d.string() + " --params " + p.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["experiments"].size(), 2u);
  EXPECT_EQ(j["experiments"][1]["train"], true);
  EXPECT_EQ(j["experiments"][0]["vel_channel"], "omega");
  EXPECT_EQ(j["summary"]["held_out"]["count"], 1);
  EXPECT_LT(std::abs(j["experiments"][1]["err_peak_force_pct"].get<double>()), 2.0);
  const auto bad = testing::RunCli("validate --train h99 --campaign " + d.string() + " --params " + p.string());
  EXPECT_EQ(bad.code, 2);
}

}  // namespace
}  // namespace hrimpact
