// 06: a safety verdict. Assess simulates a scenario and judges it against the ISO/TS 15066
// limits of a body region (the bundled Annex A data): PASS / FAIL / INVALID, the governing
// criterion (the smallest margin), and each criterion's value, limit and margin. The PMLA
// hit by a robot that decelerates to a stop, and the human arm hit by a robot that only
// brakes once it has detected the contact.
#include <cstdio>

#include "hrimpact/safety/assessment.hpp"
#include "hrimpact/safety/iso.hpp"

namespace {

void Print(const char* what, const hrimpact::Assessment& a) {
  std::printf("%s: %s\n", what, std::string(hrimpact::VerdictName(a.verdict)).c_str());
  for (const auto& c : a.criteria)
    std::printf("  %-24s %10.3f %-7s limit %9.3f  margin %+8.2f %%%s\n", c.quantity.c_str(),
                c.value, c.unit.c_str(), c.limit, c.margin, c.informative ? "  (informative)" : "");
  if (a.governing >= 0)
    std::printf("  governing: %s\n", a.criteria[static_cast<std::size_t>(a.governing)].id.c_str());
  for (const auto& r : a.reasons) std::printf("  reason: %s\n", r.c_str());
}

}  // namespace

int main() {
  const hrimpact::IsoData iso = hrimpact::LoadIsoData(hrimpact::DefaultIsoDataPath());
  const hrimpact::ModelParams params(hrimpact::ModelKind::kPmla);
  hrimpact::AssessOptions opt;
  opt.region = "lower-arm";
  opt.area = 2.0;  // [cm^2]: adds the pressure criteria
  hrimpact::SimData ws;

  hrimpact::Scenario decel;
  decel.robot = hrimpact::RobotMotion::Decel(0.02, 3.0);  // 20 mm, 3 m/s^2
  decel.t_end = hrimpact::SettledEndTime(decel.robot);
  Print("PMLA, decel 20 mm at 3 m/s^2", hrimpact::Assess(params, decel, iso, opt, ws));

  hrimpact::Scenario reactive;
  reactive.robot = hrimpact::RobotMotion::Reactive(
      {.speed = 0.25, .detect_force = 50, .latency = 0.01, .brake = 5.0});
  reactive.t_end = hrimpact::SettledEndTime(reactive.robot);
  const hrimpact::ModelParams human(hrimpact::ModelKind::kHuman);
  Print("human arm, reactive 0.25 m/s, detect 50 N, 10 ms, brake 5 m/s^2",
        hrimpact::Assess(human, reactive, iso, opt, ws));
  return 0;
}
