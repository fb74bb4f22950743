// A fit's summary (src/estimation/fit_summary.cpp): the termination a real fit reports,
// BriefReport() on one line and FullReport() as `hrimpact fit` prints it.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "hrimpact/data/campaign.hpp"
#include "hrimpact/data/synth.hpp"
#include "hrimpact/estimation/fit.hpp"
#include "synth_campaign.hpp"

namespace hrimpact {
namespace {

// One experiment of the default PMLA, 0.2 s long.
Campaign SmallCampaign(const std::string& name) {
  SynthOptions o = testing::SynthOf(ModelParams(ModelKind::kPmla), 1, true, false);
  o.duration = 0.2;
  return testing::SynthCampaign(name, o);
}

FitSummary BudgetFit(long max_evals) {
  const Campaign c = SmallCampaign("fit_summary");
  FitOptions opt;
  opt.method = FitMethod::kFminsearch;
  opt.fit_names = {"Kr", "br"};
  opt.max_evals = max_evals;
  opt.threads = 1;
  opt.identifiability = false;
  ModelParams start(ModelKind::kPmla);
  start.Set("Kr", 5000.0);
  return Fit(c, c.Select({"h20_a3"}, "train"), start, opt);
}

// A budget of 15 evaluations stops fminsearch before its tolerances: no convergence, and
// both reports say so; the full report is the CLI's text with the caller's budget knob.
TEST(FitSummaryTest, BudgetStopIsNoConvergenceInBothReports) {
  const FitSummary s = BudgetFit(15);
  EXPECT_EQ(s.termination, TerminationType::kNoConvergence);
  EXPECT_TRUE(s.IsSolutionUsable());
  EXPECT_GE(s.evaluations, 15);  // an iteration may finish past the budget
  EXPECT_LE(s.evaluations, 15 + 4);
  const std::string brief = s.BriefReport();
  EXPECT_EQ(brief.find('\n'), std::string::npos) << brief;
  EXPECT_NE(brief.find("fminsearch fit of 2 parameters on h20_a3"), std::string::npos) << brief;
  EXPECT_NE(brief.find(std::to_string(s.evaluations) + " evaluations"), std::string::npos) << brief;
  EXPECT_NE(brief.find("termination: no_convergence"), std::string::npos) << brief;
  const std::string full = s.FullReport("--max-evals");
  EXPECT_EQ(full.rfind("fit pmla on ", 0), 0u) << full;
  EXPECT_NE(full.find("NOT CONVERGED (stopped by the budget, not the tolerances; raise "
                      "--max-evals): maximum number of function evaluations reached"),
            std::string::npos)
      << full;
  EXPECT_NE(full.find("\n  Kr "), std::string::npos) << full;
  EXPECT_EQ(full.back(), '\n');
  EXPECT_NE(s.FullReport().find("raise FitOptions::max_evals"), std::string::npos);
}

// With room to converge, fminsearch's tolerances end the search.
TEST(FitSummaryTest, ToleranceStopIsConvergence) {
  const FitSummary s = BudgetFit(0);
  EXPECT_EQ(s.termination, TerminationType::kConvergence) << s.message;
  EXPECT_NE(s.FullReport().find("converged (tolerances met): TolX and TolFun met"),
            std::string::npos);
  EXPECT_NE(s.BriefReport().find("termination: convergence"), std::string::npos);
  EXPECT_LT(s.criterion_value, s.criterion_start);
}

// A fit that cannot evaluate the model at any candidate is a failure status with the
// reason, not an exception; its values are the start's.
TEST(FitSummaryTest, UnevaluableModelIsFailure) {
  const Campaign c = SmallCampaign("fit_summary_fail");
  ModelParams start(ModelKind::kPmla);
  start.Set("J", 1e-12);
  FitOptions opt;
  opt.method = FitMethod::kFminsearch;
  opt.max_evals = 10;
  opt.threads = 1;
  const FitSummary s = Fit(c, c.Select({"h20_a3"}, "train"), start, opt);
  EXPECT_EQ(s.termination, TerminationType::kFailure);
  EXPECT_FALSE(s.IsSolutionUsable());
  EXPECT_NE(s.message.find("could not evaluate the model"), std::string::npos) << s.message;
  EXPECT_EQ(s.message.find("--"), std::string::npos) << s.message;  // no CLI flag
  EXPECT_EQ(s.params.Get("J"), 1e-12);
}

// A start that cannot be simulated ends the fit at once, whatever the method's budget:
// one evaluation (its simulations and their retries), and the message names the
// experiment, the status and the start values.
TEST(FitSummaryTest, StartThatCannotBeSimulatedStopsAtOnce) {
  const Campaign c = SmallCampaign("fit_summary_start_fails");
  ModelParams start(ModelKind::kPmla);
  start.Set("J", 1e-12);
  for (const FitMethod m : {FitMethod::kRobust, FitMethod::kSbplx}) {
    FitOptions opt;
    opt.method = m;
    const FitSummary s = Fit(c, c.Select({"h20_a3"}, "train"), start, opt);
    EXPECT_EQ(s.termination, TerminationType::kFailure);
    EXPECT_EQ(s.evaluations, 1);
    EXPECT_LE(s.simulations, 2);  // the one experiment and its retry
    EXPECT_EQ(s.failed_simulations, 1);
    EXPECT_NE(s.message.find("at its start values: experiment h20_a3: "), std::string::npos)
        << s.message;
    EXPECT_NE(s.message.find("J = 1e-12 kg m^2"), std::string::npos) << s.message;
    EXPECT_EQ(s.message.find("--"), std::string::npos) << s.message;
    EXPECT_EQ(s.params.Get("J"), 1e-12);
    EXPECT_EQ(s.train, std::vector<std::string>{"h20_a3"});
  }
}

}  // namespace
}  // namespace hrimpact
