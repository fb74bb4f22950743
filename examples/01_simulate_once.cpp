// 01: simulate one impact of the PMLA with the default parameters and print its metrics.
#include <cstdio>

#include "hrimpact/core/simulate.hpp"

int main() {
  hrimpact::Scenario scenario;
  scenario.robot = {.depth = 0.020, .decel = 3.0};  // stop 20 mm deep, braking at 3 m/s^2

  const hrimpact::Model model(hrimpact::ModelParams(hrimpact::PmlaParams{}));  // validated
  hrimpact::SimData data;  // the result and its buffers
  const hrimpact::SimResult& r = hrimpact::Simulate(model, scenario, {}, data);
  if (r.status != hrimpact::SimStatus::kOk) {
    std::fprintf(stderr, "simulation failed: %s\n", r.message.c_str());
    return 1;
  }
  std::printf("contact speed  %.4f m/s\n", r.metrics.v_init);
  std::printf("peak force     %.3f N at %.2f ms\n", r.metrics.peak_force,
              r.metrics.t_peak_force * 1e3);
  std::printf("max disp       %.3f mm\n", r.metrics.max_disp * 1e3);
  std::printf("events         %zu\n", r.events.size());
  for (const auto& e : r.events)
    std::printf("  %8.3f ms  %s\n", e.t * 1e3,
                std::string(hrimpact::EventKindName(e.kind)).c_str());
  return 0;
}
