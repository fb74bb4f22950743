// Fitting: held-out prediction targets, identifiability flag, output round trip.
#include "hrimpact/estimation/fit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "hrimpact/data/campaign.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/data/synth.hpp"
#include "hrimpact/estimation/validate.hpp"

namespace hrimpact {
namespace {

// Held-out errors of the model's peak force / max displacement against the noise-free
// truth (so that the measure is the fit's, not the noise's).
void ExpectHeldOutWithin(const ModelParams& truth, const ModelParams& fitted,
                         const std::vector<std::string>& train, double pct) {
  SynthOptions o;
  o.params = truth;
  o.noise_force = o.noise_vel = o.noise_disp = 0;
  o.duration = 0.5;
  const auto d = testing::TempDir("fit_truth");
  WriteSynthCampaign(d.string(), o);
  const Campaign clean = LoadCampaign(d.string());
  const ValidationReport r = Validate(clean, fitted, train);
  for (const auto& row : r.rows) {
    if (row.train) continue;
    EXPECT_LT(std::abs(row.err_force_pct), pct) << row.name;
    EXPECT_LT(std::abs(row.err_disp_pct), pct) << row.name;
  }
  EXPECT_EQ(r.held_out.count, static_cast<int>(r.rows.size() - train.size()));
}

TEST(FitTest, HumanFromOneExperimentPredictsHeldOut) {
  ModelParams truth(ModelKind::kHuman);
  truth.Set("Kr", 7000.0);
  truth.Set("br", 1.0);
  truth.Set("b1", 40.0);
  truth.Set("b2", 2.5);
  truth.Set("K1", 0.4);
  truth.Set("K2", 0.8);
  SynthOptions o;
  o.params = truth;
  o.seed = 3;
  const auto d = testing::TempDir("fit_human");
  WriteSynthCampaign(d.string(), o);
  const Campaign c = LoadCampaign(d.string());
  const FitResult r =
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
  ModelParams truth(ModelKind::kPmla);
  truth.Set("Kr", 6500.0);
  truth.Set("br", 15.0);
  truth.Set("b", 0.25);
  truth.Set("Kcoul", 80.0);
  truth.Set("Kvisc", 4.0);
  truth.Set("Kstat", 0.6);
  SynthOptions o;
  o.params = truth;
  o.seed = 5;
  const auto d = testing::TempDir("fit_pmla");
  WriteSynthCampaign(d.string(), o);
  const Campaign c = LoadCampaign(d.string());
  const std::vector<std::string> train{"h5_a1", "h10_a1", "h20_a3", "h30_a5"};
  const FitResult r =
      Fit(c, c.Select(train, "--train"), ModelParams(ModelKind::kPmla), FitOptions{});
  ExpectHeldOutWithin(truth, r.params, train, 3.0);
  // docs/model.md §3: PL, Kcoul, Kvisc, b cannot be separated.
  const auto& fl = r.identifiability.flagged;
  for (const char* n : {"PL", "Kcoul", "Kvisc", "b"})
    EXPECT_NE(std::find(fl.begin(), fl.end(), n), fl.end()) << n;
  for (const char* n : {"Kr", "br"}) EXPECT_EQ(std::find(fl.begin(), fl.end(), n), fl.end()) << n;
  EXPECT_FALSE(r.identifiability.note.empty());
}

TEST(FitTest, IdentifiabilityFlagFiresOnlyForTheFrictionLever) {
  SynthOptions o;
  o.params = ModelParams(ModelKind::kPmla);
  o.depths = {0.02};
  o.decels = {3};
  o.noise_force = o.noise_vel = o.noise_disp = 0;
  const auto d = testing::TempDir("ident");
  WriteSynthCampaign(d.string(), o);
  const Campaign c = LoadCampaign(d.string());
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

TEST(FitTest, CliFminsearchWritesParamsThatSimulateReads) {
  const auto d = testing::TempDir("fit_cli");
  ASSERT_EQ(testing::RunCli("synth --model human --depths 20mm --decels 3 --set Kr=8000 --out " +
                            d.string())
                .code,
            0);
  const auto out = d / "fit.toml";
  const auto r = testing::RunCli("fit --json --method fminsearch --criterion paper --campaign " +
                                 d.string() + " --output " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "fminsearch");
  EXPECT_LE(j["evaluations"].get<long>(), 200 * 6 + 8);
  EXPECT_GT(j["iterations"].get<long>(), 0);
  const auto s =
      testing::RunCli("simulate --model human --depth 20mm --decel 3 --params " + out.string());
  EXPECT_EQ(s.code, 0) << s.err;
  const ParamFile pf = LoadParamFile(out.string(), ModelKind::kHuman);
  EXPECT_NEAR(pf.params.Get("Kr"), j["parameters"][0]["value"].get<double>(), 1e-6 * 8000);
  EXPECT_EQ(ReadTrainList(out.string()), std::vector<std::string>{"h20_a3"});
  const auto bad = testing::RunCli("fit --weights 1,2 --campaign " + d.string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--weights"), std::string::npos);
}

// One analysis: the combinations the data determine, standard errors, at-bound estimates
// not called identifiable, weak sensitivities; the summary says each.
TEST(FitTest, IdentifiabilityNamesCombinationsErrorsAndBounds) {
  SynthOptions o;
  o.params = ModelParams(ModelKind::kPmla);
  o.depths = {0.02};
  o.decels = {3};
  o.seed = 3;
  const auto d = testing::TempDir("ident_se");
  WriteSynthCampaign(d.string(), o);
  const Campaign c = LoadCampaign(d.string());
  const Criterion crit(c, {0}, PresetCriterion(CriterionKind::kNormalized));
  const ModelParams& p = o.params;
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

// The text says whether the optimizer converged and why it stopped; sbplx counts its
// iterations; the CLI prints the library's identifiability summary.
TEST(FitTest, CliTextSaysTerminationAndCountsNloptIterations) {
  const auto d = testing::TempDir("fit_term");
  ASSERT_EQ(
      testing::RunCli("synth --model human --depths 20mm --decels 3 --out " + d.string()).code, 0);
  const auto r =
      testing::RunCli("fit --quiet --method fminsearch --max-evals 20 --campaign " + d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("NOT CONVERGED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("maximum number of"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("identifiable (determined by the data"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("95 % interval"), std::string::npos) << r.out;
  const auto s =
      testing::RunCli("fit --quiet --json --method sbplx --max-evals 80 --campaign " + d.string());
  ASSERT_EQ(s.code, 0) << s.err;
  const auto j = nlohmann::json::parse(s.out);
  EXPECT_GT(j["iterations"].get<long>(), 0);
  EXPECT_LE(j["iterations"].get<long>(), j["evaluations"].get<long>());
  EXPECT_FALSE(j["identifiability"]["summary"].empty());
}

// A start at which every simulation fails: the failures are counted, nothing is written,
// exit 3.
TEST(FitTest, FitThatCannotEvaluateTheModelExitsThree) {
  const auto d = testing::TempDir("fit_allfail");
  ASSERT_EQ(testing::RunCli("synth --model pmla --depths 20mm --decels 3 --out " + d.string()).code,
            0);
  testing::WriteText(d / "start.toml", "model = \"pmla\"\nJ = 1e-12\n");
  const auto out = d / "fit.toml";
  const auto r =
      testing::RunCli("fit --quiet --method fminsearch --max-evals 30 --campaign " + d.string() +
                      " --start " + (d / "start.toml").string() + " --output " + out.string());
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("could not evaluate the model"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("simulations failed"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace hrimpact
