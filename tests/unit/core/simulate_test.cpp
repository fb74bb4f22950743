// SimData's contract (include/hrimpact/core/simulate.hpp): zero heap allocations per
// simulation once a SimData has grown.
//
// The global operator new/delete are replaced by counting versions. The count is only
// read around the code under test, so other tests in this binary are unaffected (they
// merely bump the counter). This is a count, not a timing.
#include "hrimpact/core/simulate.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include "hrimpact/core/params.hpp"
#include "hrimpact/sweep/sweep.hpp"
#include "hrimpact/util/error.hpp"
#include "param_name.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n ? n : 1);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace hrimpact {
namespace {

long AllocationsDuring(const auto& fn) {
  const long before = g_allocations.load();
  fn();
  return g_allocations.load() - before;
}

struct AllocCase {
  ModelKind kind;
  Contact contact;
  bool samples;
  Method method;
};
// The test's name (tests/support/param_name.hpp).
void PrintTo(const AllocCase& c, std::ostream* os) {
  *os << ModelName(c.kind) << '_' << ContactName(c.contact)
      << (c.samples ? "_samples_" : "_metrics_") << MethodName(c.method);
}

class AllocTest : public ::testing::TestWithParam<AllocCase> {};

TEST_P(AllocTest, NoAllocationOnceTheSimDataHasGrown) {
  const AllocCase c = GetParam();
  const ModelParams params(c.kind);
  SimOptions opt;
  opt.rtol = 1e-6;
  opt.method = c.method;
  opt.sampling = c.samples ? Sampling::Grid(1e-3) : Sampling::None();
  SimData ws;
  // Warm-up: the first calls grow the SimData's sample and event buffers.
  Scenario warm{.robot = {.depth = 0.03, .decel = 1.0}, .contact = c.contact, .t_end = 0.5};
  ASSERT_EQ(Simulate(params, warm, opt, ws).status, SimStatus::kOk);

  // The counter works: a fresh SimData must allocate when it stores samples/events.
  if (c.samples) {
    const long fresh = AllocationsDuring([&] {
      SimData ws2;
      Simulate(params, warm, opt, ws2);
    });
    EXPECT_GT(fresh, 0);
  }

  // Pass 1 over a grid may still grow the buffers (a scenario with more events); pass 2
  // over the same grid, and any repeat, must allocate nothing at all.
  std::vector<Scenario> grid;
  for (double h : {0.005, 0.01, 0.02, 0.03})
    for (double a : {1.0, 2.0, 3.0, 5.0})
      grid.push_back({.robot = {.depth = h, .decel = a}, .contact = c.contact, .t_end = 0.5});
  for (const Scenario& sc : grid) {
    const SimResult& r = Simulate(params, sc, opt, ws);
    ASSERT_EQ(r.status, SimStatus::kOk) << r.message;
    if (c.samples)
      EXPECT_EQ(r.samples.size(), 501u);
    else
      EXPECT_TRUE(r.samples.empty());
  }
  for (const Scenario& sc : grid) {
    const long n = AllocationsDuring([&] { Simulate(params, sc, opt, ws); });
    EXPECT_EQ(n, 0) << "h=" << sc.robot.depth << " a=" << sc.robot.decel;
  }
  EXPECT_EQ(AllocationsDuring([&] {
              for (int i = 0; i < 10; ++i) Simulate(params, warm, opt, ws);
            }),
            0);
  // The same grid in lanes (SimulateBatch): once its results have grown, none either.
  const Model model(params);
  std::vector<SimResult> results(grid.size());
  SimulateBatch(model, grid, opt, results);
  EXPECT_EQ(AllocationsDuring([&] { SimulateBatch(model, grid, opt, results); }), 0);
}

// Each model and contact law, with and without samples, with either stepper.
std::vector<AllocCase> AllocCases() {
  std::vector<AllocCase> cases;
  for (Method method : {Method::kDopri5, Method::kDop853})
    for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
      cases.push_back({kind, Contact::kBilateral, true, method});
      cases.push_back({kind, Contact::kBilateral, false, method});
      cases.push_back({kind, Contact::kUnilateral, true, method});
    }
  return cases;
}
INSTANTIATE_TEST_SUITE_P(Models, AllocTest, ::testing::ValuesIn(AllocCases()),
                         hrimpact::testing::PrintedName());

// A sweep's chunk runs its rows in lanes with the results kept in the thread's SimData: a
// second chunk allocates nothing either (its rows' vector reserved).
TEST(AllocTest, SweepChunkInLanesAllocatesNothingOnceGrown) {
  SweepPlan plan;
  plan.base = ModelParams(ModelKind::kPmla);
  plan.axes = {{"depth", 0.010, 0.030, 0.002}, {"decel", 1, 5, 0.5}};
  SimData ws;
  std::vector<SweepRow> rows;
  rows.reserve(plan.size());
  RunChunk(plan, {0, plan.size()}, ws, rows);
  ASSERT_EQ(rows.size(), plan.size());
  rows.clear();
  EXPECT_EQ(AllocationsDuring([&] { RunChunk(plan, {0, plan.size()}, ws, rows); }), 0);
  EXPECT_EQ(rows.size(), plan.size());
}

TEST(SimulateBatchContract, SizesMustMatch) {
  const Model model{ModelParams(ModelKind::kPmla)};
  const std::vector<Scenario> sc(3, Scenario{.robot = {.depth = 0.02, .decel = 3.0}});
  std::vector<SimResult> res(2);
  try {
    SimulateBatch(model, sc, SimOptions{}, res);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("2 results for 3 scenarios"), std::string::npos)
        << e.what();
  }
}

// A failed simulation (message formatted) may allocate; a valid one after it must not
// need to again beyond the message buffer it already holds.
TEST(AllocTest, FailureMessageDoesNotLeakIntoLaterRuns) {
  const ModelParams params(ModelKind::kPmla);
  SimOptions opt;
  opt.rtol = 1e-6;
  SimData ws;
  Scenario ok{.robot = {.depth = 0.02, .decel = 3.0}};
  Simulate(params, ok, opt, ws);
  Scenario bad{.robot = {.depth = -1.0, .decel = 3.0}};
  EXPECT_EQ(Simulate(params, bad, opt, ws).status, SimStatus::kInvalidInput);
  EXPECT_FALSE(ws.result.message.empty());
  EXPECT_EQ(AllocationsDuring([&] { Simulate(params, ok, opt, ws); }), 0);
  EXPECT_TRUE(ws.result.message.empty());
}

}  // namespace
}  // namespace hrimpact
