// 05: a grid sweep. A SweepPlan is a pure map from an index to one scenario (here the
// PMLA over depth x deceleration x tissue stiffness); the threaded driver simulates the
// scenarios on two threads but hands the rows back in index order, so what is printed
// does not depend on the thread count.
#include <algorithm>
#include <cstdio>
#include <span>
#include <stdexcept>
#include <vector>

#include "hrimpact/sweep/sweep.hpp"

int main() {
  hrimpact::SweepPlan plan;
  plan.base = hrimpact::ModelParams(hrimpact::ModelKind::kPmla);
  // Row-major: the last axis (Kr) varies fastest.
  plan.axes = {{"depth", 0.010, 0.030, 0.010}, {"decel", 1, 5, 2}, {"Kr", 4000, 8000, 2000}};
  if (const std::string why = plan.Validate(); !why.empty()) throw std::invalid_argument(why);

  std::vector<hrimpact::SweepRow> rows;
  hrimpact::SweepRunOptions run;
  run.threads = 2;
  run.chunk = 4;  // small work units so that both threads take part
  hrimpact::RunSweep(plan, run, [&](std::span<const hrimpact::SweepRow> block) {
    rows.insert(rows.end(), block.begin(), block.end());
  });

  std::printf("%zu scenarios; peak force [N]\n", plan.size());
  std::printf("depth [mm]  decel [m/s^2]  Kr=4000   Kr=6000   Kr=8000\n");
  for (std::size_t i = 0; i < rows.size(); i += 3) {
    std::printf("%10.0f  %13.0f", rows[i].inputs[0] * 1e3, rows[i].inputs[1]);
    for (std::size_t k = i; k < i + 3; ++k) std::printf(" %9.3f", rows[k].metrics.peak_force);
    std::printf("\n");
  }
  // The worst case of the grid, by its index back to its scenario.
  const auto worst = std::max_element(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
    return a.metrics.peak_force < b.metrics.peak_force;
  });
  hrimpact::ModelParams params;
  hrimpact::Scenario sc;
  std::array<double, hrimpact::kMaxSweepAxes> inputs{};
  plan.PointAt(worst->index, params, sc, inputs);
  std::printf("worst: index %llu, depth %.0f mm, decel %.0f m/s^2, Kr %.0f N/m: %.3f N\n",
              static_cast<unsigned long long>(worst->index), sc.robot.depth * 1e3, sc.robot.decel,
              params.Get("Kr"), worst->metrics.peak_force);
  return 0;
}
