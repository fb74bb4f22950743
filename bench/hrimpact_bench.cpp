// Benchmarks: one simulation of each model in the default scenario (h = 20 mm,
// a = 3 m/s^2, t_end 0.5 s, rtol 1e-6), with 1 kHz samples and metrics only; the raw
// right-hand side (ns per evaluation); the bare stepper's floor; the sweep driver.
// Counters: steps, rhs_evals, ns_per_rhs and ratio = time / (rhs_evals x ns_per_rhs)
// (1 = nothing but the RHS). The robot map with the model-based limit (docs/performance.md).
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "hrimpact/core/probes.hpp"
#include "hrimpact/core/simulate.hpp"
#include "hrimpact/robot/map.hpp"
#include "hrimpact/sweep/sweep.hpp"

namespace hrimpact {
namespace {

Scenario DefaultScenario() { return Scenario{.robot = {.depth = 0.02, .decel = 3.0}}; }

// ns per RHS evaluation (thread CPU time), once per model (chained evaluations, median of 15).
double NsPerRhs(ModelKind kind) {
  static double cache[2] = {0, 0};
  double& c = cache[kind == ModelKind::kPmla ? 0 : 1];
  if (c > 0) return c;
  const ModelParams p(kind);
  const Scenario sc = DefaultScenario();
  std::vector<double> ts;
  for (int r = 0; r < 15; ++r) {
    const long n = 20000;
    timespec a, b;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &a);
    const double chk =
        kind == ModelKind::kPmla ? PmlaRhsProbe(p.pmla(), sc, n) : HumanRhsProbe(p.human(), sc, n);
    benchmark::DoNotOptimize(chk);
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b);
    ts.push_back(((b.tv_sec - a.tv_sec) * 1e9 + static_cast<double>(b.tv_nsec - a.tv_nsec)) / n);
  }
  std::sort(ts.begin(), ts.end());
  return c = ts[ts.size() / 2];
}

void BM_Simulate(benchmark::State& state, ModelKind kind, bool samples) {
  const Model model(ModelParams{kind});
  const Scenario sc = DefaultScenario();
  SimOptions opt;
  opt.rtol = 1e-6;
  opt.sampling = samples ? Sampling::Grid(1e-3) : Sampling::None();
  SimData ws;
  Simulate(model, sc, opt, ws);  // grow the SimData
  for (auto _ : state) {
    const SimResult& r = Simulate(model, sc, opt, ws);
    benchmark::DoNotOptimize(r.metrics.peak_force);
  }
  const Metrics& m = ws.result.metrics;
  const double ns_rhs = NsPerRhs(kind);
  state.counters["steps"] = static_cast<double>(m.steps);
  state.counters["rhs_evals"] = static_cast<double>(m.rhs_evals);
  state.counters["ns_per_rhs"] = ns_rhs;
  state.counters["samples"] = static_cast<double>(ws.result.samples.size());
  // Time per iteration / (rhs evals x ns per rhs): kIsIterationInvariantRate gives
  // iterations / time, so invert via kInvert.
  state.counters["ratio"] = benchmark::Counter(
      static_cast<double>(m.rhs_evals) * ns_rhs * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_Simulate, pmla_samples, ModelKind::kPmla, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Simulate, pmla_metrics, ModelKind::kPmla, false)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Simulate, human_samples, ModelKind::kHuman, true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Simulate, human_metrics, ModelKind::kHuman, false)
    ->Unit(benchmark::kMicrosecond);

