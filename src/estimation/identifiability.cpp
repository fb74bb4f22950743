// Local sensitivity and identifiability from the Jacobian of the residuals.
#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "hrimpact/estimation/fit.hpp"

namespace hrimpact {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kNullSv = 1e-3;   // relative singular value of a near-null direction
constexpr double kWeak = 0.03;     // sensitivity below 3 % of the largest: weak
constexpr double kZ95 = 1.959964;  // two-sided 95 % normal quantile

// Central differences of the residuals, relative step 1e-4 in log space (or of |p| in
// linear space); ok[j] is false where a simulation failed.
Eigen::MatrixXd Jacobian(const Criterion& crit, const ModelParams& params,
                         const std::vector<std::size_t>& idx, bool log_space, unsigned threads,
                         long* simulations, std::vector<bool>& ok) {
  const std::size_t n = idx.size(), m = crit.NumResiduals();
  Eigen::MatrixXd J =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(n));
  const double h = 1e-4;
  const unsigned T = std::max(1u, threads);
  std::vector<CriterionScratch> scratch(T);
  ok.assign(n, true);
  auto column = [&](std::size_t j, CriterionScratch& s) {
    std::vector<double> rp, rm;
    ModelParams pp = params, pm = params;
    const double v = params.Get(idx[j]);
    double dz;
    if (log_space) {
      pp.Set(idx[j], v * std::exp(h));
      pm.Set(idx[j], v * std::exp(-h));
      dz = 2 * h;
    } else {
      const double d = h * std::max(std::abs(v), 1e-12);
      pp.Set(idx[j], v + d);
      pm.Set(idx[j], v - d);
      dz = 2 * d;
    }
    if (!crit.Residuals(pp, s, rp) || !crit.Residuals(pm, s, rm) || rp.size() != m ||
        rm.size() != m) {
      ok[j] = false;
      return;
    }
    for (std::size_t i = 0; i < m; ++i)
      J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = (rp[i] - rm[i]) / dz;
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < T; ++t)
    pool.emplace_back([&, t] {
      for (std::size_t j = t; j < n; j += T) column(j, scratch[t]);
    });
  for (std::size_t j = 0; j < n; j += T) column(j, scratch[0]);
  for (auto& th : pool) th.join();
  if (simulations)
    for (const auto& s : scratch) *simulations += s.simulations;
  return J;
}

bool Contains(const std::vector<std::string>& v, std::string_view s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// Standard errors and 95 % intervals from the covariance of the coordinates z (log p or
// p): not determined (NaN) for parameters in a near-null direction and those at a bound.
void Uncertainties(Identifiability& id, const Eigen::MatrixXd& cov) {
  const std::size_t n = id.names.size();
  id.std_error.assign(n, kNaN);
  id.ci_low.assign(n, kNaN);
  id.ci_high.assign(n, kNaN);
  auto undetermined = [&](const std::string& name) {
    for (const auto& c : id.unidentifiable)
      if (Contains(c.params, name)) return true;
    return false;
  };
  for (std::size_t j = 0; j < n; ++j) {
    if (undetermined(id.names[j]) || id.at_bound[j]) continue;
    const double se =
        std::sqrt(std::max(0.0, cov(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j))));
    id.std_error[j] = se;
    const double v = id.value[j];
    id.ci_low[j] = id.log_space ? v * std::exp(-kZ95 * se) : v - kZ95 * se;
    id.ci_high[j] = id.log_space ? v * std::exp(kZ95 * se) : v + kZ95 * se;
  }
}

