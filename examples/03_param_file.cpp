// 03: parameters from a TOML file, one overridden by name, unilateral contact, and the
// output samples.
#include <cstdio>

#include "hrimpact/core/simulate.hpp"
#include "hrimpact/data/params_io.hpp"

int main() {
  hrimpact::ParamFile file = hrimpact::LoadParamFile("03_param_file.toml");
  hrimpact::ModelParams params = file.params;
  hrimpact::ApplySetting(params, "Kcoul=20", "example");  // a loosely held elbow

  hrimpact::Scenario sc;
  sc.robot = {.depth = 0.030, .decel = 5.0};
  sc.contact = hrimpact::Contact::kUnilateral;  // the arm may leave the robot
  hrimpact::SimOptions options;
  options.sampling = hrimpact::Sampling::Grid(0.02);

  hrimpact::SimData ws;
  const auto& r = hrimpact::Simulate(params, sc, options, ws);
  std::printf("   t [ms]   force [N]  disp [mm]  mode\n");
  for (const auto& s : r.samples)
    std::printf("%9.1f %11.3f %10.3f %5d\n", s.t * 1e3, s.force, s.disp * 1e3, s.mode1);
  for (const auto& e : r.events)
    if (e.kind == hrimpact::Event::Kind::kContactLost ||
        e.kind == hrimpact::Event::Kind::kContactRegained)
      std::printf("%s at %.3f ms\n", std::string(hrimpact::EventKindName(e.kind)).c_str(),
                  e.t * 1e3);
  return 0;
}
