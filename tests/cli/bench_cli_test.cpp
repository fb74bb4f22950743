// hrimpact bench: the figures it reports are counts from real runs (timings are not
// checked here: speed is measured by the benchmarks, not asserted by tests).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact {
namespace {

using testing::RunCli;

TEST(CliBench, JsonCountsMatchTheSimulation) {
  const auto r = RunCli("bench --json --reps 1");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    const std::string name(ModelName(kind));
    ASSERT_TRUE(j["models"].contains(name)) << r.out;
    const auto& m = j["models"][name];
    // The default scenario of the speed benchmark, metrics only, as Simulate runs it.
    SimOptions opt;
    opt.rtol = 1e-6;
    opt.sampling = Sampling::None();
    SimData ws;
    const Metrics& ref =
        Simulate(ModelParams(kind), Scenario{.robot = {.depth = 0.02, .decel = 3.0}}, opt, ws)
            .metrics;
    EXPECT_EQ(m["steps"].get<long>(), ref.steps) << name;
    EXPECT_EQ(m["rhs_evals"].get<long>(), ref.rhs_evals) << name;
    EXPECT_EQ(m["n_samples"].get<long>(), 501) << name;
    // The floor takes as many bare steps: at least 6 RHS evaluations each (dopri5, FSAL).
    EXPECT_EQ(m["stepper_floor"]["steps"].get<long>(), ref.steps) << name;
    EXPECT_GE(m["stepper_floor"]["rhs_evals"].get<long>(), 6 * ref.steps) << name;
    for (const char* mode : {"samples", "metrics_only"}) {
      EXPECT_GT(m[mode]["cpu_us"].get<double>(), 0) << name << " " << mode;
      EXPECT_LE(m[mode]["best_cpu_us"].get<double>(), m[mode]["cpu_us"].get<double>())
          << name << " " << mode;
    }
    EXPECT_GT(m["ns_per_rhs"].get<double>(), 0) << name;
    // The finite-mass case: a robot of 10 kg, as Simulate runs it.
    Scenario body{.robot = RobotMotion::Decel(0.02, 3.0)};
    body.robot.robot_mass = 10;
    const Metrics mb = Simulate(Model(ModelParams(kind)), body, opt, ws).metrics;
    EXPECT_EQ(m["finite_mass"]["robot_mass"].get<double>(), 10) << name;
    EXPECT_EQ(m["finite_mass"]["steps"].get<long>(), mb.steps) << name;
    EXPECT_EQ(m["finite_mass"]["rhs_evals"].get<long>(), mb.rhs_evals) << name;
    EXPECT_GT(m["finite_mass"]["vs_prescribed"].get<double>(), 0) << name;
    // In lanes: a time per simulation, each of its runs checked against one run.
    EXPECT_GT(m["lanes"]["cpu_us"].get<double>(), 0) << name;
    EXPECT_LE(m["lanes"]["best_cpu_us"].get<double>(), m["lanes"]["cpu_us"].get<double>()) << name;
  }
}

TEST(CliBench, BadRepsIsAnError) {
  const auto r = RunCli("bench --reps 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--reps"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hrimpact