// docs/model.md §3: in the PMLA model PL enters only through PL·Kcoul and PL·Kvisc, and
// PL·Kvisc only through b + PL·Kvisc. With PL fitted, these are what the data determine;
// their intervals by the delta method on the covariance of the coordinates.
void PmlaCombinations(Identifiability& id, const ModelParams& params, const Eigen::MatrixXd& cov) {
  const auto at = [&](std::string_view s) {
    const auto it = std::find(id.names.begin(), id.names.end(), s);
    return it == id.names.end() ? -1 : static_cast<int>(it - id.names.begin());
  };
  if (at("PL") < 0 || !Contains(id.flagged, "PL")) return;
  const double PL = params.Get("PL"), Kc = params.Get("Kcoul"), Kv = params.Get("Kvisc"),
               b = params.Get("b");
  const auto n = static_cast<Eigen::Index>(id.names.size());
  // grad: ∂g/∂p per parameter name; converted to ∂g/∂z (z = log p: p ∂g/∂p).
  auto add = [&](std::string name, std::string unit, double g,
                 std::vector<std::pair<std::string_view, double>> grad) {
    Eigen::VectorXd gz = Eigen::VectorXd::Zero(n);
    bool touched = false;
    for (const auto& [p, d] : grad)
      if (const int j = at(p); j >= 0) {
        gz(j) = id.log_space ? params.Get(p) * d : d;
        touched = true;
      }
    if (!touched) return;
    const double se = std::sqrt(std::max(0.0, gz.dot(cov * gz)));
    const double rel = se / std::abs(g);
    // A product is log-normal in log space; a sum gets the symmetric interval.
    const bool product = name.find('+') == std::string::npos && id.log_space;
    id.combinations.push_back({std::move(name), std::move(unit), g,
                               product ? g * std::exp(-kZ95 * rel) : g - kZ95 * se,
                               product ? g * std::exp(kZ95 * rel) : g + kZ95 * se});
  };
  if (at("Kcoul") >= 0) add("PL·Kcoul", "N m", PL * Kc, {{"PL", Kc}, {"Kcoul", PL}});
  if (at("Kvisc") >= 0 || at("b") >= 0)
    add("b + PL·Kvisc", "N m s/rad", b + PL * Kv, {{"b", 1.0}, {"PL", Kv}, {"Kvisc", PL}});
}

void Classify(Identifiability& id, const Eigen::VectorXd& norms, const std::vector<bool>& ok,
              const Eigen::VectorXd& lam, const Eigen::MatrixXd& V) {
  const std::size_t n = id.names.size();
  const double nmax = norms.maxCoeff(), lmax = lam.maxCoeff();
  std::vector<bool> flag(n, false);
  // Parameters without any effect on the residuals.
  for (std::size_t j = 0; j < n; ++j)
    if (!ok[j] || !(norms(static_cast<Eigen::Index>(j)) > 1e-9 * nmax)) {
      Identifiability::Combination c;
      c.params = {id.names[j]};
      c.direction.assign(n, 0.0);
      c.direction[j] = 1;
      c.singular_value = 0;
      id.unidentifiable.push_back(c);
      flag[j] = true;
    } else if (norms(static_cast<Eigen::Index>(j)) < kWeak * nmax) {
      id.weak.push_back(id.names[j]);
    }
  // Near-null directions of the scaled Jacobian.
  for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(n); ++k) {
    const double sv = lmax > 0 ? std::sqrt(lam(k) / lmax) : 0.0;
    if (sv >= kNullSv) break;
    Identifiability::Combination c;
    c.singular_value = sv;
    for (std::size_t j = 0; j < n; ++j) {
      const double vj = V(static_cast<Eigen::Index>(j), k);
      c.direction.push_back(vj);
      if (std::abs(vj) > 0.15) {
        c.params.push_back(id.names[j]);
        flag[j] = true;
      }
    }
    if (c.params.size() >= 2) id.unidentifiable.push_back(c);
  }
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      if (std::abs(id.correlation[a][b]) > 0.95) {
        id.correlated.push_back({id.names[a], id.names[b], id.correlation[a][b]});
        flag[a] = flag[b] = true;
      }
  for (std::size_t j = 0; j < n; ++j) {
    if (flag[j])
      id.flagged.push_back(id.names[j]);
    else if (!id.at_bound[j] && !Contains(id.weak, id.names[j]))
      id.identifiable.push_back(id.names[j]);
  }
}

}  // namespace

