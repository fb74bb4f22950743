// Fitting: parameter mapping (log space, bounds), the optimizers, reporting.
#include "hrimpact/estimation/fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <random>
#include <thread>
#include <utility>

#include "hrimpact/core/error.hpp"
#include "hrimpact/estimation/optimize.hpp"

namespace hrimpact {
namespace {

using Clock = std::chrono::steady_clock;

// Maps optimizer coordinates z to parameters: p = exp(z) (log space) or z, clamped to the
// bounds; the distance outside the bounds is penalized so that unbounded methods return.
struct Problem {
  const Criterion* crit = nullptr;
  ModelParams base;
  std::vector<std::size_t> idx;
  std::vector<double> zlo, zhi;
  bool log = true;

  ModelParams At(std::span<const double> z) const {
    ModelParams p = base;
    for (std::size_t i = 0; i < idx.size(); ++i) {
      const double v = std::clamp(z[i], zlo[i], zhi[i]);
      p.Set(idx[i], log ? std::exp(v) : v);
    }
    return p;
  }
  double Outside(std::span<const double> z) const {
    double s = 0;
    for (std::size_t i = 0; i < idx.size(); ++i) {
      const double e = z[i] < zlo[i] ? zlo[i] - z[i] : z[i] > zhi[i] ? z[i] - zhi[i] : 0.0;
      s += e * e / std::max(1e-300, (zhi[i] - zlo[i]) * (zhi[i] - zlo[i]));
    }
    return s;
  }
};

// Shared bookkeeping of a fit: evaluations, best value, progress reports.
struct Tracker {
  std::atomic<long> evals{0};
  std::mutex mu;
  double best = 1e300;
  std::vector<double> best_z;
  const std::function<void(long, double)>* progress = nullptr;

