// A real-time session driven tick by tick at 1 kHz, as a VR host or a haptic loop does:
// the robot starts 2 mm away from the arm and moves 17 mm in 300 ms (a cosine ramp), so
// it pushes 15 mm deep; each tick returns the force and the reduced, clamped force for
// the haptic device.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "hrimpact/core/realtime.hpp"

int main() {
  hrimpact::RealtimeConfig cfg;
  cfg.params = hrimpact::ModelParams(hrimpact::ModelKind::kPmla);
  cfg.contact = hrimpact::Contact::kUnilateral;  // contact begins when x > 0
  cfg.haptic_scale = 0.5;
  cfg.force_max = 12.0;
  hrimpact::RealtimeSession session(cfg);

  double peak = 0;
  int events = 0;
  std::printf("   t [ms]   s [mm]    F [N]  render [N]  peak in tick [N]\n");
  for (int k = 0; k <= 300; ++k) {
    const double t = k * 1e-3;
    // The host's robot: s(t) = -2 mm + 17 mm (1 - cos(pi t / 0.3)) / 2, and its speed.
    const double w = std::numbers::pi / 0.3;
    const double s = -0.002 + 0.0085 * (1 - std::cos(w * t));
    const double v = 0.0085 * w * std::sin(w * t);
    const hrimpact::TickResult r = session.Step(t, s, v);
    if (r.status != hrimpact::TickStatus::kOk && r.status != hrimpact::TickStatus::kFirst) {
      std::printf("tick %d refused: %s\n", k,
                  std::string(hrimpact::TickStatusName(r.status)).c_str());
      return 1;
    }
    peak = std::max(peak, r.peak_force);
    events += static_cast<int>(r.n_events);
    if (k % 30 == 0)
      std::printf("%9.0f %8.3f %8.3f %11.3f %17.3f\n", t * 1e3, s * 1e3, r.force, r.render_force,
                  r.peak_force);
  }
  std::printf("peak force %.3f N, %d events, %.3f mm reached\n", peak, events,
              session.metrics().stop_depth * 1e3);
  return 0;
}
