// A fit's summary as text: BriefReport() (one line) and FullReport() (`hrimpact fit`).
#include <fmt/format.h>

#include "hrimpact/estimation/fit.hpp"

namespace hrimpact {
namespace {

// The termination in words, as the full report's line says it.
std::string TerminationText(const FitSummary& s, std::string_view budget) {
  switch (s.termination) {
    case TerminationType::kConvergence:
      return "converged (tolerances met)";
    case TerminationType::kNoConvergence:
      return fmt::format("NOT CONVERGED (stopped by the budget, not the tolerances; raise {})",
                         budget);
    case TerminationType::kFailure:
      break;
  }
  return "FAILED (no candidate could be evaluated)";
}

}  // namespace

std::string FitSummary::BriefReport() const {
  return fmt::format(
      "{} fit of {} parameter{} on {}: criterion {:.6g} -> {:.6g}, {} iterations, {} "
      "evaluations, {} simulations, termination: {}",
      method, estimates.size(), estimates.size() == 1 ? "" : "s", fmt::join(train, ","),
      criterion_start, criterion_value, iterations, evaluations, simulations,
      TerminationTypeName(termination));
}

std::string FitSummary::FullReport(std::string_view budget) const {
  std::string t = fmt::format(
      "fit {} on {}: method {}, criterion {}, {} space\n"
      "  training: {} ({} experiment{})\n"
      "  {} iterations, {} criterion evaluations, {} simulations ({} failed), {:.2f} s\n"
      "  criterion {:.6g} -> {:.6g}\n"
      "  {}: {}\n",
      ModelName(params.kind()), campaign, method, CriterionName(criterion.kind),
      log_space ? "log" : "linear", fmt::join(train, ","), train.size(),
      train.size() == 1 ? "" : "s", iterations, evaluations, simulations, failed_simulations,
      seconds, criterion_start, criterion_value, TerminationText(*this, budget), message);
  t += fmt::format("  {:<8} {:>13} {:>13}  {:<10} {}\n", "param", "start", "fitted", "unit",
                   "bounds");
  for (const auto& e : estimates)
    t += fmt::format("  {:<8} {:>13.6g} {:>13.6g}  {:<10} [{:g}, {:g}]{}\n", e.name, e.start,
                     e.value, e.unit, e.lower, e.upper, e.at_bound ? "  AT BOUND" : "");
  t += "  contact after the detected onset [ms]:";
  for (std::size_t k = 0; k < train.size() && k < time_shifts.size(); ++k)
    t += fmt::format(" {} {:+.3f}", train[k], time_shifts[k] * 1e3);
  t += "\n";
  for (const auto& line : IdentifiabilitySummary(identifiability)) t += line + "\n";
  return t;
}

}  // namespace hrimpact
