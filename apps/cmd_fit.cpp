// hrimpact fit: parameter estimation on a campaign (docs/model.md §6).
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli_common.hpp"
#include "commands.hpp"
#include "fit_json.hpp"
#include "hrimpact/core/error.hpp"
#include "hrimpact/estimation/fit.hpp"

namespace hrimpact::cli {

namespace {
struct FitArgs : CampaignFlags {
  std::string train, fit, start, method = "robust", criterion = "normalized", weights, output,
                                 space = "log", contact_law;
  long max_evals = 0;
  unsigned seed = 1;
  bool json = false, quiet = false;
};

std::vector<std::string> SplitNames(const std::string& s) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (true) {
    const std::size_t c = s.find(',', a);
    std::string item = s.substr(a, c == std::string::npos ? std::string::npos : c - a);
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    while (!item.empty() && item.back() == ' ') item.pop_back();
    if (!item.empty()) out.push_back(item);
    if (c == std::string::npos) break;
    a = c + 1;
  }
  return out;
}

// The search's options from the flags, each refused by its flag's name.
FitOptions FitOptionsFromArgs(const FitArgs& a) {
  FitOptions o;
  o.method = ParseFitMethod(a.method, "--method");
  o.criterion = PresetCriterion(ParseCriterionKind(a.criterion, "--criterion"));
  if (!a.weights.empty()) o.criterion.weights = ParseWeights(a.weights, "--weights");
  if (a.space != "log" && a.space != "linear")
    throw InputError(fmt::format("--space: '{}' (expected log or linear)", a.space));
  o.log_space = a.space == "log";
  o.contact = a.ContactLaw();
  if (a.max_evals < 0) throw InputError("--max-evals: must be > 0");
  o.max_evals = a.max_evals;
  o.seed = a.seed;
  o.fit_names = SplitNames(a.fit);
  if (!a.fit.empty() && o.fit_names.empty()) throw InputError("--fit: empty list");
  return o;
}

// The fit's own fields as flags.
constexpr FieldFlag kFitFlags[] = {
    {"fit_names", "--fit"}, {"start", "--start"}, {"train", "--train"}};

}  // namespace

void RegisterFit(CLI::App& app) {
  auto a = std::make_shared<FitArgs>();
  CLI::App* cmd = AddCampaignCommand(
      app, "fit", "Estimate model parameters from a campaign (docs/model.md §6)", *a);
  AddOptions(
      cmd,
      {{"--train", &a->train,
        "training experiments NAME,... (default: h20_a3 if present, else the first)"},
       {"--fit", &a->fit, "parameters to fit NAME,... (default: the model's fitted ones)"},
       {"--contact-law", &a->contact_law,
        "kelvin-voigt (default, or --start's) | hunt-crossley: fits Kh, lambda (n with --fit)"},
       {"--start", &a->start, "start values and [bounds] (parameter file); default: the defaults"},
       {"--method", &a->method, "robust (default) | fminsearch (the paper's) | sbplx | mlsl"},
       {"--criterion", &a->criterion, "normalized (default) | paper"},
       {"--weights", &a->weights, "wv,wf,wd,rho1,rho2,rho3 (override the preset's)"},
       {"--space", &a->space, "log (default) | linear: coordinates of the search"},
       {"--max-evals", &a->max_evals, "criterion evaluation budget (default: the method's)"},
       {"--seed", &a->seed, "seed of the multi-start / mlsl sampling (default 1)"},
       {"--output", &a->output, "write the fitted parameter file (TOML)"},
       {"--json", &a->json, "print the result as one JSON object"},
       {"--quiet", &a->quiet, "no progress on stderr"}});
  cmd->callback([a] {
    const Campaign c = a->Load();
    {
      std::vector<std::string> inputs = CampaignFiles(c);
      inputs.push_back(a->start);
      RefuseOutputIsInput(a->output, "--output", inputs);
      if (!a->output.empty()) CheckOutputPath(a->output, "--output");  // before the fit
    }
    FitOptions o = FitOptionsFromArgs(*a);
    const std::optional<ContactLaw> law = ParseContactLawFlag(a->contact_law);
    ModelParams start(c.model, law.value_or(ContactLaw::kKelvinVoigt));
    ParamBounds bounds;
    if (!a->start.empty()) {
      ParamFile pf = LoadParamFile(a->start, c.model);
      start = pf.params;
      bounds = pf.bounds;
      if (law) start.set_contact_law(*law);
    }
    o.bounds = bounds;
    std::vector<std::string> train = SplitNames(a->train);
    if (train.empty()) train = {c.Find("h20_a3") ? "h20_a3" : c.experiments.front().name};
    const auto idx = c.Select(train, "--train");
    const auto t0 = std::chrono::steady_clock::now();
    auto last = t0;
    bool printed = false;
    if (!a->quiet)
      o.progress = [&](long evals, double best) {
        const auto now = std::chrono::steady_clock::now();
        if (now - t0 < std::chrono::seconds(1) || now - last < std::chrono::milliseconds(500))
          return;
        last = now;
        printed = true;
        std::fprintf(stderr, "fit: %.1f s, %ld evaluations, best criterion %.6g\n",
                     std::chrono::duration<double>(now - t0).count(), evals, best);
      };
    FitSummary r;
    WithFlags([&] { r = Fit(c, idx, start, o); }, kFitFlags);
    if (printed)
      std::fprintf(stderr, "fit: done in %.2f s, %ld evaluations\n", r.seconds, r.evaluations);
    if (!r.IsSolutionUsable()) throw CliExit(3, r.message + " (--start)");
    if (r.failed_simulations > 0)
      std::fprintf(stderr,
                   "hrimpact: warning: %ld of %ld simulations failed (their candidates were "
                   "rejected)\n",
                   r.failed_simulations, r.simulations);
    if (!a->output.empty()) WriteFileAtomic(a->output, FormatFitSummary(r, bounds, a->campaign));
    const std::string wrote = a->output.empty() ? "" : fmt::format("wrote {}\n", a->output);
    if (a->json) {
      nlohmann::json j = FitSummaryJson(r);
      if (!a->output.empty()) j["output"] = a->output;
      std::puts(j.dump(2).c_str());
    } else {
      std::fputs((r.FullReport("--max-evals") + wrote).c_str(), stdout);
    }
  });
}

}  // namespace hrimpact::cli