Identifiability AnalyzeIdentifiability(const Criterion& crit, const ModelParams& params,
                                       const std::vector<std::size_t>& idx, bool log_space,
                                       unsigned threads, long* simulations,
                                       const std::vector<bool>& at_bound) {
  Identifiability id;
  const std::size_t n = idx.size();
  id.log_space = log_space;
  for (std::size_t i : idx) {
    id.names.emplace_back(params.Info()[i].name);
    id.unit.emplace_back(params.Info()[i].unit);
    id.value.push_back(params.Get(i));
  }
  id.at_bound = at_bound.size() == n ? at_bound : std::vector<bool>(n, false);
  std::vector<bool> ok;
  const Eigen::MatrixXd J = Jacobian(crit, params, idx, log_space, threads, simulations, ok);
  // Residual variance at the optimum.
  {
    CriterionScratch s;
    std::vector<double> r;
    const bool r_ok = crit.Residuals(params, s, r);
    if (simulations) *simulations += s.simulations;
    double ssr = 0;
    for (double x : r) ssr += x * x;
    const double dof = static_cast<double>(r.size()) - static_cast<double>(n);
    id.residual_sigma = r_ok && dof > 0 ? std::sqrt(ssr / dof) : kNaN;
  }

  Eigen::VectorXd norms(static_cast<Eigen::Index>(n));
  for (std::size_t j = 0; j < n; ++j) {
    norms(static_cast<Eigen::Index>(j)) = J.col(static_cast<Eigen::Index>(j)).norm();
    id.sensitivity.push_back(norms(static_cast<Eigen::Index>(j)));
  }
  const double nmax = norms.maxCoeff();
  Eigen::VectorXd scale(static_cast<Eigen::Index>(n));
  for (std::size_t j = 0; j < n; ++j) {
    const double c = norms(static_cast<Eigen::Index>(j));
    scale(static_cast<Eigen::Index>(j)) = (c > 1e-14 * nmax && c > 0) ? c : 1.0;
  }
  const Eigen::MatrixXd Js = J * scale.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd A = Js.transpose() * Js;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
  const Eigen::VectorXd lam = es.eigenvalues().cwiseMax(0.0);  // ascending
  const Eigen::MatrixXd V = es.eigenvectors();
  const double lmax = lam.maxCoeff();
  for (Eigen::Index k = static_cast<Eigen::Index>(n) - 1; k >= 0; --k)
    id.singular_values.push_back(lmax > 0 ? std::sqrt(lam(k) / lmax) : 0.0);
  // Covariance (up to the residual variance) of the scaled estimates; near-null directions
  // are floored so that they dominate (correlations near ±1) instead of overflowing.
  const double floor = std::max(lmax * 1e-16, 1e-300);
  const Eigen::MatrixXd C = V * lam.cwiseMax(floor).cwiseInverse().asDiagonal() * V.transpose();
  id.correlation.assign(n, std::vector<double>(n, 0.0));
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      const auto ia = static_cast<Eigen::Index>(a), ib = static_cast<Eigen::Index>(b);
      id.correlation[a][b] = C(ia, ib) / std::sqrt(C(ia, ia) * C(ib, ib));
    }
  Classify(id, norms, ok, lam, V);
  // Covariance of the coordinates: σ² (JᵀJ)⁺, the pseudo-inverse without the near-null
  // directions (whose parameters are reported as not determined).
  Eigen::MatrixXd pinv =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(n); ++k)
    if (lmax > 0 && std::sqrt(lam(k) / lmax) >= kNullSv)
      pinv += V.col(k) * V.col(k).transpose() / lam(k);
  const double s2 = std::isfinite(id.residual_sigma) ? id.residual_sigma * id.residual_sigma : kNaN;
  const Eigen::MatrixXd cov =
      s2 * (scale.cwiseInverse().asDiagonal() * pinv * scale.cwiseInverse().asDiagonal());
  Uncertainties(id, cov);
  if (params.kind() == ModelKind::kPmla) {
    PmlaCombinations(id, params, cov);
    if (Contains(id.flagged, "PL") &&
        (Contains(id.flagged, "Kcoul") || Contains(id.flagged, "Kvisc")))
      id.note =
          "PL enters only through PL·Kcoul and PL·Kvisc, and PL·Kvisc only through "
          "b + PL·Kvisc (docs/model.md §3): the data determine those combinations (above), "
          "not PL, Kcoul, Kvisc and b one by one; to fit individual values fix PL and one "
          "of b, Kvisc (e.g. --fit Kr,br,Kcoul,Kvisc,Kstat,Kstri)";
  }
  return id;
}

}  // namespace hrimpact
