// NLopt's sbplx and mlsl behind the OptimResult interface.
#include <fmt/format.h>

#include <limits>
#include <nlopt.hpp>

#include "hrimpact/estimation/optimize.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact {
namespace {

struct Ctx {
  const Objective* f;
  long evals = 0;
  long improvements = 0;  // evaluations that lowered the best value: the accepted steps
  double best = std::numeric_limits<double>::infinity();
};

double Trampoline(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;
  auto* c = static_cast<Ctx*>(data);
  ++c->evals;
  const double v = (*c->f)(std::span<const double>(x, n));
  if (v < c->best) {
    c->best = v;
    ++c->improvements;
  }
  return v;
}

OptimResult Run(nlopt::opt& o, const Objective& f, std::span<const double> x0,
                const NloptOptions& opt) {
  Ctx ctx{&f};
  o.set_min_objective(Trampoline, &ctx);
  if (!opt.lower.empty()) o.set_lower_bounds(opt.lower);
  if (!opt.upper.empty()) o.set_upper_bounds(opt.upper);
  o.set_xtol_rel(opt.xtol_rel);
  o.set_ftol_rel(opt.ftol_rel);
  o.set_maxeval(static_cast<int>(opt.max_evals));
  if (opt.max_seconds > 0) o.set_maxtime(opt.max_seconds);
  std::vector<double> x(x0.begin(), x0.end());
  if (!opt.lower.empty())
    for (std::size_t i = 0; i < x.size(); ++i)
      x[i] = std::min(std::max(x[i], opt.lower[i]), opt.upper[i]);
  double fval = 0;
  OptimResult r;
  try {
    const nlopt::result res = o.optimize(x, fval);
    const bool met =
        res == nlopt::XTOL_REACHED || res == nlopt::FTOL_REACHED || res == nlopt::SUCCESS;
    r.termination = met ? TerminationType::kConvergence : TerminationType::kNoConvergence;
    r.message = res == nlopt::MAXEVAL_REACHED   ? "maximum number of evaluations reached"
                : res == nlopt::MAXTIME_REACHED ? "time limit reached"
                : res == nlopt::XTOL_REACHED    ? "xtol_rel met"
                : res == nlopt::FTOL_REACHED    ? "ftol_rel met"
                : res == nlopt::SUCCESS         ? "NLopt success"
                                        : fmt::format("NLopt result {}", static_cast<int>(res));
  } catch (const std::exception& e) {
    // NLopt's own stops (round-off limited, forced stop, failure) keep its best point.
    r.termination = TerminationType::kNoConvergence;
    r.message = fmt::format("nlopt stopped: {}", e.what());
    fval = o.last_optimum_value();
  }
  r.x = x;
  r.fval = fval;
  r.evaluations = ctx.evals;
  r.iterations = ctx.improvements;
  return r;
}

}  // namespace

OptimResult NloptSbplx(const Objective& f, std::span<const double> x0, const NloptOptions& opt) {
  nlopt::opt o(nlopt::LN_SBPLX, static_cast<unsigned>(x0.size()));
  return Run(o, f, x0, opt);
}

OptimResult NloptMlsl(const Objective& f, std::span<const double> x0, const NloptOptions& opt) {
  if (opt.lower.empty() || opt.upper.empty())
    throw InputError("mlsl: needs finite bounds on every fitted parameter");
  nlopt::srand(opt.seed);
  const auto n = static_cast<unsigned>(x0.size());
  nlopt::opt o(nlopt::G_MLSL_LDS, n);
  nlopt::opt local(nlopt::LN_SBPLX, n);
  local.set_xtol_rel(1e-4);
  local.set_ftol_rel(1e-8);
  local.set_maxeval(static_cast<int>(std::max<long>(200, opt.max_evals / 20)));
  o.set_local_optimizer(local);
  return Run(o, f, x0, opt);
}

}  // namespace hrimpact
