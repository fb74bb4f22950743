// The permissible stop depth (decel) or contact speed (reactive): the largest value such
// that it and every smaller value of the search range have the full verdict PASS
// (assessment.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "hrimpact/core/error.hpp"
#include "hrimpact/safety/assessment.hpp"

namespace hrimpact {

namespace {

// One candidate value of the searched input (depth or speed): its assessment and, when
// it has a verdict, the search function g = -(smallest margin) [%] (<= 0: PASS, > 0: FAIL).
struct Probe {
  double h = 0;
  Assessment a;
  std::optional<double> g;
  bool pass() const { return a.verdict == Verdict::kPass; }
};

class Search {
 public:
  Search(const ModelParams& params, const Scenario& sc, const IsoData& iso, const AssessOptions& o,
         const LimitOptions& lim, const SimOptions& sim, SimData& ws, LimitResult& out)
      : params_(params), sc_(sc), iso_(iso), o_(o), lim_(lim), sim_(sim), ws_(ws), out_(out) {
    sim_.sampling = Sampling::None();
  }

  // False when the simulation failed numerically (the search stops, out_ says why).
  bool Eval(double h, Probe& p) {
    if (out_.searched == LimitSearched::kSpeed)
      sc_.robot.reactive.speed = h;
    else
      sc_.robot.depth = h;
    if (lim_.settled_window) sc_.t_end = SettledEndTime(sc_.robot);
    const SimResult& r = Simulate(params_, sc_, sim_, ws_);
    ++out_.simulations;
    if (r.status != SimStatus::kOk) {
      out_.status = r.status;
      out_.message = out_.searched == LimitSearched::kSpeed
                         ? fmt::format("at speed {:.6g} m/s: {}", h, r.message)
                         : fmt::format("at depth {:.6g} mm: {}", h * 1e3, r.message);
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
  SimData& ws_;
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

// The largest x in [x_lo, x_hi] such that every x' in [x_lo, x] passes (out.searched
// says what x is). A scan of lim.scan_points intervals upward from x_lo finds the first
// value whose verdict is not PASS; the pass->fail edge between it and the scan point
// below is then narrowed to rel_tol. Fills out.bound, verdict, at, beyond; returns the
// value (nullopt when x_lo itself does not pass).
std::optional<double> LargestPass(const ModelParams& params, const Scenario& scenario,
                                  const IsoData& iso, const AssessOptions& options,
                                  const LimitOptions& lim, const SimOptions& sim, SimData& ws,
                                  double x_lo, double x_hi, LimitResult& out) {
  if (!(lim.rel_tol > 0 && lim.rel_tol < 1))
    throw InputError(fmt::format("rel_tol: must be in (0, 1) (got {})", lim.rel_tol));
  if (!(lim.scan_points >= 1 && lim.scan_points <= 100000))
    throw InputError(fmt::format("scan_points: must be in [1, 100000] (got {})", lim.scan_points));
  const BodyRegion& region = ResolveRegion(iso, options);
  out.rel_tol = lim.rel_tol;
  out.scan_points = lim.scan_points;
  out.scan_step = (x_hi - x_lo) / lim.scan_points;
  out.force_limit = TransientForceLimit(region, options.site, options.area);
  // ISO's spring-mass answer for a robot of unlimited mass (the models' forced motion):
  // mu = m_H, v = F_lim / sqrt(m_H k).
  out.iso_speed_rigid_robot = out.force_limit.value / std::sqrt(region.mass * region.stiffness);
  Search s(params, scenario, iso, options, lim, sim, ws, out);

  // The scan, upwards: x_lo (or its first step above 0) to x_hi.
  Probe lo, hi;
  bool have_lo = false, have_hi = false;
  for (int k = x_lo > 0 ? 0 : 1; k <= lim.scan_points && !have_hi; ++k) {
    const double x = k == lim.scan_points ? x_hi : x_lo + (x_hi - x_lo) * k / lim.scan_points;
    Probe p;
    if (!s.Eval(x, p)) return std::nullopt;
    if (p.pass()) {
      lo = std::move(p);
      have_lo = true;
    } else {
      hi = std::move(p);
      have_hi = true;
    }
  }
  if (!have_lo) {  // the lower end already fails (or has no verdict)
    out.bound = "none";
    out.verdict = hi.a.verdict;
    out.at = std::move(hi.a);
    return std::nullopt;
  }
  if (!have_hi) {  // every scanned value up to x_hi passes
    out.bound = "range";
    out.verdict = Verdict::kPass;
    out.at = std::move(lo.a);
    return x_hi;
  }
  // Narrow [lo (PASS), hi (not PASS)].
  double g_lo = lo.g.value_or(0), g_hi = hi.g.value_or(0);
  int side = 0;
  for (int it = 0; it < 200 && hi.h - lo.h > lim.rel_tol * lo.h; ++it) {
    Probe p;
    if (!s.Eval(NextTrial(lo, hi, g_lo, g_hi, it), p)) return std::nullopt;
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
  out.bound = hi.a.verdict == Verdict::kFail ? "fail" : "invalid";
  out.verdict = Verdict::kPass;
  out.at = std::move(lo.a);
  out.beyond = std::move(hi.a);
  return lo.h;
}

}  // namespace

std::string_view LimitSearchedName(LimitSearched s) {
  return s == LimitSearched::kSpeed ? "speed" : "depth";
}

LimitResult LimitDepth(const ModelParams& params, const Scenario& scenario, const IsoData& iso,
                       const AssessOptions& options, const LimitOptions& lim, const SimOptions& sim,
                       SimData& ws) {
  if (scenario.robot.kind != MotionKind::kDecel)
    throw InputError(fmt::format("motion: the depth search needs the decel motion (got {})",
                                 MotionKindName(scenario.robot.kind)));
  const ValidatedDomain d = DomainOf(params.kind());
  const double max_depth = lim.max_depth == 0 ? d.depth_max : lim.max_depth;
  if (!(max_depth > 0 && max_depth <= kMaxStopDepth))
    throw InputError(fmt::format("max_depth: must be a finite length in (0, {:g}] m (got {})",
                                 kMaxStopDepth, lim.max_depth));
  LimitResult out;
  out.searched = LimitSearched::kDepth;
  out.max_depth = max_depth;
  out.max_speed = std::sqrt(2 * scenario.robot.decel * max_depth);
  out.extrapolated = max_depth > d.depth_max * (1 + 1e-9);
  const std::optional<double> h =
      LargestPass(params, scenario, iso, options, lim, sim, ws, 0.0, max_depth, out);
  if (h) {
    out.depth = *h;
    out.speed = std::sqrt(2 * scenario.robot.decel * *h);
  }
  return out;
}

LimitResult LimitSpeed(const ModelParams& params, const Scenario& scenario, const IsoData& iso,
                       const AssessOptions& options, const LimitOptions& lim, const SimOptions& sim,
                       SimData& ws) {
  if (scenario.robot.kind != MotionKind::kReactive)
    throw InputError(fmt::format("motion: the speed search needs the reactive motion (got {})",
                                 MotionKindName(scenario.robot.kind)));
  if (!lim.settled_window && !(scenario.t_end > 0))
    throw InputError(fmt::format("t_end: must be > 0 (got {})", scenario.t_end));
  const ValidatedDomain d = DomainOf(params.kind());
  const double v_hi = lim.max_speed == 0 ? d.speed_max : lim.max_speed;
  const double v_lo = lim.min_speed == 0 ? std::min(d.speed_min, v_hi) : lim.min_speed;
  if (!(v_hi > 0 && v_hi <= kMaxSpeed))
    throw InputError(fmt::format("max_speed: must be a finite speed in (0, {:g}] m/s (got {})",
                                 kMaxSpeed, lim.max_speed));
  if (!(v_lo > 0 && v_lo <= v_hi))
    throw InputError(fmt::format("min_speed: must be a finite speed <= max_speed {:g} m/s (got {})",
                                 v_hi, lim.min_speed));
  LimitResult out;
  out.searched = LimitSearched::kSpeed;
  out.min_speed = v_lo;
  out.max_speed = v_hi;
  out.extrapolated = v_hi > d.speed_max * (1 + 1e-9) || v_lo < d.speed_min * (1 - 1e-9);
  const std::optional<double> v =
      LargestPass(params, scenario, iso, options, lim, sim, ws, v_lo, v_hi, out);
  if (v) {
    out.speed = *v;
    out.depth = out.at.metrics.stop_depth;
  }
  return out;
}

}  // namespace hrimpact
