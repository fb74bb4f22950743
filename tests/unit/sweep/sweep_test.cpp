// Sweeps: index -> scenario map, RunChunk, thread-count independence, the CLI.
#include "hrimpact/sweep/sweep.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "hrimpact/util/error.hpp"
#include "same_bits.hpp"

namespace hrimpact {
namespace {

SweepPlan SmallGrid() {
  SweepPlan plan;
  plan.base = ModelParams(ModelKind::kPmla);
  plan.axes = {ParseSweepAxis("depth", "10mm:30mm:10mm", ModelKind::kPmla, false, "--depth"),
               ParseSweepAxis("decel", "1:4:1", ModelKind::kPmla, false, "--decel"),
               ParseSweepAxis("Kr", "4000:6000:1000", ModelKind::kPmla, false, "--set Kr")};
  return plan;
}

using testing::SameBits;

bool SameRow(const SweepRow& a, const SweepRow& b) {
  for (std::size_t i = 0; i < a.inputs.size(); ++i)
    if (!SameBits(a.inputs[i], b.inputs[i])) return false;
  return a.index == b.index && a.status == b.status &&
         testing::MetricsDiffer(a.metrics, b.metrics).empty();
}

TEST(SweepPlan, GridSizeOrderAndValues) {
  const SweepPlan plan = SmallGrid();
  ASSERT_EQ(plan.Validate(), "");
  ASSERT_EQ(plan.size(), 3u * 4u * 3u);
  EXPECT_EQ(plan.axes[0].GridValue(2), 0.03);  // snapped to the end, no 0.030000000000000002
  ModelParams p;
  Scenario sc;
  std::array<double, kMaxSweepAxes> in{};
  // Row-major: the last axis (Kr) varies fastest, the first (depth) slowest.
  plan.PointAt(0, p, sc, in);
  EXPECT_DOUBLE_EQ(sc.robot.depth, 0.01);
  EXPECT_DOUBLE_EQ(sc.robot.decel, 1.0);
  EXPECT_DOUBLE_EQ(p.pmla().Kr, 4000.0);
  plan.PointAt(1, p, sc, in);
  EXPECT_DOUBLE_EQ(p.pmla().Kr, 5000.0);
  EXPECT_DOUBLE_EQ(sc.robot.decel, 1.0);
  plan.PointAt(3, p, sc, in);
  EXPECT_DOUBLE_EQ(sc.robot.decel, 2.0);
  EXPECT_DOUBLE_EQ(p.pmla().Kr, 4000.0);
  plan.PointAt(35, p, sc, in);
  EXPECT_DOUBLE_EQ(sc.robot.depth, 0.03);
  EXPECT_DOUBLE_EQ(sc.robot.decel, 4.0);
  EXPECT_DOUBLE_EQ(p.pmla().Kr, 6000.0);
  EXPECT_DOUBLE_EQ(in[0], 0.03);
  EXPECT_DOUBLE_EQ(in[2], 6000.0);
  // The other parameters keep the base values.
  EXPECT_DOUBLE_EQ(p.pmla().br, PmlaParams{}.br);
}

TEST(SweepPlan, RowsAreTheSimulationsOfTheirScenarios) {
  const SweepPlan plan = SmallGrid();
  const std::vector<SweepRow> rows = RunChunk(plan, {5, 9});
  ASSERT_EQ(rows.size(), 4u);
  SimData ws;
  for (const SweepRow& r : rows) {
    ModelParams p;
    Scenario sc;
    std::array<double, kMaxSweepAxes> in{};
    plan.PointAt(r.index, p, sc, in);
    const SimResult& res = Simulate(p, sc, plan.options, ws);
    EXPECT_EQ(r.status, SimStatus::kOk);
    EXPECT_EQ(r.metrics.peak_force, res.metrics.peak_force);
    EXPECT_EQ(r.metrics.max_disp, res.metrics.max_disp);
    EXPECT_EQ(r.metrics.steps, res.metrics.steps);
    EXPECT_GT(r.metrics.peak_force, 0);
  }
  EXPECT_EQ(rows.front().index, 5u);
  EXPECT_EQ(rows.back().index, 8u);
  // A stiffer tissue gives a larger peak force (same depth and deceleration).
  const auto k = RunChunk(plan, {0, 3});
  EXPECT_LT(k[0].metrics.peak_force, k[1].metrics.peak_force);
  EXPECT_LT(k[1].metrics.peak_force, k[2].metrics.peak_force);
}

// A chunk compiles its model once per parameter set (here the slow axis), and a rejected
// parameter set is the status the per-point simulation gives, between valid ones.
TEST(SweepPlan, CompiledModelsGiveThePerPointRows) {
  SweepPlan plan;
  plan.base = ModelParams(ModelKind::kPmla);
  plan.axes = {{"Kr", -2000, 4000, 2000}, {"depth", 0.01, 0.03, 0.01}, {"decel", 3, 3, 0}};
  ASSERT_EQ(plan.size(), 12u);
  const std::vector<SweepRow> rows = RunChunk(plan, {0, plan.size()});
  ASSERT_EQ(rows.size(), plan.size());
  SimData ws;
  int invalid = 0;
  for (const SweepRow& r : rows) {
    ModelParams p;
    Scenario sc;
    std::array<double, kMaxSweepAxes> in{};
    plan.PointAt(r.index, p, sc, in);
    SimOptions opt = plan.options;
    opt.sampling = Sampling::None();
    const SimResult& res = Simulate(p, sc, opt, ws);
    EXPECT_EQ(r.status, res.status) << r.index;
    EXPECT_EQ(r.metrics.peak_force, res.metrics.peak_force) << r.index;
    EXPECT_EQ(r.metrics.v_init, res.metrics.v_init) << r.index;
    EXPECT_EQ(r.metrics.steps, res.metrics.steps) << r.index;
    EXPECT_EQ(r.metrics.rhs_evals, res.metrics.rhs_evals) << r.index;
    invalid += r.status == SimStatus::kInvalidInput;
  }
  EXPECT_EQ(invalid, 6);  // Kr = -2000 and 0 N/m
  EXPECT_EQ(rows[6].status, SimStatus::kOk);
  EXPECT_LT(rows[6].metrics.peak_force, rows[9].metrics.peak_force);  // Kr 2000 < 4000 N/m
}

TEST(SweepPlan, ChunksConcatenateToTheWholeRange) {
  const SweepPlan plan = SmallGrid();
  const auto whole = RunChunk(plan, {0, plan.size()});
  std::vector<SweepRow> parts;
  SimData ws;
  for (std::size_t b = 0; b < plan.size(); b += 7)
    RunChunk(plan, {b, std::min(plan.size(), b + 7)}, ws, parts);
  ASSERT_EQ(parts.size(), whole.size());
  for (std::size_t i = 0; i < whole.size(); ++i) EXPECT_TRUE(SameRow(parts[i], whole[i])) << i;
}

std::vector<SweepRow> RunThreaded(const SweepPlan& plan, int threads, std::size_t chunk) {
  std::vector<SweepRow> out;
  SweepRunOptions o;
  o.threads = threads;
  o.chunk = chunk;
  std::size_t last_done = 0;
  o.progress = [&](std::size_t done, std::size_t total) {
    EXPECT_GT(done, last_done);
    EXPECT_LE(done, total);
    last_done = done;
  };
  RunSweep(plan, o, [&](std::span<const SweepRow> rows) {
    out.insert(out.end(), rows.begin(), rows.end());
  });
  EXPECT_EQ(last_done, plan.size());
  return out;
}

TEST(SweepRun, IdenticalRowsForOneAndTwoThreads) {
  SweepPlan plan = SmallGrid();
  plan.axes.push_back(ParseSweepAxis("br", "10:30:10", ModelKind::kPmla, false, "--set br"));
  const auto one = RunThreaded(plan, 1, 5);
  const auto two = RunThreaded(plan, 2, 5);
  const auto three = RunThreaded(plan, 3, 1);
  ASSERT_EQ(one.size(), plan.size());
  ASSERT_EQ(two.size(), plan.size());
  ASSERT_EQ(three.size(), plan.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].index, i);
    EXPECT_TRUE(SameRow(one[i], two[i])) << i;
    EXPECT_TRUE(SameRow(one[i], three[i])) << i;
  }
  std::string a, b;
  AppendSweepCsv(plan, one, a);
  AppendSweepCsv(plan, two, b);
  EXPECT_EQ(a, b);
}

