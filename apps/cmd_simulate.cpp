// hrimpact params / hrimpact simulate.
#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hrimpact/core/units.hpp"
#include "hrimpact/safety/iso.hpp"
#include "hrimpact/safety/metrics_json.hpp"
#include "hrimpact/util/error.hpp"
#include "motion_flags.hpp"

namespace hrimpact::cli {

void RegisterParams(CLI::App& app) {
  auto* cmd = app.add_subcommand("params", "Print the default parameter file (TOML) of a model");
  auto model = std::make_shared<std::string>("pmla");
  auto law = std::make_shared<std::string>();
  cmd->add_option("--model", *model, "pmla | human")->required();
  cmd->add_option("--contact-law", *law,
                  "kelvin-voigt (default) | hunt-crossley: that law's tissue parameters");
  cmd->callback([model, law] {
    const ModelKind kind = ParseModelFlag(*model);
    const ContactLaw l = ParseContactLawFlag(*law).value_or(ContactLaw::kKelvinVoigt);
    const std::string text = FormatParamFile(
        ModelParams(kind, l), {},
        fmt::format("hrimpact default parameters, {} model (docs/model.md {}{}). SI units.", *model,
                    kind == ModelKind::kPmla ? "§3" : "§4",
                    l == ContactLaw::kHuntCrossley ? ", §12" : ""));
    std::fputs(text.c_str(), stdout);
  });
}

namespace {
struct SimulateArgs : ModelFlags {
  std::string depth, decel, output;
  MotionArgs motion;
  std::string t_end = "0.5", dt = "1ms";
  double rtol = 1e-8;
  std::string method;
  bool metrics_json = false;
  const CLI::Option* t_end_flag = nullptr;
};
}  // namespace

void RegisterSimulate(CLI::App& app) {
  auto* cmd = app.add_subcommand("simulate", "Simulate one impact and report metrics / samples");
  auto a = std::make_shared<SimulateArgs>();
  AddModelFlags(cmd, *a);
  AddDepthSpeedFlags(cmd, a->depth, a->motion);
  cmd->add_option("--decel", a->decel, "decel: deceleration a [m/s^2]");
  AddMotionFlags(cmd, a->motion);
  a->t_end_flag = cmd->add_option("--t-end", a->t_end,
                                  "end time (500ms, 0.5s or 0.5 [s]; default: the robot's stop "
                                  "+ 0.5 s settling)");
  AddOptions(cmd, {{"--dt", &a->dt, "output sample spacing (1ms or 0.001 [s]; default 1ms)"},
                   {"--rtol", &a->rtol, "relative tolerance (default 1e-8)"},
                   {"--output", &a->output, "write samples as CSV to FILE, or - for stdout"},
                   {"--metrics-json", &a->metrics_json, "print the metrics as one JSON object"}});
  AddMethodFlag(cmd, a->method);
  cmd->callback([a] {
    const ModelKind kind = a->Kind();
    Scenario sc;
    sc.robot = ParseMotionFlags(a->motion, a->depth, a->decel);
    sc.contact = a->ContactLaw();
    sc.t_end = EndTimeOrSettled(a->t_end_flag->count() > 0, a->t_end, sc.robot);
    SimOptions opt;
    const double dt = RequirePositive(ParseQuantity(a->dt, Quantity::kTime, "--dt"), "--dt");
    opt.rtol = CheckRtol(a->rtol);
    ApplyMethodFlag(a->method, opt.method);
    if (sc.t_end / dt > 5e7)
      throw InputError(
          fmt::format("--dt: {} s gives {:.3g} samples over --t-end {} s (at most 5e7)", dt,
                      sc.t_end / dt, sc.t_end));
    // CSV samples and the JSON object on one stdout would be neither valid CSV nor JSON.
    if (a->output == "-" && a->metrics_json)
      throw InputError(
          "--output - and --metrics-json both write to standard output: give "
          "--output FILE for the samples, or drop one of them");
    opt.sampling = a->output.empty() ? Sampling::None() : Sampling::Grid(dt);
    const ModelParams params = a->Params();
    RefuseOutputIsInput(a->output, "--output", {a->params});

    SimData ws;
    const SimResult& res = Simulate(params, sc, opt, ws);
    ThrowIfFailed(res);
    WarnRun(kind, sc, res.metrics);
    if (!a->output.empty())
      WriteOutput(a->output, SamplesCsv(kind, res.samples, sc.robot.finite_mass()));
    if (a->metrics_json) {
      std::puts(MetricsJson(params, sc, res).c_str());
    } else if (a->output != "-") {
      const Metrics& m = res.metrics;
      // A robot with finite mass stops when the arm and its brakes have slowed it (it may
      // not within the window).
      const std::string stop =
          !sc.robot.finite_mass() ? fmt::format("robot stops at {:.4g} ms", m.t_imp * 1e3)
          : m.t_stop && *m.t_stop <= sc.t_end
              ? fmt::format("robot of {:g} kg, stops at {:.4g} ms", sc.robot.robot_mass,
                            *m.t_stop * 1e3)
              : fmt::format("robot of {:g} kg, not stopped by t_end", sc.robot.robot_mass);
      std::printf(
          "%s impact, %s, %s contact, t_end = %.4g s\n"
          "  contact speed      %.5g m/s   (%s)\n"
          "  peak force         %.5g N     at %.4g ms\n"
          "  peak velocity      %.5g m/s\n"
          "  max displacement   %.5g mm    at %.4g ms\n"
          "  force at t_end     %.5g N\n"
          "  disp at t_end      %.5g mm\n"
          "  mode switches      %d   (steps %ld, rhs evaluations %ld)\n",
          a->model.c_str(), DescribeMotion(sc.robot).c_str(),
          std::string(ContactName(sc.contact)).c_str(), sc.t_end, m.v_init, stop.c_str(),
          m.peak_force, m.t_peak_force * 1e3, m.peak_vel, m.max_disp * 1e3, m.t_max_disp * 1e3,
          m.final_force, m.final_disp * 1e3, m.switches, m.steps, m.rhs_evals);
      if (sc.robot.finite_mass())
        std::printf("  robot speed        %.5g m/s at the peak force (drive force %.4g N)\n",
                    m.robot_speed_at_peak, sc.robot.drive_force);
      if (sc.robot.kind == MotionKind::kReactive) {
        if (m.t_detect && m.t_stop)
          std::printf("  detected at        %.5g ms, braking from %.5g ms, stopped at %.5g ms\n",
                      *m.t_detect * 1e3, *m.t_react * 1e3, *m.t_stop * 1e3);
        else if (m.t_detect)  // a robot with finite mass still braking at t_end
          std::printf("  detected at        %.5g ms, braking from %.5g ms, not stopped\n",
                      *m.t_detect * 1e3, *m.t_react * 1e3);
        else
          std::printf("  not detected before t_end\n");
      }
      if (sc.robot.kind != MotionKind::kDecel || sc.robot.finite_mass())
        std::printf("  depth reached      %.5g mm\n", m.reached_depth * 1e3);
    }
  });
}

}  // namespace hrimpact::cli
