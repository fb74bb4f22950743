// Identifiability (src/estimation/identifiability.cpp): on synthetic campaigns, the
// combinations the data determine, the flagged friction lever, standard errors, bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "hrimpact/data/campaign.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/data/synth.hpp"
#include "hrimpact/estimation/fit.hpp"
#include "hrimpact/estimation/validate.hpp"
#include "synth_campaign.hpp"
#include "test_files.hpp"

namespace hrimpact {
namespace {

TEST(FitTest, IdentifiabilityFlagFiresOnlyForTheFrictionLever) {
  const Campaign c = testing::SynthCampaign(
      "ident", testing::SynthOf(ModelParams(ModelKind::kPmla), 1, true, true));
  const Criterion crit(c, {0}, PresetCriterion(CriterionKind::kNormalized));
  const ModelParams p(ModelKind::kPmla);
  std::vector<std::size_t> all;
  for (auto n : p.FittedNames()) all.push_back(static_cast<std::size_t>(p.IndexOf(n)));
  const Identifiability id = AnalyzeIdentifiability(crit, p, all, true, 2);
  auto flagged = [&](const char* n) {
    return std::find(id.flagged.begin(), id.flagged.end(), n) != id.flagged.end();
  };
  for (const char* n : {"PL", "Kcoul", "Kvisc", "b"}) EXPECT_TRUE(flagged(n)) << n;
  EXPECT_FALSE(flagged("Kr"));
  EXPECT_GE(id.unidentifiable.size(), 2u);  // two exact null directions
  // Without PL (and with b fixed) the rest is identifiable.
  std::vector<std::size_t> some;
  for (const char* n : {"Kr", "br", "Kcoul", "Kvisc"})
    some.push_back(static_cast<std::size_t>(p.IndexOf(n)));
  const Identifiability id2 = AnalyzeIdentifiability(crit, p, some, true, 1);
  EXPECT_TRUE(id2.flagged.empty());
}

// One analysis: the combinations the data determine, standard errors, at-bound estimates
// not called identifiable, weak sensitivities; the summary says each.
TEST(FitTest, IdentifiabilityNamesCombinationsErrorsAndBounds) {
  const ModelParams p(ModelKind::kPmla);
  const Campaign c = testing::SynthCampaign("ident_se", testing::SynthOf(p, 3, true, false));
  const Criterion crit(c, {0}, PresetCriterion(CriterionKind::kNormalized));
  std::vector<std::size_t> all;
  std::vector<bool> at_bound;
  for (auto n : p.FittedNames()) {
    all.push_back(static_cast<std::size_t>(p.IndexOf(n)));
    at_bound.push_back(n == std::string_view("br"));
  }
  const Identifiability id = AnalyzeIdentifiability(crit, p, all, true, 2, nullptr, at_bound);
  auto has = [](const std::vector<std::string>& v, const char* n) {
    return std::find(v.begin(), v.end(), n) != v.end();
  };
  EXPECT_FALSE(has(id.identifiable, "br"));  // at a bound
  EXPECT_TRUE(has(id.identifiable, "Kr"));
  for (const char* n : {"PL", "Kcoul", "Kvisc", "b"}) EXPECT_FALSE(has(id.identifiable, n)) << n;
  // Kr: a finite error whose interval holds the true value; PL: not determined.
  const auto j_kr = std::find(id.names.begin(), id.names.end(), "Kr") - id.names.begin();
  const auto j_pl = std::find(id.names.begin(), id.names.end(), "PL") - id.names.begin();
  EXPECT_GT(id.std_error[j_kr], 0);
  EXPECT_LT(id.std_error[j_kr], 0.05);
  EXPECT_LT(id.ci_low[j_kr], p.Get("Kr"));
  EXPECT_GT(id.ci_high[j_kr], p.Get("Kr"));
  EXPECT_TRUE(std::isnan(id.std_error[j_pl]));
  ASSERT_EQ(id.combinations.size(), 2u);
  EXPECT_EQ(id.combinations[0].name, "PL·Kcoul");
  EXPECT_DOUBLE_EQ(id.combinations[0].value, p.Get("PL") * p.Get("Kcoul"));
  EXPECT_EQ(id.combinations[1].name, "b + PL·Kvisc");
  EXPECT_LT(id.combinations[1].ci_low, id.combinations[1].value);
  EXPECT_GT(id.combinations[1].ci_high, id.combinations[1].value);
  std::string text;
  for (const auto& l : IdentifiabilitySummary(id)) text += l + "\n";
  EXPECT_NE(text.find("AT BOUND"), std::string::npos) << text;
  EXPECT_NE(text.find("br"), std::string::npos);
  EXPECT_EQ(text.find("all fitted parameters are locally identifiable"), std::string::npos);
  EXPECT_NE(text.find("PL·Kcoul"), std::string::npos) << text;
  EXPECT_NE(text.find("b + PL·Kvisc"), std::string::npos) << text;
  EXPECT_NE(text.find("95 % interval"), std::string::npos) << text;
  if (!id.weak.empty()) EXPECT_NE(text.find("weak sensitivity"), std::string::npos) << text;
  // The advice no longer leaves b and Kvisc confounded.
  EXPECT_NE(id.note.find("one of b, Kvisc"), std::string::npos) << id.note;
}

}  // namespace
}  // namespace hrimpact