// Formatting on the worker threads: the concatenated text is the single-threaded CSV,
// each block's text matches its rows, and a formatter's exception propagates.
TEST(SweepRun, FormattedTextInIndexOrderForAnyThreadCount) {
  SweepPlan plan = SmallGrid();
  plan.axes.push_back(ParseSweepAxis("br", "10:30:10", ModelKind::kPmla, false, "--set br"));
  std::string expected;
  AppendSweepCsv(plan, RunThreaded(plan, 1, plan.size()), expected);
  for (int threads : {1, 2, 3}) {
    SweepRunOptions o;
    o.threads = threads;
    o.chunk = 2;
    std::string text;
    std::size_t next_index = 0;
    RunSweepFormatted(
        plan, o,
        [&](std::span<const SweepRow> rows, std::string& t) { AppendSweepCsv(plan, rows, t); },
        [&](std::span<const SweepRow> rows, std::string_view t) {
          EXPECT_EQ(rows.front().index, next_index);
          next_index += rows.size();
          std::string mine;
          AppendSweepCsv(plan, rows, mine);
          EXPECT_EQ(mine, t);
          text += t;
        });
    EXPECT_EQ(next_index, plan.size()) << threads;
    EXPECT_EQ(text, expected) << threads;
  }
  SweepRunOptions o;
  o.threads = 2;
  o.chunk = 1;
  EXPECT_THROW(RunSweepFormatted(
                   plan, o,
                   [](std::span<const SweepRow> rows, std::string&) {
                     if (rows.front().index == 4) throw InputError("bad column");
                   },
                   [](std::span<const SweepRow>, std::string_view) {}),
               InputError);
}

