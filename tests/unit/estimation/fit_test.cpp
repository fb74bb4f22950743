// Fitting: held-out prediction targets of the fitted parameters.
#include "hrimpact/estimation/fit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "hrimpact/data/campaign.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/data/synth.hpp"
#include "hrimpact/estimation/validate.hpp"
#include "synth_campaign.hpp"
#include "test_files.hpp"

namespace hrimpact {
namespace {

// Held-out errors of the model's peak force / max displacement against the noise-free
// truth (so that the measure is the fit's, not the noise's).
void ExpectHeldOutWithin(const ModelParams& truth, const ModelParams& fitted,
                         const std::vector<std::string>& train, double pct) {
  SynthOptions o = testing::SynthOf(truth, 1, false, true);
  o.duration = 0.5;
  const Campaign clean = testing::SynthCampaign("fit_truth", o);
  const ValidationReport r = Validate(clean, fitted, train);
  for (const auto& row : r.rows) {
    if (row.train) continue;
    EXPECT_LT(std::abs(row.err_force_pct), pct) << row.name;
    EXPECT_LT(std::abs(row.err_disp_pct), pct) << row.name;
  }
  EXPECT_EQ(r.held_out.count, static_cast<int>(r.rows.size() - train.size()));
}

TEST(FitTest, HumanFromOneExperimentPredictsHeldOut) {
  const ModelParams truth = testing::ParamsWith(
      ModelKind::kHuman,
      {{"Kr", 7000}, {"br", 1}, {"b1", 40}, {"b2", 2.5}, {"K1", 0.4}, {"K2", 0.8}});
  const Campaign c = testing::SynthCampaign("fit_human", testing::SynthOf(truth, 3, false, false));
  const FitSummary r =
      Fit(c, c.Select({"h20_a3"}, "--train"), ModelParams(ModelKind::kHuman), FitOptions{});
  EXPECT_LT(r.criterion_value, r.criterion_start);
  EXPECT_EQ(r.estimates.size(), 6u);
  ExpectHeldOutWithin(truth, r.params, {"h20_a3"}, 3.0);
  // And against the noisy measurements themselves.
  const ValidationReport v = Validate(c, r.params, r.train);
  EXPECT_LT(v.held_out.max_force, 3.0);
  EXPECT_LT(v.held_out.max_disp, 3.0);
}

TEST(FitTest, PmlaFromFourExperimentsPredictsHeldOutAndFlagsFriction) {
  const ModelParams truth = testing::ParamsWith(
      ModelKind::kPmla,
      {{"Kr", 6500}, {"br", 15}, {"b", 0.25}, {"Kcoul", 80}, {"Kvisc", 4}, {"Kstat", 0.6}});
  const Campaign c = testing::SynthCampaign("fit_pmla", testing::SynthOf(truth, 5, false, false));
  const std::vector<std::string> train{"h5_a1", "h10_a1", "h20_a3", "h30_a5"};
  const FitSummary r =
      Fit(c, c.Select(train, "--train"), ModelParams(ModelKind::kPmla), FitOptions{});
  ExpectHeldOutWithin(truth, r.params, train, 3.0);
  // docs/model.md §3: PL, Kcoul, Kvisc, b cannot be separated.
  const auto& fl = r.identifiability.flagged;
  for (const char* n : {"PL", "Kcoul", "Kvisc", "b"})
    EXPECT_NE(std::find(fl.begin(), fl.end(), n), fl.end()) << n;
  for (const char* n : {"Kr", "br"}) EXPECT_EQ(std::find(fl.begin(), fl.end(), n), fl.end()) << n;
  EXPECT_FALSE(r.identifiability.note.empty());
}

}  // namespace
}  // namespace hrimpact
