// 02: many simulations of one compiled Model with one reusable SimData (no allocation
// after the first): peak force of the human arm model over the paper's grid, metrics only.
// A Model is immutable and may be shared by threads; each thread owns its SimData.
#include <cstdio>

#include "hrimpact/core/simulate.hpp"

int main() {
  const hrimpact::Model human(hrimpact::ModelParams(hrimpact::HumanParams{}));
  hrimpact::SimOptions options;
  options.sampling = hrimpact::Sampling::None();  // metrics only: the fastest mode
  hrimpact::SimData data;

  std::printf("peak force [N]  h \\ a [m/s^2]:    1        2        3        4        5\n");
  for (double h_mm : {10.0, 20.0, 30.0}) {
    std::printf("h = %2.0f mm                   ", h_mm);
    for (double a = 1; a <= 5; ++a) {
      hrimpact::Scenario sc;
      sc.robot = {.depth = h_mm * 1e-3, .decel = a};
      std::printf(" %8.3f", hrimpact::Simulate(human, sc, options, data).metrics.peak_force);
    }
    std::printf("\n");
  }
  return 0;
}