  void Offer(std::span<const double> z, double f) {
    const long n = ++evals;
    std::lock_guard<std::mutex> lock(mu);
    if (f < best) {
      best = f;
      best_z.assign(z.begin(), z.end());
    }
    if (progress && *progress && n % 200 == 0) (*progress)(n, best);
  }
  // After the criterion changed (alignment), the best so far is the given point.
  void Reset(std::span<const double> z, double f) {
    std::lock_guard<std::mutex> lock(mu);
    best = f;
    best_z.assign(z.begin(), z.end());
  }
};

// Per training experiment, the sub-sample shift in [-1.5 dt, 1.5 dt] minimizing its
// criterion for fixed parameters: a grid, then golden-section refinement.
void RefineShifts(Criterion& crit, const ModelParams& p, CriterionScratch& s) {
  for (std::size_t k = 0; k < crit.experiments().size(); ++k) {
    const double dt = crit.SampleSpacing(k);
    auto c = [&](double d) {
      crit.SetShift(k, d);
      return crit.EvaluateOne(k, p, s);
    };
    const int m = 12;
    double best_d = 0, best_c = c(0.0);
    for (int i = -m; i <= m; ++i) {
      const double d = 1.5 * dt * i / m;
      const double v = c(d);
      if (v < best_c) {
        best_c = v;
        best_d = d;
      }
    }
    double a = best_d - 1.5 * dt / m, b = best_d + 1.5 * dt / m;
    const double g = 0.5 * (std::sqrt(5.0) - 1);
    double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = c(x1), f2 = c(x2);
    for (int it = 0; it < 12; ++it) {
      if (f1 < f2) {
        b = x2;
        x2 = x1;
        f2 = f1;
        x1 = b - g * (b - a);
        f1 = c(x1);
      } else {
        a = x1;
        x1 = x2;
        f1 = f2;
        x2 = a + g * (b - a);
        f2 = c(x2);
      }
    }
    const double d = f1 < f2 ? x1 : x2;
    const double fd = std::min(f1, f2);
    crit.SetShift(k, fd < best_c ? d : best_d);
  }
}

Objective MakeObjective(const Problem& pb, CriterionScratch& scratch, Tracker& tr) {
  return [&pb, &scratch, &tr](std::span<const double> z) {
    double f = pb.crit->Evaluate(pb.At(z), scratch);
    const double out = pb.Outside(z);
    if (out > 0) f += (1 + std::abs(f)) * 100 * out;
    tr.Offer(z, f);
    return f;
  };
}

// Nelder–Mead from z0 restarted on its own result until it stops improving.
OptimResult LocalWithRestarts(const Objective& f, std::vector<double> z0, double step,
                              long budget) {
  OptimResult best;
  best.x = z0;
  best.fval = f(z0);
  best.evaluations = 1;
  const std::size_t n = z0.size();
  for (int run = 0; run < 12 && best.evaluations < budget; ++run) {
    FminsearchOptions o;
    o.tol_x = 1e-6;
    o.tol_fun = 1e-12 * std::max(1e-30, std::abs(best.fval));
    o.tol_fun = std::max(o.tol_fun, 1e-300);
    o.max_iter = 1000000;
    o.max_evals = std::max<long>(static_cast<long>(2 * n + 4), budget - best.evaluations);
    o.initial_step.assign(n, run == 0 ? step : step * std::pow(0.5, std::min(run, 3)));
    const OptimResult r = Fminsearch(f, best.x, o);
    best.evaluations += r.evaluations;
    best.iterations += r.iterations;
    const double gain = best.fval - r.fval;
    if (r.fval < best.fval) {
      best.x = r.x;
      best.fval = r.fval;
    }
    best.termination = r.termination;
    best.message = r.message;
    if (run >= 1 && !(gain > 1e-7 * std::abs(best.fval))) break;
  }
  return best;
}

unsigned ThreadCount(unsigned requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  return std::min(2u, hw);
}

// The fitted coordinates: which parameters, their bounds and start values (refused by the
// field they came from), and the estimates' table.
void SetUpProblem(const ModelParams& start, const FitOptions& opt, Problem& pb, FitSummary& out) {
  pb.base = start;
  pb.log = opt.log_space;
  std::vector<std::string> names = opt.fit_names;
  if (names.empty())
    for (auto n : start.FittedNames()) names.emplace_back(n);
  for (const auto& [bn, b] : opt.bounds)
    if (start.IndexOf(bn) < 0) throw InputError(fmt::format("bounds: unknown parameter '{}'", bn));
  for (const auto& n : names) {
    const int i = start.IndexOf(n);
    if (i < 0) {
      std::string known;
      for (const auto& inf : start.Info())
        known += (known.empty() ? "" : ", ") + std::string(inf.name);
      throw InputError(fmt::format("fit_names: unknown {} parameter '{}' (expected one of {})",
                                   ModelName(start.kind()), n, known));
    }
    const auto ui = static_cast<std::size_t>(i);
    if (std::find(pb.idx.begin(), pb.idx.end(), ui) != pb.idx.end()) continue;
    const ParamInfo& info = start.Info()[ui];
    double lo = info.lower, hi = info.upper;
    if (auto it = opt.bounds.find(n); it != opt.bounds.end()) std::tie(lo, hi) = it->second;
    double v = start.Get(ui);
    if (v == 0 && info.allow_zero) v = lo;
    if (!(v >= lo && v <= hi))
      throw InputError(fmt::format("start: {} = {} is outside its bounds [{}, {}]", n, v, lo, hi));
    pb.idx.push_back(ui);
    pb.zlo.push_back(opt.log_space ? std::log(lo) : lo);
    pb.zhi.push_back(opt.log_space ? std::log(hi) : hi);
    pb.base.Set(ui, v);
    out.estimates.push_back({n, std::string(info.unit), v, v, lo, hi, false});
  }
}

// The robust method: a parallel multi-start Nelder–Mead, then alignment and polish.
OptimResult Robust(const Problem& pb, const std::vector<double>& z0, const FitOptions& opt,
                   std::vector<CriterionScratch>& scratch, Tracker& tr, Criterion& crit,
                   unsigned threads) {
  const std::size_t n = z0.size();
  OptimResult best;
  // Phase 1 (parallel): Nelder–Mead with restarts from the start and from seeded
  // points in a box of a factor 3 around it.
  const long total = opt.max_evals > 0 ? opt.max_evals : 1500L * static_cast<long>(n);
  const int n_starts = 6;
  const long per_start = std::max<long>(50, total / (2 * n_starts));
  std::vector<std::vector<double>> starts{z0};
  std::mt19937_64 rng(opt.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int s = 1; s < n_starts; ++s) {
    std::vector<double> z = z0;
    for (std::size_t i = 0; i < n; ++i) {
      const double span = opt.log_space ? std::log(3.0) : 0.5 * std::abs(z0[i]);
      z[i] = std::clamp(z0[i] + span * u(rng), pb.zlo[i], pb.zhi[i]);
    }
    starts.push_back(z);
  }
  std::vector<OptimResult> results(starts.size());
  std::atomic<std::size_t> next{0};
  auto work = [&](unsigned t) {
    const Objective f = MakeObjective(pb, scratch[t], tr);
    for (std::size_t k; (k = next++) < starts.size();)
      results[k] = LocalWithRestarts(f, starts[k], 0.1, per_start);
  };
  {
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& th : pool) th.join();
  }
  std::size_t kb = 0;
  long iters = 0;
  for (std::size_t k = 0; k < results.size(); ++k) {
    iters += results[k].iterations;
    if (results[k].fval < results[kb].fval) kb = k;
  }
  // Phase 2: sub-sample alignment of each training experiment on the model (the onset
  // is only known to a sample), then polish; twice.
  best = results[kb];
  const Objective f0 = MakeObjective(pb, scratch[0], tr);
  for (int round = 0; round < 2; ++round) {
    RefineShifts(crit, pb.At(best.x), scratch[0]);
    const long left = std::max<long>(100, (total - tr.evals.load()) / (2 - round));
    OptimResult pol = LocalWithRestarts(f0, best.x, round == 0 ? 0.05 : 0.02, left);
    iters += pol.iterations;
    best.x = pol.x;
    best.fval = pol.fval;
    best.termination = pol.termination;
    best.message = pol.message;
  }
  tr.Reset(best.x, best.fval);
  best.iterations = iters;
  best.message = fmt::format(
      "best of {} starts (start {}), aligned, polished; the polish "
      "stopped: {}",
      starts.size(), kb, best.message);
  return best;
}

OptimResult Optimize(const Problem& pb, const std::vector<double>& z0, const FitOptions& opt,
                     std::vector<CriterionScratch>& scratch, Tracker& tr, Criterion& crit,
                     unsigned threads) {
  const std::size_t n = z0.size();
  OptimResult best;
  switch (opt.method) {
    case FitMethod::kFminsearch: {
      FminsearchOptions o;  // MATLAB's defaults
      if (opt.max_evals > 0) o.max_evals = o.max_iter = opt.max_evals;
      // In log space "5 % of each parameter" is a step of log(1.05) in every coordinate.
      if (opt.log_space) o.initial_step.assign(n, std::log(1.05));
      best = Fminsearch(MakeObjective(pb, scratch[0], tr), z0, o);
      break;
    }
    case FitMethod::kSbplx:
    case FitMethod::kMlsl: {
      NloptOptions o;
      o.lower = pb.zlo;
      o.upper = pb.zhi;
      o.max_evals = opt.max_evals > 0                 ? opt.max_evals
                    : opt.method == FitMethod::kSbplx ? 20000
                                                      : 500L * static_cast<long>(n);
      o.seed = opt.seed;
      o.xtol_rel = 1e-7;
      o.ftol_rel = 1e-10;
      const Objective f = MakeObjective(pb, scratch[0], tr);
      best = opt.method == FitMethod::kSbplx ? NloptSbplx(f, z0, o) : NloptMlsl(f, z0, o);
      break;
    }
    case FitMethod::kRobust: {
      best = Robust(pb, z0, opt, scratch, tr, crit, threads);
      break;
    }
  }
  return best;
}

// The first training experiment that fails at the problem's start point: its name, the
// simulation's status and message (cause and time) and the parameter values (all of
// them: a parameter that is not fitted may be the cause).
std::string FirstFailure(const Campaign& campaign, const Criterion& crit, const Problem& pb) {
  std::string values;
  for (std::size_t i = 0; i < pb.base.Info().size(); ++i) {
    const ParamInfo& info = pb.base.Info()[i];
    const bool unit = !info.unit.empty() && info.unit != "1";  // "1": dimensionless
    values += fmt::format("{}{} = {:g}{}{}", i ? ", " : "", info.name, pb.base.Get(i),
                          unit ? " " : "", unit ? info.unit : "");
  }
  CriterionScratch s;
  for (std::size_t k = 0; k < crit.experiments().size(); ++k) {
    if (crit.EvaluateOne(k, pb.base, s) < Criterion::kFailedValue) continue;
    const SimResult& r = s.ws.result;
    return fmt::format("experiment {}: {}{}{} with {}",
                       campaign.experiments[crit.experiments()[k]].name, SimStatusName(r.status),
                       r.message.empty() ? "" : ": ", r.message, values);
  }
  return fmt::format("a simulation failed with {}", values);
}

}  // namespace

