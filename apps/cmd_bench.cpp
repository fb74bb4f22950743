// hrimpact bench: the speed figures for both models and both steppers (default scenario
// h = 20 mm, a = 3 m/s^2, t_end 0.5 s, rtol 1e-6): median µs per simulation with 1 kHz
// samples and metrics only, steps, RHS evaluations, ns per RHS evaluation, the overhead
// ratio time / (RHS evals x ns per RHS) and the ratio to the stepper's bare floor; and
// the same scenario with a robot of finite mass (10 kg), metrics only, against the
// prescribed one; and the time per simulation of the default scenario, metrics only, run
// in lanes (SimulateBatch, as a sweep runs its rows).
#include <fmt/format.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "commands.hpp"
#include "hrimpact/core/probes.hpp"
#include "hrimpact/core/simulate.hpp"
#include "hrimpact/util/error.hpp"
#include "rt_timing.hpp"

namespace hrimpact::cli {
namespace {

// Thread CPU time [µs]: robust against other processes sharing the cores.
double CpuMicros() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}
double WallMicros() {
  return std::chrono::duration<double, std::micro>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct Timing {
  double wall_us, cpu_us;  // medians per call
  double best_cpu_us;      // fastest batch: the cost without interference (for A/B runs)
};

// Median over `reps` batches of `batch` calls of fn.
template <class F>
Timing Measure(int reps, int batch, F&& fn) {
  std::vector<double> wall, cpu;
  for (int r = 0; r < reps; ++r) {
    const double w0 = WallMicros(), c0 = CpuMicros();
    for (int i = 0; i < batch; ++i) fn();
    cpu.push_back((CpuMicros() - c0) / batch);
    wall.push_back((WallMicros() - w0) / batch);
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], cpu[cpu.size() / 2], cpu.front()};
}

struct ModelFigures {
  std::string model;
  Timing samples, metrics, rhs_ns;
  long steps, rhs_evals, n_samples;
  Timing floor;          // the same number of bare steps (no events, no output)
  long floor_rhs_evals;  // RHS evaluations of one such run
  // The same scenario with a robot of finite mass (docs/model.md §11), metrics only.
  Timing body;
  long body_steps, body_rhs_evals;
  // Metrics only, kBenchBatch copies of the scenario through SimulateBatch: per simulation.
  Timing lanes;
};

// Simulations per SimulateBatch call of the lanes figure.
constexpr int kBenchBatch = 200;

// The robot effective mass of the bench's finite-mass case [kg] (a 20-kg cobot's m_R).
constexpr double kBenchRobotMass = 10.0;

ModelFigures MeasureModel(ModelKind kind, Method method, int reps) {
  ModelFigures f;
  f.model = std::string(ModelName(kind));
  const ModelParams params(kind);
  const Model model(params);
  const Scenario sc{.robot = RobotMotion::Decel(0.02, 3.0)};
  SimOptions opt;
  opt.rtol = 1e-6;
  opt.method = method;
  opt.sampling = Sampling::Grid(1e-3);
  SimData ws;
  if (Simulate(model, sc, opt, ws).status != SimStatus::kOk)
    throw CliExit(3, "bench: the default scenario failed: " + ws.result.message);
  f.n_samples = static_cast<long>(ws.result.samples.size());
  f.samples = Measure(reps, 200, [&] { Simulate(model, sc, opt, ws); });
  opt.sampling = Sampling::None();
  Simulate(model, sc, opt, ws);
  f.steps = ws.result.metrics.steps;
  f.rhs_evals = ws.result.metrics.rhs_evals;
  f.metrics = Measure(reps, 200, [&] { Simulate(model, sc, opt, ws); });
  Scenario body = sc;
  body.robot.robot_mass = kBenchRobotMass;
  if (Simulate(model, body, opt, ws).status != SimStatus::kOk)
    throw CliExit(3, "bench: the finite-mass scenario failed: " + ws.result.message);
  f.body_steps = ws.result.metrics.steps;
  f.body_rhs_evals = ws.result.metrics.rhs_evals;
  f.body = Measure(reps, 200, [&] { Simulate(model, body, opt, ws); });
  const std::vector<Scenario> copies(kBenchBatch, sc);
  std::vector<SimResult> results(copies.size());
  SimulateBatch(model, copies, opt, results);
  for (const SimResult& r : results)
    if (r.status != SimStatus::kOk || r.metrics.steps != f.steps)
      throw CliExit(3, "bench: the default scenario in lanes differs from one run: " + r.message);
  const Timing batch = Measure(reps, 1, [&] { SimulateBatch(model, copies, opt, results); });
  f.lanes = {batch.wall_us / kBenchBatch, batch.cpu_us / kBenchBatch,
             batch.best_cpu_us / kBenchBatch};
  const long n = 20000;
  volatile double sink = 0;
  Timing t = Measure(reps, 1, [&] {
    sink = sink + (kind == ModelKind::kPmla ? PmlaRhsProbe(params.pmla(), sc, n)
                                            : HumanRhsProbe(params.human(), sc, n));
  });
  f.rhs_ns = {t.wall_us * 1e3 / n, t.cpu_us * 1e3 / n, t.best_cpu_us * 1e3 / n};
  // The integrator's floor: as many bare steps of the same stepper as the simulation takes.
  const int steps = static_cast<int>(f.steps);
  auto bare = [&](long& evals) {
    return kind == ModelKind::kPmla
               ? PmlaStepperProbe(params.pmla(), sc, steps, opt.rtol, opt.method, evals)
               : HumanStepperProbe(params.human(), sc, steps, opt.rtol, opt.method, evals);
  };
  f.floor_rhs_evals = 0;
  sink = sink + bare(f.floor_rhs_evals);
  long ignored = 0;
  f.floor = Measure(reps, 200, [&] { sink = sink + bare(ignored); });
  return f;
}

double Ratio(const ModelFigures& f, const Timing& t, long evals) {
  return t.cpu_us * 1e3 / (static_cast<double>(evals) * f.rhs_ns.cpu_us);
}

// models.<model>.<method> (and models.<model> itself for the default stepper).
void AddJson(nlohmann::json& out, const ModelFigures& f, Method method) {
  auto one = [&](const Timing& t) {
    return nlohmann::json{{"cpu_us", t.cpu_us},
                          {"wall_us", t.wall_us},
                          {"best_cpu_us", t.best_cpu_us},
                          {"ratio", Ratio(f, t, f.rhs_evals)},
                          {"floor_ratio", t.cpu_us / f.floor.cpu_us}};
  };
  const nlohmann::json figures = {{"samples", one(f.samples)},
                                  {"metrics_only", one(f.metrics)},
                                  {"n_samples", f.n_samples},
                                  {"steps", f.steps},
                                  {"rhs_evals", f.rhs_evals},
                                  {"ns_per_rhs", f.rhs_ns.cpu_us},
                                  {"ns_per_rhs_wall", f.rhs_ns.wall_us},
                                  {"stepper_floor",
                                   {{"steps", f.steps},
                                    {"rhs_evals", f.floor_rhs_evals},
                                    {"cpu_us", f.floor.cpu_us},
                                    {"ratio", Ratio(f, f.floor, f.floor_rhs_evals)}}},
                                  {"finite_mass",
                                   {{"robot_mass", kBenchRobotMass},
                                    {"cpu_us", f.body.cpu_us},
                                    {"wall_us", f.body.wall_us},
                                    {"best_cpu_us", f.body.best_cpu_us},
                                    {"steps", f.body_steps},
                                    {"rhs_evals", f.body_rhs_evals},
                                    {"vs_prescribed", f.body.cpu_us / f.metrics.cpu_us}}},
                                  {"lanes",
                                   {{"cpu_us", f.lanes.cpu_us},
                                    {"wall_us", f.lanes.wall_us},
                                    {"best_cpu_us", f.lanes.best_cpu_us},
                                    {"floor_ratio", f.lanes.cpu_us / f.floor.cpu_us},
                                    {"vs_metrics_only", f.lanes.cpu_us / f.metrics.cpu_us}}}};
  nlohmann::json& m = out["models"][f.model];
  m[std::string(MethodName(method))] = figures;
  if (method == SimOptions{}.method) m.update(figures);
}

void PrintRows(const ModelFigures& f, Method method) {
  const char* name = MethodName(method).data();
  for (const auto& [mode, t] : {std::pair{"samples", f.samples}, std::pair{"metrics", f.metrics}})
    std::printf("%-6s %-7s %-8s %9.2f %9.2f %8.2f %6ld %9ld %7.2f %6.2f %6.2f\n", f.model.c_str(),
                name, mode, t.cpu_us, t.wall_us, t.best_cpu_us, f.steps, f.rhs_evals,
                f.rhs_ns.cpu_us, Ratio(f, t, f.rhs_evals), t.cpu_us / f.floor.cpu_us);
  std::printf("%-6s %-7s %-8s %9.2f %9.2f %8.2f %6ld %9ld %7.2f %6.2f %6.2f\n", f.model.c_str(),
              name, "floor", f.floor.cpu_us, f.floor.wall_us, f.floor.best_cpu_us, f.steps,
              f.floor_rhs_evals, f.rhs_ns.cpu_us, Ratio(f, f.floor, f.floor_rhs_evals), 1.0);
  std::printf("%-6s %-7s %-8s %9.2f %9.2f %8.2f %6ld %9ld %7.2f %6.2f %6.2f  (%.2fx metrics)\n",
              f.model.c_str(), name, "mass", f.body.cpu_us, f.body.wall_us, f.body.best_cpu_us,
              f.body_steps, f.body_rhs_evals, f.rhs_ns.cpu_us, Ratio(f, f.body, f.body_rhs_evals),
              f.body.cpu_us / f.floor.cpu_us, f.body.cpu_us / f.metrics.cpu_us);
  std::printf("%-6s %-7s %-8s %9.2f %9.2f %8.2f %6ld %9ld %7.2f %6.2f %6.2f  (%.2fx metrics)\n",
              f.model.c_str(), name, "lanes", f.lanes.cpu_us, f.lanes.wall_us, f.lanes.best_cpu_us,
              f.steps, f.rhs_evals, f.rhs_ns.cpu_us, Ratio(f, f.lanes, f.rhs_evals),
              f.lanes.cpu_us / f.floor.cpu_us, f.lanes.cpu_us / f.metrics.cpu_us);
}

}  // namespace

