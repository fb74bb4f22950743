// A sweep's peak-force grid over depth x deceleration (the typed value a report draws).
#include <algorithm>
#include <cmath>
#include <limits>

#include "hrimpact/sweep/sweep.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact {
namespace {

bool Same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

std::vector<double> GridValues(std::span<const double> v) {
  std::vector<double> out(v.begin(), v.end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end(), Same), out.end());
  return out;
}

std::size_t IndexOf(const std::vector<double>& grid, double x) {
  return static_cast<std::size_t>(
      std::lower_bound(grid.begin(), grid.end(), x - 1e-9 * std::max(1.0, std::abs(x))) -
      grid.begin());
}

}  // namespace

SweepResult SweepResultFromPoints(std::span<const double> depth, std::span<const double> decel,
                                  std::span<const double> peak_force) {
  if (depth.size() != decel.size() || depth.size() != peak_force.size())
    throw InputError("points: depth, decel and peak_force must have the same length");
  SweepResult r;
  r.depths = GridValues(depth);
  r.decels = GridValues(decel);
  r.peak_force.assign(r.depths.size() * r.decels.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < depth.size(); ++i) {
    double& z =
        r.peak_force[IndexOf(r.decels, decel[i]) * r.depths.size() + IndexOf(r.depths, depth[i])];
    z = std::isfinite(z) ? std::max(z, peak_force[i]) : peak_force[i];
  }
  return r;
}

SweepResult SweepResultFromRows(const SweepPlan& plan, std::span<const SweepRow> rows) {
  std::size_t id = kMaxSweepAxes, ia = kMaxSweepAxes;
  for (std::size_t k = 0; k < plan.axes.size(); ++k) {
    if (plan.axes[k].name == "depth") id = k;
    if (plan.axes[k].name == "decel") ia = k;
  }
  if (id == kMaxSweepAxes || ia == kMaxSweepAxes)
    throw InputError("axes: a peak-force grid needs the depth and decel axes");
  std::vector<double> depth, decel, peak;
  for (const SweepRow& row : rows) {
    depth.push_back(row.inputs[id]);
    decel.push_back(row.inputs[ia]);
    peak.push_back(row.status == SimStatus::kOk ? row.metrics.peak_force
                                                : std::numeric_limits<double>::quiet_NaN());
  }
  SweepResult r = SweepResultFromPoints(depth, decel, peak);
  r.model = std::string(ModelName(plan.base.kind()));
  return r;
}

}  // namespace hrimpact
