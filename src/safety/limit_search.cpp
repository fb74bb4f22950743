// The permissible stop depth: the largest depth whose full verdict is PASS (assessment.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "hrimpact/core/error.hpp"
#include "hrimpact/safety/assessment.hpp"

namespace hrimpact {

namespace {

// One candidate depth: its assessment and, when it has a verdict, the search function
// g = -(smallest margin) [%] (<= 0: PASS, > 0: FAIL).
struct Probe {
  double h = 0;
  Assessment a;
  std::optional<double> g;
  bool pass() const { return a.verdict == Verdict::kPass; }
};

class Search {
 public:
  Search(const ModelParams& params, const Scenario& sc, const IsoData& iso, const AssessOptions& o,
         const LimitOptions& lim, const SimOptions& sim, Workspace& ws, LimitResult& out)
      : params_(params), sc_(sc), iso_(iso), o_(o), lim_(lim), sim_(sim), ws_(ws), out_(out) {
    sim_.store_samples = false;
  }

  // False when the simulation failed numerically (the search stops, out_ says why).
  bool Eval(double h, Probe& p) {
    sc_.robot.depth = h;
    if (lim_.settled_window) sc_.t_end = SettledEndTime(sc_.robot);
    const SimResult& r = Simulate(params_, sc_, sim_, ws_);
    ++out_.simulations;
    if (r.status != SimStatus::kOk) {
      out_.status = r.status;
      out_.message = fmt::format("at depth {:.6g} mm: {}", h * 1e3, r.message);
      return false;
    }
    p.h = h;
    p.a = JudgeRun(params_, sc_, r, iso_, o_);
    p.g.reset();
    if (p.a.verdict != Verdict::kInvalid && p.a.governing >= 0)
      p.g = -p.a.criteria[p.a.governing].margin;
    return true;
  }

 private:
  const ModelParams& params_;
  Scenario sc_;
  const IsoData& iso_;
  const AssessOptions& o_;
  const LimitOptions& lim_;
  SimOptions sim_;
  Workspace& ws_;
  LimitResult& out_;
};

// Next trial inside (lo, hi): Illinois regula falsi on g when both ends have one, kept
// away from the ends; bisection otherwise and every fourth step (bounds the count).
double NextTrial(const Probe& lo, const Probe& hi, double g_lo, double g_hi, int it) {
  const double mid = 0.5 * (lo.h + hi.h);
  if (!lo.g || !hi.g || it % 4 == 3 || !(g_hi > g_lo)) return mid;
  const double w = hi.h - lo.h;
  const double h = (lo.h * g_hi - hi.h * g_lo) / (g_hi - g_lo);
  return std::clamp(h, lo.h + 0.02 * w, hi.h - 0.02 * w);
}

}  // namespace

LimitResult LimitDepth(const ModelParams& params, const Scenario& scenario, const IsoData& iso,
                       const AssessOptions& options, const LimitOptions& lim, const SimOptions& sim,
                       Workspace& ws) {
  if (!std::isfinite(lim.max_depth) || lim.max_depth <= 0)
    throw InputError(fmt::format("max_depth: must be a finite number > 0 (got {})", lim.max_depth));
  if (!(lim.rel_tol > 0 && lim.rel_tol < 1))
    throw InputError(fmt::format("rel_tol: must be in (0, 1) (got {})", lim.rel_tol));
  const BodyRegion& region = ResolveRegion(iso, options);
  LimitResult out;
  out.max_depth = lim.max_depth;
  out.rel_tol = lim.rel_tol;
  out.force_limit = TransientForceLimit(region, options.site, options.area);
  // ISO's spring-mass answer for a robot of unlimited mass (the models' forced motion):
  // mu = m_H, v = F_lim / sqrt(m_H k).
  out.iso_speed_rigid_robot = out.force_limit.value / std::sqrt(region.mass * region.stiffness);
  Search s(params, scenario, iso, options, lim, sim, ws, out);

  Probe hi, lo;
  if (!s.Eval(lim.max_depth, hi)) return out;
  if (hi.pass()) {  // the whole range passes
    out.bound = "range";
    out.verdict = Verdict::kPass;
    out.at = std::move(hi.a);
    return out;
  }
  // The highest PASS: scan down from max_depth on 8 points, then halve.
  bool found = false;
  constexpr int kGrid = 8;
  for (int k = kGrid - 1; k >= 1 && !found; --k) {
    Probe p;
    if (!s.Eval(lim.max_depth * k / kGrid, p)) return out;
    (p.pass() ? lo : hi) = std::move(p);
    found = lo.h > 0;
  }
  for (int i = 0; i < 60 && !found; ++i) {
    Probe p;
    if (!s.Eval(hi.h / 2, p)) return out;
    (p.pass() ? lo : hi) = std::move(p);
    found = lo.h > 0;
  }
  if (!found) {
    out.bound = "none";
    out.verdict = hi.a.verdict;
    out.at = std::move(hi.a);
    return out;
  }
  // Narrow [lo (PASS), hi (not PASS)].
  double g_lo = lo.g.value_or(0), g_hi = hi.g.value_or(0);
  int side = 0;
  for (int it = 0; it < 200 && hi.h - lo.h > lim.rel_tol * lo.h; ++it) {
    Probe p;
    if (!s.Eval(NextTrial(lo, hi, g_lo, g_hi, it), p)) return out;
    if (p.pass()) {
      g_lo = p.g.value_or(0);
      lo = std::move(p);
      if (side == -1) g_hi *= 0.5;
      side = -1;
    } else {
      g_hi = p.g.value_or(0);
      hi = std::move(p);
      if (side == +1) g_lo *= 0.5;
      side = +1;
    }
  }
  out.depth = lo.h;
  out.speed = std::sqrt(2 * scenario.robot.decel * lo.h);
  out.bound = hi.a.verdict == Verdict::kFail ? "fail" : "invalid";
  out.verdict = Verdict::kPass;
  out.at = std::move(lo.a);
  out.beyond = std::move(hi.a);
  return out;
}

}  // namespace hrimpact
