// Derivative-free minimizers: a faithful MATLAB fminsearch (ours) and NLopt's sbplx / mlsl.
#pragma once

#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hrimpact {

/// How a minimizer stopped (Ceres' TerminationType, restricted to what these report).
enum class TerminationType {
  kConvergence,    ///< its tolerances were met (fminsearch: TolX and TolFun; NLopt: xtol/ftol)
  kNoConvergence,  ///< stopped by a budget (evaluations, iterations, time) or by NLopt's own
                   ///< stop (round-off); the best point is usable but not converged
  kFailure,        ///< no candidate could be evaluated: the result must not be used
};
/// "convergence", "no_convergence", "failure" (the `termination` key of `fit --json`).
std::string_view TerminationTypeName(TerminationType t);

/// Objective: f(x) for x of the problem's dimension. Must be callable concurrently only if
/// the optimizer says so (these are sequential).
using Objective = std::function<double(std::span<const double>)>;

/// Options of Fminsearch. The defaults are MATLAB's (optimset('fminsearch')).
struct FminsearchOptions {
  double tol_x = 1e-4;    ///< TolX: max |v_j - v_1| over the simplex (absolute)
  double tol_fun = 1e-4;  ///< TolFun: max |f_j - f_1| (absolute); both must hold to stop
  long max_iter = 0;      ///< MaxIter; 0: 200 * n
  long max_evals = 0;     ///< MaxFunEvals; 0: 200 * n
  /// Initial simplex: empty = MATLAB's (x_j * 1.05, or 0.00025 where x_j == 0);
  /// otherwise absolute steps per coordinate (vertex j+1 = x0 + delta_j e_j).
  std::vector<double> initial_step;
};

/// What a minimizer returns.
struct OptimResult {
  std::vector<double> x;  ///< best point
  double fval = 0;        ///< f(x)
  /// MATLAB's output.iterations; NLopt (which does not count its own iterations): the
  /// evaluations that improved the best point.
  long iterations = 0;
  long evaluations = 0;  ///< function evaluations (MATLAB's output.funcCount)
  TerminationType termination = TerminationType::kNoConvergence;
  std::string message;  ///< how it stopped, in words
};

/// MATLAB's fminsearch (Lagarias, Reeds, Wright & Wright 1998, as in fminsearch.m):
/// reflection 1, expansion 2, contraction 1/2, shrink 1/2; outside contraction accepted
/// if f(xc) <= f(xr), inside if f(xcc) < f(worst); stable sort of the vertices each
/// iteration; stops when both TolX and TolFun hold or a budget is reached.
OptimResult Fminsearch(const Objective& f, std::span<const double> x0,
                       const FminsearchOptions& options = {});

/// Options of the NLopt methods (bounds are required by mlsl, optional for sbplx).
struct NloptOptions {
  std::vector<double> lower, upper;  ///< box bounds (empty: unbounded)
  double xtol_rel = 1e-6;
  double ftol_rel = 1e-10;
  long max_evals = 20000;
  double max_seconds = 0;  ///< 0: no limit
  unsigned seed = 1;       ///< mlsl's sampling
};

/// NLopt LN_SBPLX (Rowan's subplex) from x0.
OptimResult NloptSbplx(const Objective& f, std::span<const double> x0, const NloptOptions& options);
/// NLopt G_MLSL_LDS (multi-level single-linkage, low-discrepancy starts) with LN_SBPLX as the
/// local optimizer, within the bounds (required).
OptimResult NloptMlsl(const Objective& f, std::span<const double> x0, const NloptOptions& options);

}  // namespace hrimpact