void BM_Rhs(benchmark::State& state, ModelKind kind) {
  const ModelParams p(kind);
  const Scenario sc = DefaultScenario();
  const long n = 1000;
  for (auto _ : state) {
    const double chk =
        kind == ModelKind::kPmla ? PmlaRhsProbe(p.pmla(), sc, n) : HumanRhsProbe(p.human(), sc, n);
    benchmark::DoNotOptimize(chk);
  }
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["ns_per_rhs"] = benchmark::Counter(
      static_cast<double>(n) * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_Rhs, pmla, ModelKind::kPmla);
BENCHMARK_CAPTURE(BM_Rhs, human, ModelKind::kHuman);

// The integrator's floor: as many bare steps of the default stepper on the slipping model as the
// default simulation takes (no events, extrema or output); ratio as for BM_Simulate.
void BM_StepperFloor(benchmark::State& state, ModelKind kind) {
  const ModelParams p(kind);
  const Scenario sc = DefaultScenario();
  SimOptions opt;
  opt.rtol = 1e-6;
  opt.sampling = Sampling::None();
  SimData ws;
  const int steps = static_cast<int>(Simulate(p, sc, opt, ws).metrics.steps);
  long evals = 0;
  for (auto _ : state) {
    evals = 0;
    const double chk = kind == ModelKind::kPmla
                           ? PmlaStepperProbe(p.pmla(), sc, steps, opt.rtol, opt.method, evals)
                           : HumanStepperProbe(p.human(), sc, steps, opt.rtol, opt.method, evals);
    benchmark::DoNotOptimize(chk);
  }
  state.counters["steps"] = steps;
  state.counters["rhs_evals"] = static_cast<double>(evals);
  state.counters["ratio"] = benchmark::Counter(
      static_cast<double>(evals) * NsPerRhs(kind) * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_StepperFloor, pmla, ModelKind::kPmla)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StepperFloor, human, ModelKind::kHuman)->Unit(benchmark::kMicrosecond);

// The sweep driver over a PMLA grid of 2000 scenarios (depth x decel x Kr), metrics
// only, with arg = threads. Reports scenarios per second.
void BM_Sweep(benchmark::State& state) {
  SweepPlan plan;
  plan.base = ModelParams(ModelKind::kPmla);
  plan.axes = {{"depth", 0.005, 0.03, 0.0025}, {"decel", 1, 5, 0.5}, {"Kr", 4000, 6000, 100}};
  SweepRunOptions o;
  o.threads = static_cast<int>(state.range(0));
  std::size_t rows = 0;
  for (auto _ : state) {
    RunSweep(plan, o, [&](std::span<const SweepRow> r) { rows += r.size(); });
  }
  benchmark::DoNotOptimize(rows);
  state.SetItemsProcessed(static_cast<long>(rows));
  state.counters["scenarios"] = static_cast<double>(plan.size());
}
BENCHMARK(BM_Sweep)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same driver over the motion alone (depth x decel, 2121 scenarios, one parameter
// set: one model compiled per work unit), one thread.
void BM_SweepMotion(benchmark::State& state) {
  SweepPlan plan;
  plan.base = ModelParams(ModelKind::kPmla);
  plan.axes = {{"depth", 0.005, 0.03, 0.00125}, {"decel", 1, 5, 0.04}};
  std::size_t rows = 0;
  for (auto _ : state) {
    RunSweep(plan, {.threads = 1}, [&](std::span<const SweepRow> r) { rows += r.size(); });
  }
  benchmark::DoNotOptimize(rows);
  state.SetItemsProcessed(static_cast<long>(rows));
  state.counters["scenarios"] = static_cast<double>(plan.size());
}
BENCHMARK(BM_SweepMotion)->Unit(benchmark::kMillisecond)->UseRealTime();

// The sweep's row path as `hrimpact sweep --threads 1` runs it, per scenario: the
// paper's decel plane (h 10-30 mm x a 1-5 m/s^2, 441 scenarios), each row simulated
// (metrics only) and formatted as its CSV line into one reused buffer. Reports s per
// row; the scipy comparison (tools/reference/speed_vs_scipy.py) times the whole CLI.
void BM_SweepRowCsv(benchmark::State& state, ModelKind kind) {
  SweepPlan plan;
  plan.base = ModelParams(kind);
  plan.axes = {{"depth", 0.010, 0.030, 0.001}, {"decel", 1, 5, 0.2}};
  SimData ws;
  std::vector<SweepRow> rows;
  rows.reserve(plan.size());
  std::string csv;
  for (auto _ : state) {
    rows.clear();
    csv.clear();
    RunChunk(plan, {0, plan.size()}, ws, rows);
    AppendSweepCsv(plan, rows, csv);
    benchmark::DoNotOptimize(csv.data());
  }
  state.SetItemsProcessed(static_cast<long>(state.iterations() * plan.size()));
  state.counters["s_per_row"] = benchmark::Counter(
      static_cast<double>(plan.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_SweepRowCsv, pmla, ModelKind::kPmla)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SweepRowCsv, human, ModelKind::kHuman)->Unit(benchmark::kMillisecond);

// The bundled UR5e's 50 x 50 map of docs/robot.md's plane with the model-based limit
// (PMLA, reactive: F_det = 10 N, a_b = 5 m/s^2, searched up to 5 m/s), arg = threads.
void BM_RobotMapModel(benchmark::State& state) {
  const std::filesystem::path data = std::filesystem::path(DefaultIsoDataPath()).parent_path();
  const RobotModel robot = RobotModel::Load((data / "robots" / "ur5e.urdf").string());
  const IsoData iso = LoadIsoData(DefaultIsoDataPath());
  const ContactPoint tip{.link = "tool0", .offset = {0, 0, 0.05}, .payload = 1.0};
  RobotMapOptions o;
  o.grid = {.lower = {-0.9, -0.1333, -0.1}, .upper = {-0.1, -0.1333, 0.8}, .steps = {50, 1, 50}};
  o.direction = {0, 0, -1};
  o.seed = {0, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0};
  o.threads = static_cast<int>(state.range(0));
  MapModel m;
  m.params = ModelParams(ModelKind::kPmla);
  m.scenario.robot = RobotMotion::Reactive({.speed = 1.0, .detect_force = 10, .brake = 5});
  m.limit.settled_window = true;
  m.limit.max_speed = 5;
  o.model = m;
  std::size_t reachable = 0;
  for (auto _ : state) reachable = BuildRobotMap(robot, tip, iso, o).reachable;
  state.counters["points"] = static_cast<double>(o.grid.size());
  state.counters["reachable"] = static_cast<double>(reachable);
}
BENCHMARK(BM_RobotMapModel)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
}  // namespace hrimpact

BENCHMARK_MAIN();