void RegisterBench(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "bench", "Time one simulation of each model (default scenario, rtol 1e-6) and its overhead");
  auto json = std::make_shared<bool>(false);
  auto reps = std::make_shared<int>(31);
  cmd->add_flag("--json", *json, "print the figures as one JSON object");
  auto realtime = std::make_shared<bool>(false);
  cmd->add_flag("--realtime", *realtime,
                "tick compute times of a real-time session at 1 kHz through a reactive impact");
  cmd->add_option("--reps", *reps,
                  "timed batches (of 200 simulations) per figure, median (default 31)");
  cmd->callback([json, reps, realtime] {
    if (*reps < 1 || *reps > 100000)
      throw InputError(fmt::format("--reps: must be in 1..100000 (got {})", *reps));
    if (*realtime) {
      const nlohmann::json rt = RealtimeBench(*reps * 10);
      std::fputs(*json ? (rt.dump(2) + "\n").c_str() : RealtimeBenchText(rt).c_str(), stdout);
      return;
    }
    nlohmann::json out;
    out["scenario"] = {
        {"depth", 0.02}, {"decel", 3.0}, {"t_end", 0.5}, {"rtol", 1e-6}, {"output_dt", 1e-3}};
    out["timer"] = "median per simulation; cpu = thread CPU time, wall = steady clock";
    out["method"] = MethodName(SimOptions{}.method);
    if (!*json)
      std::printf("%-6s %-7s %-8s %9s %9s %8s %6s %9s %7s %6s %6s\n", "model", "method", "mode",
                  "cpu_us", "wall_us", "best_us", "steps", "rhs_evals", "ns/rhs", "ratio", "floor");
    for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman})
      for (Method method : {Method::kDopri5, Method::kDop853}) {
        const ModelFigures f = MeasureModel(kind, method, *reps);
        if (*json)
          AddJson(out, f, method);
        else
          PrintRows(f, method);
      }
    if (*json)
      std::puts(out.dump(2).c_str());
    else
      std::printf(
          "cpu_us: median batch, best_us: fastest batch (thread CPU time per simulation);\n"
          "ratio = cpu_us / (rhs_evals x ns/rhs); floor = cpu_us / the floor's cpu_us, the floor\n"
          "being the same number of bare steps of the same stepper on the slipping model (no\n"
          "events, no output); samples: 1 kHz (501 per run); mass: metrics only with a robot\n"
          "of 10 kg (docs/model.md §11), its time / metrics' in parentheses; lanes: metrics\n"
          "only, 200 copies per SimulateBatch call (four at a time interleaved, as a sweep\n"
          "runs its rows), per simulation and its time / metrics'\n");
  });
}

}  // namespace hrimpact::cli
