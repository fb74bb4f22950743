// Parameter estimation on a campaign (docs/model.md §6): criterion, optimizers, identifiability.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "hrimpact/core/params.hpp"
#include "hrimpact/data/campaign.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/estimation/criterion.hpp"
#include "hrimpact/estimation/optimize.hpp"

namespace hrimpact {

/// Optimizers.
enum class FitMethod {
  kRobust,      ///< default: Nelder–Mead with restarts from the start, seeded multi-start
                ///< in a log box around it (parallel), then a polish of the best
  kFminsearch,  ///< MATLAB's fminsearch, as the paper (TolX = TolFun = 1e-4, 200 n)
  kSbplx,       ///< NLopt LN_SBPLX within the bounds
  kMlsl,        ///< NLopt G_MLSL_LDS (global) with LN_SBPLX, within the bounds
};
std::string_view FitMethodName(FitMethod m);
/// Parses robust|fminsearch|sbplx|mlsl (throws InputError naming `flag`).
FitMethod ParseFitMethod(const std::string& text, std::string_view flag);

/// How to fit.
struct FitOptions {
  FitMethod method = FitMethod::kRobust;
  CriterionSpec criterion = PresetCriterion(CriterionKind::kNormalized);
  std::vector<std::string> fit_names;  ///< parameters to fit; empty: the model's fitted ones
  ParamBounds bounds;                  ///< overrides of ParamInfo's default bounds
  bool log_space = true;               ///< optimize log(p) (parameters are positive)
  long max_evals = 0;                  ///< criterion evaluations; 0: the method's default
  Contact contact = Contact::kBilateral;
  unsigned threads = 0;         ///< 0: min(2, hardware)
  unsigned seed = 1;            ///< multi-start / mlsl sampling
  bool identifiability = true;  ///< compute the identifiability report
  /// Called now and then (from a worker thread, serialized) with evaluations so far and
  /// the best criterion.
  std::function<void(long evaluations, double best)> progress;
};

/// One fitted parameter.
struct ParamEstimate {
  std::string name, unit;
  double start = 0, value = 0, lower = 0, upper = 0;
  bool at_bound = false;  ///< within 0.1 % (log) of a bound
};

/// Local sensitivity / identifiability from the Jacobian of the residuals (in log space
/// when the fit is): column-scaled singular values, correlation matrix of the estimates,
/// the parameter combinations the data cannot separate, those they do determine, and
/// standard errors. One analysis: IdentifiabilitySummary() is what the CLI and the report
/// print.
struct Identifiability {
  std::vector<std::string> names;
  bool log_space = true;                         ///< coordinates of the Jacobian
  std::vector<double> value;                     ///< the parameters' values (unit of each)
  std::vector<std::string> unit;                 ///< their units
  std::vector<bool> at_bound;                    ///< the fit ended at a bound
  std::vector<double> sensitivity;               ///< |∂r/∂log p_j| (column norms)
  std::vector<double> singular_values;           ///< of the column-scaled Jacobian, descending
  std::vector<std::vector<double>> correlation;  ///< of the estimates
  struct Combination {
    std::vector<std::string> params;  ///< the parameters with weight in the direction
    std::vector<double> direction;    ///< unit vector over `names`
    double singular_value = 0;        ///< relative to the largest
  };
  std::vector<Combination> unidentifiable;  ///< near-null directions (relative σ < 1e-3)
  struct Pair {
    std::string a, b;
    double r;
  };
  std::vector<Pair> correlated;      ///< |r| > 0.95
  std::vector<std::string> flagged;  ///< every parameter in a combination or a pair
  std::vector<std::string> weak;     ///< sensitivity below 3 % of the largest
  /// Fitted parameters the data determine: neither flagged, at a bound, nor weak.
  std::vector<std::string> identifiable;
  /// Standard error of each estimate (of log p in log space, i.e. relative; of p in
  /// linear space) from σ² (JᵀJ)⁺ at the optimum, σ² = Σr²/(m − n); NaN when the
  /// parameter is in a near-null direction or at a bound (not determined). Residuals are treated as
  /// independent, so with noise correlated in time these are lower bounds.
  std::vector<double> std_error;
  std::vector<double> ci_low, ci_high;  ///< 95 % interval of each value (NaN: not determined)
  double residual_sigma = 0;            ///< σ of the residuals at the optimum
  /// A combination of confounded parameters the data do determine (docs/model.md §3:
  /// PL·Kcoul and b + PL·Kvisc of the PMLA model), with its 95 % interval.
  struct Determined {
    std::string name, unit;
    double value = 0, ci_low = 0, ci_high = 0;
  };
  std::vector<Determined> combinations;
  std::string note;  ///< known structural reason (docs/model.md §3) if any
};

/// The identifiability report as text lines (no trailing newlines): identifiable and
/// non-identifiable parameters, parameters at a bound, weak sensitivities, the determined
/// combinations, standard errors and 95 % intervals, the correlation matrix.
std::vector<std::string> IdentifiabilitySummary(const Identifiability& id);

/// Outcome of a fit, as Ceres' Solver::Summary: what was fitted, how the search ended
/// (termination, message), what it cost, and the identifiability at the optimum.
///
///   const hrimpact::FitSummary s = hrimpact::Fit(campaign, train, start, options);
///   if (!s.IsSolutionUsable()) return fail(s.message);  // no candidate could be evaluated
///   std::puts(s.BriefReport().c_str());                  // one line
///   std::fputs(s.FullReport().c_str(), stdout);          // what `hrimpact fit` prints
struct FitSummary {
  ModelParams params;  ///< start values with the fitted ones replaced (kFailure: the start)
  std::vector<ParamEstimate> estimates;
  std::string method;
  CriterionSpec criterion;
  bool log_space = true;              ///< coordinates of the search (FitOptions::log_space)
  std::string campaign;               ///< the campaign's folder (Campaign::dir)
  std::vector<std::string> warnings;  ///< the campaign's loading warnings (Campaign::warnings)
  double criterion_start = 0, criterion_value = 0;
  /// Nelder–Mead iterations (summed over runs); sbplx / mlsl: the evaluations that
  /// improved the best point (NLopt does not count its own iterations).
  long iterations = 0;
  long evaluations = 0;  ///< criterion evaluations
  long simulations = 0;  ///< simulations run (evaluations × training experiments, + Jacobian)
  long failed_simulations = 0;  ///< of those, failed even after a retry (candidate rejected)
  double seconds = 0;
  /// kConvergence: the optimizer's tolerances were met; kNoConvergence: it stopped by its
  /// budget; kFailure: the model could not be evaluated at any candidate (every one had a
  /// failed simulation), the values are the start's and must not be used.
  TerminationType termination = TerminationType::kNoConvergence;
  std::string message;             ///< how the optimizer stopped; kFailure: why the fit failed
  std::vector<std::string> train;  ///< experiment names
  /// Sub-sample contact time after the detected onset, per training experiment [s]
  /// (robust method: estimated on the model; other methods: 0).
  std::vector<double> time_shifts;
  Identifiability identifiability;

