// MATLAB fminsearch, transcribed from its documented algorithm (fminsearch.m, Lagarias et
// al. 1998): same initial simplex, same acceptance rules and ordering, same stopping test.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string_view>

#include "hrimpact/estimation/optimize.hpp"
#include "util/name_table.hpp"

namespace hrimpact {
namespace {

// MATLAB eps(x): distance from |x| to the next larger double.
double Eps(double x) {
  x = std::abs(x);
  if (!std::isfinite(x)) return std::numeric_limits<double>::quiet_NaN();
  return std::nextafter(x, std::numeric_limits<double>::infinity()) - x;
}

// Why the search stopped, in MATLAB's terms.
const char* StopMessage(bool converged, bool out_of_evaluations) {
  if (converged) return "TolX and TolFun met";
  if (out_of_evaluations) return "maximum number of function evaluations reached (MaxFunEvals)";
  return "maximum number of iterations reached (MaxIter)";
}

constexpr auto kTerminationNames =
    util::MakeNameTable<TerminationType::kFailure>("convergence", "no_convergence", "failure");

}  // namespace

std::string_view TerminationTypeName(TerminationType t) { return kTerminationNames.Name(t); }

OptimResult Fminsearch(const Objective& fun, std::span<const double> x0,
                       const FminsearchOptions& opt) {
  const std::size_t n = x0.size();
  const long maxfun = opt.max_evals > 0 ? opt.max_evals : 200 * static_cast<long>(n);
  const long maxiter = opt.max_iter > 0 ? opt.max_iter : 200 * static_cast<long>(n);
  const double rho = 1, chi = 2, psi = 0.5, sigma = 0.5;

  std::vector<std::vector<double>> v(n + 1, std::vector<double>(x0.begin(), x0.end()));
  std::vector<double> fv(n + 1);
  long func_evals = 0;
  auto f = [&](const std::vector<double>& x) {
    ++func_evals;
    return fun(std::span<const double>(x));
  };
  fv[0] = f(v[0]);
  // Initial simplex.
  for (std::size_t j = 0; j < n; ++j) {
    std::vector<double>& y = v[j + 1];
    if (!opt.initial_step.empty()) {
      y[j] += opt.initial_step[j];
    } else if (y[j] != 0) {
      y[j] = (1 + 0.05) * y[j];
    } else {
      y[j] = 0.00025;
    }
    fv[j + 1] = f(y);
  }
  // Stable sort of the vertices by f (MATLAB's sort is stable).
  std::vector<std::size_t> idx(n + 1);
  auto sort_simplex = [&] {
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(),
                     [&](std::size_t a, std::size_t b) { return fv[a] < fv[b]; });
    std::vector<std::vector<double>> v2(n + 1);
    std::vector<double> f2(n + 1);
    for (std::size_t i = 0; i <= n; ++i) {
      v2[i] = std::move(v[idx[i]]);
      f2[i] = fv[idx[i]];
    }
    v = std::move(v2);
    fv = std::move(f2);
  };
  sort_simplex();
  long itercount = 1;

  OptimResult r;
  std::vector<double> xbar(n), xr(n), xe(n), xc(n);
  bool converged = false;
  while (func_evals < maxfun && itercount < maxiter) {
    double df = 0, dx = 0;
    for (std::size_t j = 1; j <= n; ++j) {
      df = std::max(df, std::abs(fv[0] - fv[j]));
      for (std::size_t i = 0; i < n; ++i) dx = std::max(dx, std::abs(v[j][i] - v[0][i]));
    }
    const double vmax = *std::max_element(v[0].begin(), v[0].end());
    if (df <= std::max(opt.tol_fun, 10 * Eps(fv[0])) && dx <= std::max(opt.tol_x, 10 * Eps(vmax))) {
      converged = true;
      break;
    }
    // Reflection.
    for (std::size_t i = 0; i < n; ++i) {
      double s = 0;
      for (std::size_t j = 0; j < n; ++j) s += v[j][i];
      xbar[i] = s / static_cast<double>(n);
      xr[i] = (1 + rho) * xbar[i] - rho * v[n][i];
    }
    const double fxr = f(xr);
    if (fxr < fv[0]) {
      for (std::size_t i = 0; i < n; ++i) xe[i] = (1 + rho * chi) * xbar[i] - rho * chi * v[n][i];
      const double fxe = f(xe);
      if (fxe < fxr) {
        v[n] = xe;
        fv[n] = fxe;
      } else {
        v[n] = xr;
        fv[n] = fxr;
      }
    } else if (fxr < fv[n - 1]) {
      v[n] = xr;
      fv[n] = fxr;
    } else {
      bool shrink = false;
      if (fxr < fv[n]) {  // outside contraction
        for (std::size_t i = 0; i < n; ++i) xc[i] = (1 + psi * rho) * xbar[i] - psi * rho * v[n][i];
        const double fxc = f(xc);
        if (fxc <= fxr) {
          v[n] = xc;
          fv[n] = fxc;
        } else {
          shrink = true;
        }
      } else {  // inside contraction
        for (std::size_t i = 0; i < n; ++i) xc[i] = (1 - psi) * xbar[i] + psi * v[n][i];
        const double fxcc = f(xc);
        if (fxcc < fv[n]) {
          v[n] = xc;
          fv[n] = fxcc;
        } else {
          shrink = true;
        }
      }
      if (shrink) {
        for (std::size_t j = 1; j <= n; ++j) {
          for (std::size_t i = 0; i < n; ++i) v[j][i] = v[0][i] + sigma * (v[j][i] - v[0][i]);
          fv[j] = f(v[j]);
        }
      }
    }
    sort_simplex();
    ++itercount;
  }
  r.x = v[0];
  r.fval = fv[0];
  r.iterations = itercount;
  r.evaluations = func_evals;
  r.termination = converged ? TerminationType::kConvergence : TerminationType::kNoConvergence;
  r.message = StopMessage(converged, func_evals >= maxfun);
  return r;
}

}  // namespace hrimpact
