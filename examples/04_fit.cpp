// 04: fit a model to a measurement. Load the bundled PMLA campaign, pick one experiment,
// and estimate the tissue stiffness Kr and damping br from the measured force, velocity
// and displacement; every other parameter keeps its default. The campaign is synthetic,
// so the values it was generated with (its [meta.true_params]) are printed beside the
// estimates.
#include <cstdio>

#include "hrimpact/data/campaign.hpp"
#include "hrimpact/estimation/fit.hpp"

int main() {
  // Loading aligns every experiment on its detected contact (t = 0 at the force onset).
  const hrimpact::Campaign campaign = hrimpact::LoadCampaign("../data/campaigns/pmla");
  const std::vector<std::size_t> train = campaign.Select({"h20_a3"}, "example");

  hrimpact::FitOptions options;
  options.method = hrimpact::FitMethod::kFminsearch;  // the paper's optimizer, one thread
  options.fit_names = {"Kr", "br"};
  options.threads = 1;              // a single Nelder-Mead run: the same path every time
  options.identifiability = false;  // keep the example to the fit itself
  const hrimpact::ModelParams start(hrimpact::ModelKind::kPmla);
  const hrimpact::FitSummary fit = hrimpact::Fit(campaign, train, start, options);
  if (!fit.IsSolutionUsable()) {  // no candidate could be evaluated
    std::printf("fit failed: %s\n", fit.message.c_str());
    return 3;
  }

  std::printf("experiment %s, %s fit of %zu parameters\n", fit.train[0].c_str(), fit.method.c_str(),
              fit.estimates.size());
  std::printf("param  unit        start   estimate     true\n");
  const double truth[] = {6500, 16};  // campaign.toml [meta.true_params]
  for (std::size_t i = 0; i < fit.estimates.size(); ++i) {
    const hrimpact::ParamEstimate& e = fit.estimates[i];
    std::printf("%-5s  %-6s %10.4g %10.4g %8.4g\n", e.name.c_str(), e.unit.c_str(), e.start,
                e.value, truth[i]);
  }
  // The criterion (docs/model.md §6) is what the optimizer lowered.
  std::printf("criterion %.4g -> %.4g, %s\n", fit.criterion_start, fit.criterion_value,
              fit.termination == hrimpact::TerminationType::kConvergence ? "converged"
                                                                         : "stopped by its budget");
  // The summary in one line (Ceres' BriefReport); FullReport() is what `hrimpact fit` prints.
  std::printf("%s\n", fit.BriefReport().c_str());
  return 0;
}
