// hrimpact fit: parameter estimation on a campaign (docs/model.md §6).
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hrimpact/core/error.hpp"
#include "hrimpact/estimation/fit.hpp"

namespace hrimpact::cli {

namespace {
struct FitArgs {
  std::string campaign, train, fit, start, method = "robust", criterion = "normalized", weights,
                                           output, space = "log", contact = "bilateral";
  long max_evals = 0;
  double filter_hz = 0;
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

nlohmann::json IdentJson(const Identifiability& id) {
  nlohmann::json j;
  j["names"] = id.names;
  j["sensitivity"] = id.sensitivity;
  j["singular_values"] = id.singular_values;
  j["correlation"] = id.correlation;
  nlohmann::json u = nlohmann::json::array();
  for (const auto& c : id.unidentifiable)
    u.push_back(
        {{"params", c.params}, {"direction", c.direction}, {"singular_value", c.singular_value}});
  j["unidentifiable"] = u;
  nlohmann::json p = nlohmann::json::array();
  for (const auto& c : id.correlated) p.push_back({{"a", c.a}, {"b", c.b}, {"r", c.r}});
  j["correlated"] = p;
  j["flagged"] = id.flagged;
  j["weak"] = id.weak;
  j["identifiable"] = id.identifiable;
  j["at_bound"] = id.at_bound;
  auto num = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  nlohmann::json se = nlohmann::json::array(), lo = nlohmann::json::array(),
                 hi = nlohmann::json::array();
  for (std::size_t k = 0; k < id.std_error.size(); ++k) {
    se.push_back(num(id.std_error[k]));
    lo.push_back(num(id.ci_low[k]));
    hi.push_back(num(id.ci_high[k]));
  }
  j["std_error"] = se;
  j["std_error_kind"] = id.log_space ? "relative (of log p)" : "absolute";
  j["ci95_low"] = lo;
  j["ci95_high"] = hi;
  j["residual_sigma"] = num(id.residual_sigma);
  nlohmann::json comb = nlohmann::json::array();
  for (const auto& c : id.combinations)
    comb.push_back({{"name", c.name},
                    {"unit", c.unit},
                    {"value", c.value},
                    {"ci95_low", c.ci_low},
                    {"ci95_high", c.ci_high}});
  j["combinations"] = comb;
  j["note"] = id.note;
  j["summary"] = IdentifiabilitySummary(id);
  return j;
}

}  // namespace

void RegisterFit(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("fit", "Estimate model parameters from a campaign (docs/model.md §6)");
  auto a = std::make_shared<FitArgs>();
  cmd->add_option("--campaign", a->campaign, "campaign folder (campaign.toml + CSVs)")->required();
  cmd->add_option("--train", a->train,
                  "training experiments NAME,... (default: h20_a3 if present, else the first)");
  cmd->add_option("--fit", a->fit, "parameters to fit NAME,... (default: the model's fitted ones)");
  cmd->add_option("--start", a->start,
                  "start values and [bounds] (parameter file); default: the defaults");
  cmd->add_option("--method", a->method,
                  "robust (default) | fminsearch (the paper's) | sbplx | mlsl");
  cmd->add_option("--criterion", a->criterion, "normalized (default) | paper");
  cmd->add_option("--weights", a->weights, "wv,wf,wd,rho1,rho2,rho3 (override the preset's)");
  cmd->add_option("--space", a->space, "log (default) | linear: coordinates of the search");
  cmd->add_option("--contact", a->contact, "bilateral (default) | unilateral");
  cmd->add_option("--max-evals", a->max_evals,
                  "criterion evaluation budget (default: the method's)");
  cmd->add_option("--filter-hz", a->filter_hz, "zero-phase low-pass of the measurements [Hz]");
  cmd->add_option("--seed", a->seed, "seed of the multi-start / mlsl sampling (default 1)");
  cmd->add_option("--output", a->output, "write the fitted parameter file (TOML)");
  cmd->add_flag("--json", a->json, "print the result as one JSON object");
  cmd->add_flag("--quiet", a->quiet, "no progress on stderr");
  cmd->callback([a] {
    const Campaign c = LoadCampaignFlag(a->campaign, a->filter_hz);
    {
      std::vector<std::string> inputs = CampaignFiles(c);
      inputs.push_back(a->start);
      RefuseOutputIsInput(a->output, "--output", inputs);
    }
    FitOptions o;
    o.method = ParseFitMethod(a->method, "--method");
    o.criterion = PresetCriterion(ParseCriterionKind(a->criterion, "--criterion"));
    if (!a->weights.empty()) o.criterion.weights = ParseWeights(a->weights, "--weights");
    if (a->space != "log" && a->space != "linear")
      throw InputError(fmt::format("--space: '{}' (expected log or linear)", a->space));
    o.log_space = a->space == "log";
    o.contact = ParseContactFlag(a->contact);
    if (a->max_evals < 0) throw InputError("--max-evals: must be > 0");
    o.max_evals = a->max_evals;
    o.seed = a->seed;
    o.fit_names = SplitNames(a->fit);
    if (!a->fit.empty() && o.fit_names.empty()) throw InputError("--fit: empty list");
    ModelParams start(c.model);
    ParamBounds bounds;
    if (!a->start.empty()) {
      ParamFile pf = LoadParamFile(a->start, c.model);
      start = pf.params;
      bounds = pf.bounds;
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
    const FitResult r = Fit(c, idx, start, o);
    if (printed)
      std::fprintf(stderr, "fit: done in %.2f s, %ld evaluations\n", r.seconds, r.evaluations);
    if (!r.failure.empty()) throw CliExit(3, r.failure);
    if (r.failed_simulations > 0)
      std::fprintf(stderr,
                   "hrimpact: warning: %ld of %ld simulations failed (their candidates were "
                   "rejected)\n",
                   r.failed_simulations, r.simulations);
    if (!a->output.empty()) WriteFileAtomic(a->output, FormatFitResult(r, bounds, a->campaign));
    if (a->json) {
      nlohmann::json j;
      j["model"] = std::string(ModelName(c.model));
      j["campaign"] = a->campaign;
      j["method"] = r.method;
      j["criterion"] = std::string(CriterionName(r.criterion.kind));
      const Weights& w = r.criterion.weights;
      j["weights"] = {w.w_vel, w.w_force, w.w_disp, w.rho_vel, w.rho_force, w.rho_disp};
      j["log_space"] = o.log_space;
      j["train"] = r.train;
      j["criterion_start"] = r.criterion_start;
      j["criterion_value"] = r.criterion_value;
      j["iterations"] = r.iterations;
      j["evaluations"] = r.evaluations;
      j["simulations"] = r.simulations;
      j["failed_simulations"] = r.failed_simulations;
      j["warnings"] = c.warnings;
      j["seconds"] = r.seconds;
      j["converged"] = r.converged;
      j["message"] = r.message;
      nlohmann::json ps = nlohmann::json::array();
      for (const auto& e : r.estimates)
        ps.push_back({{"name", e.name},
                      {"unit", e.unit},
                      {"start", e.start},
                      {"value", e.value},
                      {"lower", e.lower},
                      {"upper", e.upper},
                      {"at_bound", e.at_bound}});
      j["parameters"] = ps;
      j["time_shifts"] = r.time_shifts;
      j["identifiability"] = IdentJson(r.identifiability);
      if (!a->output.empty()) j["output"] = a->output;
      std::puts(j.dump(2).c_str());
      return;
    }
    std::string t = fmt::format(
        "fit {} on {}: method {}, criterion {}, {} space\n"
        "  training: {} ({} experiment{})\n"
        "  {} iterations, {} criterion evaluations, {} simulations ({} failed), {:.2f} s\n"
        "  criterion {:.6g} -> {:.6g}\n"
        "  {}: {}\n",
        ModelName(c.model), a->campaign, r.method, CriterionName(r.criterion.kind), a->space,
        fmt::join(r.train, ","), r.train.size(), r.train.size() == 1 ? "" : "s", r.iterations,
        r.evaluations, r.simulations, r.failed_simulations, r.seconds, r.criterion_start,
        r.criterion_value,
        r.converged
            ? "converged (tolerances met)"
            : "NOT CONVERGED (stopped by the budget, not the tolerances; raise --max-evals)",
        r.message);
    t += fmt::format("  {:<8} {:>13} {:>13}  {:<10} {}\n", "param", "start", "fitted", "unit",
                     "bounds");
    for (const auto& e : r.estimates)
      t += fmt::format("  {:<8} {:>13.6g} {:>13.6g}  {:<10} [{:g}, {:g}]{}\n", e.name, e.start,
                       e.value, e.unit, e.lower, e.upper, e.at_bound ? "  AT BOUND" : "");
    t += "  contact after the detected onset [ms]:";
    for (std::size_t k = 0; k < r.train.size(); ++k)
      t += fmt::format(" {} {:+.3f}", r.train[k], r.time_shifts[k] * 1e3);
    t += "\n";
    for (const auto& line : IdentifiabilitySummary(r.identifiability)) t += line + "\n";
    if (!a->output.empty()) t += fmt::format("wrote {}\n", a->output);
    std::fputs(t.c_str(), stdout);
  });
}

}  // namespace hrimpact::cli
