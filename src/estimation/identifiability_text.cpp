// The identifiability report as text: what `hrimpact fit` and the report print.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hrimpact/estimation/fit.hpp"

namespace hrimpact {
namespace {

std::string Joined(const std::vector<std::string>& v) {
  return v.empty() ? std::string("none") : fmt::format("{}", fmt::join(v, ", "));
}

std::vector<std::string> AtBound(const Identifiability& id) {
  std::vector<std::string> out;
  for (std::size_t j = 0; j < id.names.size() && j < id.at_bound.size(); ++j)
    if (id.at_bound[j]) out.push_back(id.names[j]);
  return out;
}

// "  Kr  6498.2 N/m  ±0.41 %  [6446, 6551]" (log space: relative error).
std::string EstimateLine(const Identifiability& id, std::size_t j) {
  const bool have = j < id.std_error.size() && std::isfinite(id.std_error[j]);
  std::string se = "—", ci;
  if (have) {
    se = id.log_space ? fmt::format("±{:.3g} %", 100 * id.std_error[j])
                      : fmt::format("±{:.4g}", id.std_error[j]);
    ci = fmt::format("[{:.5g}, {:.5g}]", id.ci_low[j], id.ci_high[j]);
  } else {
    ci =
        j < id.at_bound.size() && id.at_bound[j] ? "not determined (at a bound)" : "not determined";
  }
  return fmt::format("  {:<8} {:>13.6g} {:<10} {:>12}  {}", id.names[j], id.value[j],
                     j < id.unit.size() ? id.unit[j] : "", se, ci);
}

}  // namespace

std::vector<std::string> IdentifiabilitySummary(const Identifiability& id) {
  std::vector<std::string> t;
  t.push_back(fmt::format("identifiability (Jacobian of the residuals at the optimum, {} space):",
                          id.log_space ? "log" : "linear"));
  std::string sv = "  relative singular values:";
  for (double s : id.singular_values) sv += fmt::format(" {:.3g}", s);
  t.push_back(sv);
  t.push_back("  identifiable (determined by the data; the rest below): " +
              Joined(id.identifiable));
  if (const auto b = AtBound(id); !b.empty())
    t.push_back(
        fmt::format("  AT BOUND (the optimum lies on the bound: not determined within "
                    "the bounds): {}",
                    Joined(b)));
  for (const auto& c : id.unidentifiable) {
    std::string s = fmt::format("  NOT IDENTIFIABLE: {} (relative singular value {:.2g}; direction",
                                fmt::join(c.params, ", "), c.singular_value);
    for (std::size_t j = 0; j < c.direction.size(); ++j)
      if (std::abs(c.direction[j]) > 0.15)
        s += fmt::format(" {:+.2f} {}", c.direction[j], id.names[j]);
    t.push_back(s + ")");
  }
  for (const auto& p : id.correlated)
    t.push_back(fmt::format("  correlated: {} ~ {}  r = {:+.4f}", p.a, p.b, p.r));
  if (!id.weak.empty()) {
    double smax = 0;
    for (double s : id.sensitivity) smax = std::max(smax, s);
    std::string w;
    for (std::size_t j = 0; j < id.names.size(); ++j)
      if (std::find(id.weak.begin(), id.weak.end(), id.names[j]) != id.weak.end())
        w += (w.empty() ? "" : ", ") +
             fmt::format("{} ({:.2g} of the largest)", id.names[j], id.sensitivity[j] / smax);
    t.push_back("  weak sensitivity of the residuals (< 3 % of the largest; weakly determined): " +
                w);
  }
  if (!id.combinations.empty()) {
    t.push_back("  determined combinations (docs/model.md §3), 95 % interval:");
    for (const auto& c : id.combinations)
      t.push_back(fmt::format("    {:<14} {:>11.6g} {:<10} [{:.5g}, {:.5g}]", c.name, c.value,
                              c.unit, c.ci_low, c.ci_high));
  }
  if (!id.note.empty()) t.push_back("  note: " + id.note);
  t.push_back(fmt::format("  {:<8} {:>13} {:<10} {:>12}  {}", "param", "fitted", "unit",
                          "std. error", "95 % interval"));
  for (std::size_t j = 0; j < id.names.size(); ++j) t.push_back(EstimateLine(id, j));
  t.push_back(
      fmt::format("  (residual sigma {:.3g}; errors treat the residuals as independent: "
                  "lower bounds when the noise is correlated in time)",
                  id.residual_sigma));
  t.push_back("  correlation matrix:");
  std::string h = "          ";
  for (const auto& n : id.names) h += fmt::format("{:>8}", n);
  t.push_back(h);
  for (std::size_t a = 0; a < id.names.size(); ++a) {
    std::string row = fmt::format("  {:>8}", id.names[a]);
    for (std::size_t b = 0; b < id.names.size(); ++b)
      row += fmt::format("{:>8.3f}", id.correlation[a][b]);
    t.push_back(row);
  }
  return t;
}

}  // namespace hrimpact