namespace {
// Each method's name, in the order the messages list them.
constexpr std::pair<FitMethod, std::string_view> kFitMethodNames[] = {
    {FitMethod::kRobust, "robust"},
    {FitMethod::kFminsearch, "fminsearch"},
    {FitMethod::kSbplx, "sbplx"},
    {FitMethod::kMlsl, "mlsl"}};
}  // namespace

std::string_view FitMethodName(FitMethod m) {
  for (const auto& [method, name] : kFitMethodNames)
    if (method == m) return name;
  return "?";
}

FitMethod ParseFitMethod(const std::string& t, std::string_view flag) {
  for (const auto& [method, name] : kFitMethodNames)
    if (name == t) return method;
  throw InputError(
      fmt::format("{}: unknown method '{}' (expected robust, fminsearch, sbplx, mlsl)", flag, t));
}

FitSummary Fit(const Campaign& campaign, const std::vector<std::size_t>& train,
               const ModelParams& start, const FitOptions& opt) {
  const auto t0 = Clock::now();
  if (train.empty()) throw InputError("train: no training experiments");
  if (start.kind() != campaign.model)
    throw InputError(fmt::format("start: parameters are for '{}' but the campaign is '{}'",
                                 ModelName(start.kind()), ModelName(campaign.model)));
  Problem pb;
  FitSummary out;
  SetUpProblem(start, opt, pb, out);
  const std::size_t n = pb.idx.size();
  if (n == 0) throw InputError("fit_names: no parameters to fit");
  Criterion crit(campaign, train, opt.criterion, opt.contact);
  pb.crit = &crit;
  std::vector<double> z0(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = pb.base.Get(pb.idx[i]);
    z0[i] = opt.log_space ? std::log(v) : v;
  }
  Tracker tr;
  tr.progress = &opt.progress;
  const unsigned threads = ThreadCount(opt.threads);
  std::vector<CriterionScratch> scratch(std::max(1u, threads));
  auto failure = [&](std::string message) {
    out.message = std::move(message);
    out.params = start;
    out.termination = TerminationType::kFailure;
    out.method = std::string(FitMethodName(opt.method));
    out.criterion = opt.criterion;
    out.log_space = opt.log_space;
    out.campaign = campaign.dir;
    out.warnings = campaign.warnings;
    out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    for (std::size_t k : train) out.train.push_back(campaign.experiments[k].name);
    return out;
  };
  {
    CriterionScratch s;
    out.criterion_start = crit.Evaluate(pb.base, s);
    out.simulations += s.simulations;
    out.failed_simulations += s.failed_simulations;
    out.evaluations = 1;
    // Every candidate starts from here: a start that cannot be simulated would only
    // spend the whole budget on failing neighbours. Stop now and say why.
    if (out.criterion_start >= Criterion::kFailedValue)
      return failure(fmt::format(
          "the fit could not evaluate the model at its start values: {} ({} of {} simulations "
          "failed); check the start values",
          FirstFailure(campaign, crit, pb), out.failed_simulations, out.simulations));
  }

  const OptimResult best = Optimize(pb, z0, opt, scratch, tr, crit, threads);
  // The tracker's best (never worse than the optimizer's answer).
  std::vector<double> zb = best.x;
  double fb = best.fval;
  if (tr.best < fb && !tr.best_z.empty()) {
    zb = tr.best_z;
    fb = tr.best;
  }
  out.params = pb.At(zb);
  out.criterion_value = fb;
  out.iterations = best.iterations;
  out.evaluations = tr.evals.load();
  out.termination = best.termination;
  out.message = best.message;
  out.method = std::string(FitMethodName(opt.method));
  out.criterion = opt.criterion;
  out.log_space = opt.log_space;
  out.campaign = campaign.dir;
  out.warnings = campaign.warnings;
  for (const auto& s : scratch) {
    out.simulations += s.simulations;
    out.failed_simulations += s.failed_simulations;
  }
  if (fb >= Criterion::kFailedValue)
    return failure(fmt::format(
        "the fit could not evaluate the model: every one of the {} candidate parameter sets had "
        "a failed simulation ({} of {} simulations failed); check the start values",
        out.evaluations, out.failed_simulations, out.simulations));
  for (std::size_t i = 0; i < n; ++i) {
    auto& e = out.estimates[i];
    e.value = out.params.Get(pb.idx[i]);
    const double zi = std::clamp(zb[i], pb.zlo[i], pb.zhi[i]);
    const double tol = 1e-3 * (opt.log_space ? 1.0 : (pb.zhi[i] - pb.zlo[i]));
    e.at_bound = zi - pb.zlo[i] < tol || pb.zhi[i] - zi < tol;
  }
  for (std::size_t k : train) out.train.push_back(campaign.experiments[k].name);
  for (std::size_t k = 0; k < train.size(); ++k) out.time_shifts.push_back(crit.Shift(k));
  if (opt.identifiability) {
    SimOptions so = Criterion::FitSimOptions();
    so.rtol = 1e-9;
    Criterion fine(campaign, train, opt.criterion, opt.contact, so);
    for (std::size_t k = 0; k < train.size(); ++k) fine.SetShift(k, crit.Shift(k));
    long sims = 0;
    std::vector<bool> at_bound;
    for (const auto& e : out.estimates) at_bound.push_back(e.at_bound);
    out.identifiability =
        AnalyzeIdentifiability(fine, out.params, pb.idx, opt.log_space, threads, &sims, at_bound);
    out.simulations += sims;
  }
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

std::string FormatFitSummary(const FitSummary& r, const ParamBounds& bounds,
                             const std::string& campaign_dir) {
  std::string header = fmt::format(
      "Fitted by `hrimpact fit` (method {}, criterion {}) on {}: {}\n"
      "criterion {:.6g} (start {:.6g}), {} iterations, {} evaluations, {} simulations, {:.2f} s",
      r.method, CriterionName(r.criterion.kind), campaign_dir, fmt::join(r.train, ","),
      r.criterion_value, r.criterion_start, r.iterations, r.evaluations, r.simulations, r.seconds);
  std::string text = FormatParamFile(r.params, bounds, header);
  text += "\n[meta]\n";
  text += fmt::format("generator = \"hrimpact fit\"\nmethod = \"{}\"\ncriterion = \"{}\"\n",
                      r.method, CriterionName(r.criterion.kind));
  text += fmt::format("criterion_value = {}\niterations = {}\nevaluations = {}\nsimulations = {}\n",
                      r.criterion_value, r.iterations, r.evaluations, r.simulations);
  std::string tr;
  for (const auto& t : r.train) tr += (tr.empty() ? "" : ", ") + fmt::format("\"{}\"", t);
  text += fmt::format("train = [{}]\n", tr);
  std::string fl;
  for (const auto& e : r.estimates)
    if (!r.identifiability.names.empty() &&
        std::find(r.identifiability.identifiable.begin(), r.identifiability.identifiable.end(),
                  e.name) == r.identifiability.identifiable.end())
      fl += (fl.empty() ? "" : ", ") + fmt::format("\"{}\"", e.name);
  text += fmt::format("not_identifiable = [{}]\n", fl);
  text += fmt::format("converged = {}\n",
                      r.termination == TerminationType::kConvergence ? "true" : "false");
  return text;
}

}  // namespace hrimpact