TEST(SweepRun, SinkExceptionStopsAndPropagates) {
  const SweepPlan plan = SmallGrid();
  SweepRunOptions o;
  o.threads = 2;
  o.chunk = 2;
  int calls = 0;
  EXPECT_THROW(RunSweep(plan, o,
                        [&](std::span<const SweepRow>) {
                          if (++calls == 3) throw InputError("disk full");
                        }),
               InputError);
  EXPECT_EQ(calls, 3);
}

TEST(SweepRandom, DependsOnSeedAndIndexOnly) {
  SweepPlan plan;
  plan.base = ModelParams(ModelKind::kHuman);
  plan.random = 40;
  plan.seed = 7;
  plan.axes = {ParseSweepAxis("depth", "10mm:30mm", ModelKind::kHuman, true, "--depth"),
               ParseSweepAxis("decel", "1:5", ModelKind::kHuman, true, "--decel"),
               ParseSweepAxis("Kr", "8000:10000", ModelKind::kHuman, true, "--set Kr")};
  ASSERT_EQ(plan.Validate(), "");
  ASSERT_EQ(plan.size(), 40u);
  const auto one = RunThreaded(plan, 1, 3);
  const auto two = RunThreaded(plan, 2, 7);
  ASSERT_EQ(one.size(), 40u);
  std::set<double> depths;
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_TRUE(SameRow(one[i], two[i])) << i;
    EXPECT_GE(one[i].inputs[0], 0.01);
    EXPECT_LE(one[i].inputs[0], 0.03);
    EXPECT_GE(one[i].inputs[1], 1.0);
    EXPECT_LE(one[i].inputs[1], 5.0);
    EXPECT_GE(one[i].inputs[2], 8000.0);
    EXPECT_LE(one[i].inputs[2], 10000.0);
    EXPECT_EQ(one[i].status, SimStatus::kOk);
    depths.insert(one[i].inputs[0]);
  }
  EXPECT_EQ(depths.size(), 40u);  // really random, not constant
  // Sample 17 alone is the same as within the full run; another seed differs.
  const auto alone = RunChunk(plan, {17, 18});
  EXPECT_TRUE(SameRow(alone[0], one[17]));
  SweepPlan other = plan;
  other.seed = 8;
  EXPECT_NE(RunChunk(other, {17, 18})[0].inputs[0], one[17].inputs[0]);
  // Uniform: the mean of many depths is near the middle of the range.
  SweepPlan many = plan;
  many.random = 20000;
  ModelParams p;
  Scenario sc;
  std::array<double, kMaxSweepAxes> in{};
  double sum = 0;
  for (std::size_t i = 0; i < many.size(); ++i) {
    many.PointAt(i, p, sc, in);
    sum += in[0];
  }
  EXPECT_NEAR(sum / static_cast<double>(many.size()), 0.02, 0.0003);
}

TEST(SweepAxisParse, RangesUnitsAndErrors) {
  const SweepAxis d = ParseSweepAxis("depth", "5mm:30mm:5mm", ModelKind::kPmla, false, "--depth");
  EXPECT_DOUBLE_EQ(d.lo, 0.005);
  EXPECT_DOUBLE_EQ(d.hi, 0.03);
  EXPECT_EQ(d.Count(), 6u);
  EXPECT_EQ(ParseSweepAxis("decel", "3", ModelKind::kPmla, false, "--decel").Count(), 1u);
  EXPECT_EQ(ParseSweepAxis("r", "10cm:20cm:5cm", ModelKind::kHuman, false, "--set r").Count(), 3u);
  struct Bad {
    const char* name;
    const char* spec;
    bool random;
    const char* flag;
    const char* says;
  };
  for (const Bad& c : {Bad{"depth", "5mm:30mm", false, "--depth", "--depth"},
                       Bad{"depth", "30mm:5mm:5mm", false, "--depth", "below"},
                       Bad{"Kx", "1:2:1", false, "--set Kx", "unknown"},
                       Bad{"Kr", "0:10:5", false, "--set Kr", "> 0"},
                       Bad{"Kr", "1:10:0", false, "--set Kr", "step"},
                       Bad{"Kr", "1:10:2", true, "--set Kr", "--random"},
                       Bad{"depth", "1:2:3:4", false, "--depth", "not a range"}}) {
    SCOPED_TRACE(c.spec);
    try {
      ParseSweepAxis(c.name, c.spec, ModelKind::kPmla, c.random, c.flag);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(ParseSweepAxis("Kstat", "0:1:0.5", ModelKind::kPmla, false, "--set Kstat").Count(), 3u);
}

// --- The command-line tool -------------------------------------------------------

}  // namespace
}  // namespace hrimpact
