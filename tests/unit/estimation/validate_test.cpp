// Validation report: errors vanish for the true parameters on clean data, train marking.
#include "hrimpact/estimation/validate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "hrimpact/data/campaign.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/data/synth.hpp"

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
  ASSERT_EQ(
      testing::RunCli("synth --model pmla --depths 10mm,20mm --decels 3 --out " + d.string()).code,
      0);
  const auto p = d / "p.toml";
  WriteFileAtomic(p.string(), FormatParamFile(ModelParams(ModelKind::kPmla)));
  const auto r = testing::RunCli("validate --json --train h20_a3 --campaign " + d.string() +
                                 " --params " + p.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["experiments"].size(), 2u);
  EXPECT_EQ(j["experiments"][1]["train"], true);
  EXPECT_EQ(j["experiments"][0]["vel_channel"], "omega");
  EXPECT_EQ(j["summary"]["held_out"]["count"], 1);
  EXPECT_LT(std::abs(j["experiments"][1]["err_peak_force_pct"].get<double>()), 2.0);
  const auto bad =
      testing::RunCli("validate --train h99 --campaign " + d.string() + " --params " + p.string());
  EXPECT_EQ(bad.code, 2);
}

// A channel the campaign lacks is no perfect match: — in text, null in JSON, not in the
// summaries.
TEST(ValidateTest, AbsentChannelsAreNotZeroErrorMatches) {
  const auto d = testing::TempDir("validate_absent");
  ASSERT_EQ(testing::RunCli("synth --model pmla --depths 20mm --decels 3 --out " + d.string()).code,
            0);
  // Keep t and force only.
  std::string csv = "t,force\n";
  {
    std::ifstream in(d / "h20_a3.csv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      const auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
      csv += line.substr(0, c2) + "\n";
    }
  }
  testing::WriteText(d / "h20_a3.csv", csv);
  const Campaign c = LoadCampaign(d.string());
  const ValidationReport rep = Validate(c, ModelParams(ModelKind::kPmla), {});
  ASSERT_EQ(rep.rows.size(), 1u);
  EXPECT_FALSE(rep.rows[0].has_vel);
  EXPECT_TRUE(std::isnan(rep.rows[0].err_vel_pct));
  EXPECT_EQ(rep.all.count_vel, 0);
  EXPECT_TRUE(std::isnan(rep.all.mean_vel));
  EXPECT_TRUE(std::isnan(rep.all.max_disp));
  const auto p = d / "p.toml";
  WriteFileAtomic(p.string(), FormatParamFile(ModelParams(ModelKind::kPmla)));
  const std::string args = " --campaign " + d.string() + " --params " + p.string();
  const auto j = nlohmann::json::parse(testing::RunCli("validate --json" + args).out);
  const auto& row = j["experiments"][0];
  EXPECT_TRUE(row["peak_vel_meas"].is_null());
  EXPECT_TRUE(row["err_peak_vel_pct"].is_null());
  EXPECT_TRUE(row["err_max_disp_pct"].is_null());
  EXPECT_TRUE(row["rmse"]["disp"].is_null());
  EXPECT_TRUE(j["summary"]["all"]["mean_abs_err_vel_pct"].is_null());
  EXPECT_FALSE(j["summary"]["all"]["mean_abs_err_force_pct"].is_null());
  const auto t = testing::RunCli("validate" + args);
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_EQ(t.out.find("+0.00"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("peak v —, max disp —"), std::string::npos) << t.out;
}

// Units in the header: the PMLA compares the gyroscope's ω [rad/s], the human arm v [m/s].
TEST(ValidateTest, HeaderNamesTheVelocityAndItsUnit) {
  const auto d = testing::TempDir("validate_units");
  ASSERT_EQ(testing::RunCli("synth --model pmla --depths 20mm --decels 3 --out " + d.string()).code,
            0);
  const auto p = d / "p.toml";
  WriteFileAtomic(p.string(), FormatParamFile(ModelParams(ModelKind::kPmla)));
  const auto t = testing::RunCli("validate --campaign " + d.string() + " --params " + p.string());
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("ω meas"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("[rad/s]"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("[%]"), std::string::npos) << t.out;
}

}  // namespace
}  // namespace hrimpact
