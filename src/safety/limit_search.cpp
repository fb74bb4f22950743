// The permissible stop depth (decel) or contact speed (reactive): the largest value whose
// full verdict is PASS (assessment.hpp).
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

// The largest x in (0, x_max] whose verdict is PASS (out.searched says what x is):
// fills out.bound, verdict, at, beyond; returns the PASS value found (nullopt otherwise).
std::optional<double> LargestPass(const ModelParams& params, const Scenario& scenario,
                                  const IsoData& iso, const AssessOptions& options,
                                  const LimitOptions& lim, const SimOptions& sim, SimData& ws,
                                  double x_max, LimitResult& out) {
  if (!(lim.rel_tol > 0 && lim.rel_tol < 1))
    throw InputError(fmt::format("rel_tol: must be in (0, 1) (got {})", lim.rel_tol));
  const BodyRegion& region = ResolveRegion(iso, options);
  out.rel_tol = lim.rel_tol;
  out.force_limit = TransientForceLimit(region, options.site, options.area);
  // ISO's spring-mass answer for a robot of unlimited mass (the models' forced motion):
  // mu = m_H, v = F_lim / sqrt(m_H k).
  out.iso_speed_rigid_robot = out.force_limit.value / std::sqrt(region.mass * region.stiffness);
  Search s(params, scenario, iso, options, lim, sim, ws, out);

  Probe hi, lo;
  if (!s.Eval(x_max, hi)) return std::nullopt;
  if (hi.pass()) {  // the whole range passes
    out.bound = "range";
    out.verdict = Verdict::kPass;
    out.at = std::move(hi.a);
    return std::nullopt;
  }
  // The highest PASS: scan down from x_max on 8 points, then halve.
  bool found = false;
  constexpr int kGrid = 8;
  int k_found = 0;
  for (int k = kGrid - 1; k >= 1 && !found; --k) {
    Probe p;
    if (!s.Eval(x_max * k / kGrid, p)) return std::nullopt;
    (p.pass() ? lo : hi) = std::move(p);
    found = lo.h > 0;
    k_found = k;
  }
  // A reactive robot's verdict need not be monotone in speed (slower, it may detect the
  // contact late or never): the rest of the scan says whether slower speeds pass too.
  for (int k = k_found - 1; found && lim.check_below && k >= 1 && !out.below; --k) {
    Probe p;
    if (!s.Eval(x_max * k / kGrid, p)) return std::nullopt;
    if (!p.pass()) out.below = std::move(p.a);
  }
  for (int i = 0; i < 60 && !found; ++i) {
    Probe p;
    if (!s.Eval(hi.h / 2, p)) return std::nullopt;
    (p.pass() ? lo : hi) = std::move(p);
    found = lo.h > 0;
  }
  if (!found) {
    out.bound = "none";
    out.verdict = hi.a.verdict;
    out.at = std::move(hi.a);
    return std::nullopt;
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
  if (!std::isfinite(lim.max_depth) || lim.max_depth <= 0)
    throw InputError(fmt::format("max_depth: must be a finite number > 0 (got {})", lim.max_depth));
  if (scenario.robot.kind != MotionKind::kDecel)
    throw InputError(fmt::format("motion: the depth search needs the decel motion (got {})",
                                 MotionKindName(scenario.robot.kind)));
  LimitResult out;
  out.searched = LimitSearched::kDepth;
  out.max_depth = lim.max_depth;
  out.max_speed = std::sqrt(2 * scenario.robot.decel * lim.max_depth);
  const std::optional<double> h =
      LargestPass(params, scenario, iso, options, lim, sim, ws, lim.max_depth, out);
  if (h) {
    out.depth = *h;
    out.speed = std::sqrt(2 * scenario.robot.decel * *h);
  }
  return out;
}

LimitResult LimitSpeed(const ModelParams& params, const Scenario& scenario, const IsoData& iso,
                       const AssessOptions& options, const LimitOptions& lim, const SimOptions& sim,
                       SimData& ws) {
  if (!std::isfinite(lim.max_speed) || lim.max_speed <= 0 || lim.max_speed > kMaxSpeed)
    throw InputError(fmt::format("max_speed: must be a finite number in (0, {}] m/s (got {})",
                                 kMaxSpeed, lim.max_speed));
  if (scenario.robot.kind != MotionKind::kReactive)
    throw InputError(fmt::format("motion: the speed search needs the reactive motion (got {})",
                                 MotionKindName(scenario.robot.kind)));
  if (!lim.settled_window && !(scenario.t_end > 0))
    throw InputError(fmt::format("t_end: must be > 0 (got {})", scenario.t_end));
  LimitResult out;
  out.searched = LimitSearched::kSpeed;
  out.max_speed = lim.max_speed;
  LimitOptions checked = lim;
  checked.check_below = true;
  const std::optional<double> v =
      LargestPass(params, scenario, iso, options, checked, sim, ws, lim.max_speed, out);
  if (v) {
    out.speed = *v;
    out.depth = out.at.metrics.stop_depth;
  }
  return out;
}

}  // namespace hrimpact