  /// The estimates may be used (termination is not kFailure).
  bool IsSolutionUsable() const { return termination != TerminationType::kFailure; }
  /// One line: method, criterion start -> final, iterations, evaluations, simulations,
  /// termination (no wall time: the same fit gives the same line).
  std::string BriefReport() const;
  /// The full text `hrimpact fit` prints (newline-terminated lines): the search, its cost,
  /// the termination, the estimates' table, the contact times and the identifiability.
  /// `budget` names the knob that raises the evaluation budget in the caller's terms.
  std::string FullReport(std::string_view budget = "FitOptions::max_evals") const;
};

/// Fits `start`'s parameters (those of options.fit_names) to the training experiments.
/// Throws InputError for unknown names, bad bounds, or a start outside its bounds.
FitSummary Fit(const Campaign& campaign, const std::vector<std::size_t>& train,
               const ModelParams& start, const FitOptions& options);

/// The identifiability report of `criterion` at `params` for the parameters at `indices`;
/// `at_bound` (empty, or one flag per index) marks estimates that ended at a bound.
Identifiability AnalyzeIdentifiability(const Criterion& criterion, const ModelParams& params,
                                       const std::vector<std::size_t>& indices, bool log_space,
                                       unsigned threads, long* simulations = nullptr,
                                       const std::vector<bool>& at_bound = {});

/// A parameter file (TOML) with the fitted values and the fit's statistics in [meta].
std::string FormatFitSummary(const FitSummary& summary, const ParamBounds& bounds,
                             const std::string& campaign_dir);

}  // namespace hrimpact
