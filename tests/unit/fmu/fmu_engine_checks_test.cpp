// The FMU's run checks and the outputs beside its figures, through the test importer:
// `status`, `t_detect` and `t_stop` against the library's simulation and CheckRun,
// warnings in the FMI logger for every failing run check, the default experiment's
// window, outputs before the first step, and the bounded check of every input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <regex>

#include "fmu_importer.hpp"
#include "hrimpact/core/simulate.hpp"
#include "hrimpact/safety/assessment.hpp"

namespace hrimpact {
namespace {

using testing::FmuLog;
using testing::UnpackedFmu;

double DefaultStopTime(const UnpackedFmu& f) {
  std::smatch m;
  if (!std::regex_search(f.xml, m, std::regex("<DefaultExperiment [^>]*stopTime=\"([^\"]+)\"")))
    return std::nan("");
  return std::stod(m[1]);
}

int Integer(UnpackedFmu& f, fmi2Component c, const std::string& name) {
  const fmi2ValueReference r = f.Vr(name);
  fmi2Integer x = -99;
  EXPECT_EQ(f.fmi2GetInteger(c, &r, 1, &x), fmi2OK) << name;
  return x;
}

// A logged line containing `fragment`.
bool Logged(const std::string& fragment) {
  return std::any_of(FmuLog().begin(), FmuLog().end(),
                     [&](const std::string& l) { return l.find(fragment) != std::string::npos; });
}

// The status a run with these checks must report (docs/fmu.md's table, independent of
// the FMU's own mapping).
int ExpectedStatus(const RunChecks& k) {
  if (!k.geometry_valid()) return 3;
  if (!k.valid()) return 2;
  if (!k.in_domain()) return 1;
  return 0;
}

// Steps a built-in FMU to its default stop time by h; returns the DoStep statuses.
std::vector<fmi2Status> RunToDefaultStop(UnpackedFmu& f, fmi2Component c, double t_end, double h) {
  std::vector<fmi2Status> out;
  double t = 0;
  while (t < t_end - 1e-12) {
    const double step = std::min(h, t_end - t);
    out.push_back(f.fmi2DoStep(c, t, step, fmi2True));
    t += step;
  }
  return out;
}

TEST(FmuChecks, DefaultStopTimeIsTheSettledWindowOfSimulate) {
  UnpackedFmu decel = UnpackedFmu::Make("stop_decel", "--model pmla --depth 20mm --decel 3");
  EXPECT_EQ(DefaultStopTime(decel), SettledEndTime(RobotMotion::Decel(0.02, 3.0)));
  EXPECT_GT(DefaultStopTime(decel), 0.6);  // not the 0.5 s of before
  UnpackedFmu reactive = UnpackedFmu::Make(
      "stop_reactive",
      "--model human --motion reactive --speed 0.3 --detect-force 30 --latency 10ms --brake 4 "
      "--after retract --retract-speed 0.1");
  EXPECT_EQ(DefaultStopTime(reactive),
            SettledEndTime(RobotMotion::Reactive({.speed = 0.3,
                                                  .detect_force = 30,
                                                  .latency = 0.01,
                                                  .brake = 4,
                                                  .after = AfterStop::kRetract,
                                                  .retract_speed = 0.1})));
  // A driven FMU's robot is the importer's: no stop time is proposed.
  UnpackedFmu driven = UnpackedFmu::Make("stop_driven", "--model pmla --motion driven");
  EXPECT_TRUE(std::isnan(DefaultStopTime(driven)));
  EXPECT_NE(driven.xml.find("<DefaultExperiment startTime=\"0\" stepSize=\"0.001\"/>"),
            std::string::npos);
}

// t_detect, t_stop and status over a reactive run: -1 before the detection and the stop,
// then the library's figures; at the end the status CheckRun gives the same run.
TEST(FmuChecks, ReactiveTimesAndStatusEqualTheLibrarysRun) {
  UnpackedFmu f = UnpackedFmu::Make(
      "times", "--model human --motion reactive --speed 0.3 --detect-force 30 --brake 4");
  const RobotMotion robot = RobotMotion::Reactive({.speed = 0.3, .detect_force = 30, .brake = 4});
  const double t_end = DefaultStopTime(f);
  Scenario sc{.robot = robot, .t_end = t_end};
  SimData ws;
  const SimResult& ref = Simulate(ModelParams(ModelKind::kHuman), sc, {}, ws);
  ASSERT_EQ(ref.status, SimStatus::kOk);
  ASSERT_TRUE(ref.metrics.t_detect && ref.metrics.t_stop);
  fmi2Component c = f.Start("times", t_end);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(f.Real(c, "t_detect"), -1.0);
  EXPECT_EQ(f.Real(c, "t_stop"), -1.0);
  EXPECT_EQ(Integer(f, c, "status"), 2);  // at contact: a run ending here is truncated
  double t = 0;
  bool saw_before = false;
  for (; t < t_end - 1e-12; t += 0.01) {
    ASSERT_LE(f.fmi2DoStep(c, t, std::min(0.01, t_end - t), fmi2True), fmi2Warning);
    const double detect = f.Real(c, "t_detect");
    if (t + 0.01 < *ref.metrics.t_detect) {
      EXPECT_EQ(detect, -1.0) << t;
      saw_before = true;
    } else {
      testing::ExpectRel(detect, *ref.metrics.t_detect, 1e-9, "t_detect");
    }
  }
  EXPECT_TRUE(saw_before);
  testing::ExpectRel(f.Real(c, "t_stop"), *ref.metrics.t_stop, 1e-9, "t_stop");
  EXPECT_EQ(Integer(f, c, "status"), ExpectedStatus(CheckRun(ModelKind::kHuman, sc, ref.metrics)));
  f.fmi2FreeInstance(c);
}

// The same request through `hrimpact simulate` and through the FMU run to its default
// experiment: the same window and the same figures (to 1e-9), whatever the step.
TEST(FmuChecks, DefaultExperimentGivesTheFiguresOfSimulate) {
  const std::string motion =
      "--model human --motion reactive --speed 0.3 --detect-force 30 --brake 4";
  const testing::CliResult sim = testing::RunCli("simulate " + motion + " --metrics-json");
  ASSERT_EQ(sim.code, 0) << sim.err;
  const auto j = nlohmann::json::parse(sim.out);
  UnpackedFmu f = UnpackedFmu::Make("same", motion);
  const double t_end = DefaultStopTime(f);
  EXPECT_EQ(t_end, j.at("t_end").get<double>());
  for (double h : {1e-3, 0.025}) {
    SCOPED_TRACE(h);
    fmi2Component c = f.Start("same", t_end);
    ASSERT_NE(c, nullptr);
    for (fmi2Status st : RunToDefaultStop(f, c, t_end, h)) ASSERT_LE(st, fmi2Warning);
    for (const char* name : {"peak_force", "max_disp", "t_detect", "t_stop"})
      testing::ExpectRel(f.Real(c, name), j.at(name).get<double>(), 1e-9, name);
    testing::ExpectRel(f.Real(c, "force"), j.at("final_force").get<double>(), 1e-9, "force");
    EXPECT_EQ(Integer(f, c, "status"), 0);  // `assess` gives this run a verdict (PASS)
    f.fmi2FreeInstance(c);
  }
}

// A run that spins the arm (detected only after 0.56 s of pushing) is not reported
// silently: the geometry warning as soon as a joint passes 90 deg, and each other failing
// check (the depth and rotation beyond the validated domain), each once; status 3
// (invalid geometry) from then on.
TEST(FmuChecks, ASpinningArmIsWarnedInTheLogger) {
  UnpackedFmu f = UnpackedFmu::Make(
      "spin",
      "--model pmla --motion reactive --speed 0.3 --detect-force 50 --latency 10ms "
      "--brake 5");
  const double t_end = DefaultStopTime(f);
  Scenario sc{.robot = RobotMotion::Reactive(
                  {.speed = 0.3, .detect_force = 50, .latency = 0.01, .brake = 5}),
              .t_end = t_end};
  SimData ws;
  const SimResult& ref = Simulate(ModelParams(ModelKind::kPmla), sc, {}, ws);
  ASSERT_EQ(ref.status, SimStatus::kOk);
  ASSERT_GT(ref.metrics.max_rotation, 100.0);  // the arm spins (rad)
  fmi2Component c = f.Start("spin", t_end);
  ASSERT_NE(c, nullptr);
  FmuLog().clear();
  const std::vector<fmi2Status> st = RunToDefaultStop(f, c, t_end, 0.01);
  EXPECT_EQ(std::count(st.begin(), st.end(), fmi2Error), 0);
  EXPECT_GE(std::count(st.begin(), st.end(), fmi2Warning), 1);
  EXPECT_EQ(Integer(f, c, "status"), 3);
  std::size_t geometry = 0;
  for (const std::string& line : FmuLog()) {
    EXPECT_EQ(line.rfind("logStatusWarning: fmi2DoStep at t = ", 0), 0u) << line;
    geometry +=
        line.find("no verdict: joint rotation") != std::string::npos &&
        line.find("exceeds 90 deg: the impact leaves the models' geometry") != std::string::npos;
  }
  EXPECT_EQ(geometry, 1u);
  EXPECT_TRUE(Logged("outside the validated domain: reached depth"));
  // One line for each check the library's CheckRun finds failing in the same run.
  const RunChecks ref_checks = CheckRun(ModelKind::kPmla, sc, ref.metrics);
  EXPECT_FALSE(ref_checks.geometry_valid());
  EXPECT_EQ(FmuLog().size(), ref_checks.invalid.size() + ref_checks.domain.size());
  // Terminating reports nothing more (every failing check is already reported).
  FmuLog().clear();
  EXPECT_EQ(f.fmi2Terminate(c), fmi2OK);
  EXPECT_TRUE(FmuLog().empty());
  f.fmi2FreeInstance(c);
}

// A run cut before the robot stops: the truncation is reported at fmi2Terminate.
TEST(FmuChecks, ATruncatedRunIsWarnedAtTerminate) {
  UnpackedFmu f = UnpackedFmu::Make("cut", "--model pmla --depth 20mm --decel 3");
  fmi2Component c = f.Start("cut");
  ASSERT_NE(c, nullptr);
  for (double t = 0; t < 0.05 - 1e-12; t += 0.01)
    ASSERT_EQ(f.fmi2DoStep(c, t, 0.01, fmi2True), fmi2OK);
  EXPECT_EQ(Integer(f, c, "status"), 2);
  EXPECT_EQ(f.Real(c, "t_stop"), -1.0);
  FmuLog().clear();
  EXPECT_EQ(f.fmi2Terminate(c), fmi2Warning);
  ASSERT_FALSE(FmuLog().empty());
  EXPECT_EQ(FmuLog()[0].rfind("logStatusWarning: fmi2Terminate at t = 0.05", 0), 0u) << FmuLog()[0];
  EXPECT_TRUE(
      Logged("no verdict: truncated window: the robot is still moving at the window's end, "
             "0.05 s (it stops at 0.1155 s)"));
  f.fmi2FreeInstance(c);
}

// Outside the validated domain (a contact speed above 0.55 m/s) is warned at once.
TEST(FmuChecks, OutsideTheDomainIsWarnedAtTheFirstStep) {
  UnpackedFmu f = UnpackedFmu::Make("fast", "--model pmla --speed 0.8 --decel 5");
  fmi2Component c = f.Start("fast");
  ASSERT_NE(c, nullptr);
  FmuLog().clear();
  EXPECT_EQ(f.fmi2DoStep(c, 0, 1e-3, fmi2True), fmi2Warning);
  EXPECT_TRUE(
      Logged("logStatusWarning: fmi2DoStep at t = 0.001: outside the validated domain: "
             "contact speed 0.8 m/s exceeds the validated 0.55 m/s"));
  EXPECT_EQ(f.fmi2DoStep(c, 1e-3, 1e-3, fmi2True), fmi2OK);  // once
  f.fmi2FreeInstance(c);
}

// The driven FMU's outputs before and after its first step are those at rest (today's
// -inf of an empty maximum never reaches an output).
TEST(FmuChecks, DrivenOutputsAreDefinedBeforeTheFirstIntegratedStep) {
  UnpackedFmu f = UnpackedFmu::Make("first", "--model pmla --motion driven");
  fmi2Component c = f.Start("first");
  ASSERT_NE(c, nullptr);
  for (const char* name : {"force", "peak_force", "max_disp", "disp", "x"})
    EXPECT_EQ(f.Real(c, name), 0.0) << name;
  EXPECT_EQ(Integer(f, c, "status"), 0);
  ASSERT_EQ(f.SetReal(c, "v", 0.2), fmi2OK);
  ASSERT_EQ(f.fmi2DoStep(c, 0, 1e-3, fmi2True), fmi2OK);  // the start: nothing integrated
  EXPECT_EQ(f.Real(c, "peak_force"), f.Real(c, "force"));
  EXPECT_EQ(f.Real(c, "max_disp"), f.Real(c, "disp"));
  EXPECT_TRUE(std::isfinite(f.Real(c, "peak_force")));
  ASSERT_EQ(f.SetReal(c, "s", 2e-4), fmi2OK);
  ASSERT_EQ(f.fmi2DoStep(c, 1e-3, 1e-3, fmi2True), fmi2OK);
  EXPECT_GT(f.Real(c, "peak_force"), 0.0);
  EXPECT_GE(f.Real(c, "max_disp"), 0.0);  // the arm may still stick
  f.fmi2FreeInstance(c);
}

// Every input passes a bounded physical check: out of range is fmi2Error naming the
// variable, and nothing is changed.
TEST(FmuChecks, InputsOutsideTheirPhysicalRangeAreRefused) {
  UnpackedFmu driven = UnpackedFmu::Make("bounds_driven", "--model pmla --motion driven");
  fmi2Component c = driven.Start("bounds");
  ASSERT_NE(c, nullptr);
  struct Case {
    const char* name;
    double value;
    const char* message;
  };
  for (const Case& k : {Case{"v", 11.0, "v = 11 is above its max 10"},
                        Case{"v", -1e308, "v = -1e+308 is below its min -10"},
                        Case{"s", 1.5, "s = 1.5 is above its max 1"},
                        Case{"s", -2.0, "s = -2 is below its min -1"}}) {
    FmuLog().clear();
    EXPECT_EQ(driven.SetReal(c, k.name, k.value), fmi2Error) << k.name;
    ASSERT_FALSE(FmuLog().empty());
    EXPECT_NE(FmuLog().back().find(k.message), std::string::npos) << FmuLog().back();
  }
  EXPECT_EQ(driven.fmi2DoStep(c, 0, 1e-3, fmi2True), fmi2OK);  // the inputs are still 0
  // Between two samples the robot moves at most 10 m/s: a jump is refused, nothing changes.
  ASSERT_EQ(driven.SetReal(c, "s", 0.5), fmi2OK);
  FmuLog().clear();
  EXPECT_EQ(driven.fmi2DoStep(c, 1e-3, 1e-3, fmi2True), fmi2Error);
  EXPECT_NE(FmuLog().back().find("refused: s moves from 0 m to 0.5 m in 0.001 s (500 m/s, more "
                                 "than 10 m/s between two samples)"),
            std::string::npos)
      << FmuLog().back();
  ASSERT_EQ(driven.SetReal(c, "s", 0.005), fmi2OK);  // 5 m/s
  EXPECT_EQ(driven.fmi2DoStep(c, 1e-3, 1e-3, fmi2True), fmi2OK);
  EXPECT_TRUE(std::isfinite(driven.Real(c, "force")));
  driven.fmi2FreeInstance(c);

  UnpackedFmu reactive = UnpackedFmu::Make(
      "bounds_reactive", "--model pmla --motion reactive --speed 0.3 --detect-force 50 --brake 5");
  c = reactive.Instantiate("bounds");
  ASSERT_NE(c, nullptr);
  for (const Case& k : {Case{"speed", 20.0, "speed = 20 is above its max 10"},
                        Case{"brake", 1e5, "brake = 100000 is above its max 10000"},
                        Case{"latency", 60.0, "latency = 60 is above its max 10"},
                        Case{"Kr", -5.0, "Kr = -5 is below its min 0"}}) {
    FmuLog().clear();
    EXPECT_EQ(reactive.SetReal(c, k.name, k.value), fmi2Error) << k.name;
    ASSERT_FALSE(FmuLog().empty());
    EXPECT_NE(FmuLog().back().find(k.message), std::string::npos) << FmuLog().back();
  }
  // A step after the longest window the models simulate is refused, the state unchanged.
  ASSERT_EQ(reactive.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
  ASSERT_EQ(reactive.fmi2EnterInitializationMode(c), fmi2OK);
  ASSERT_EQ(reactive.fmi2ExitInitializationMode(c), fmi2OK);
  FmuLog().clear();
  EXPECT_EQ(reactive.fmi2DoStep(c, 0, 1e3, fmi2True), fmi2Error);
  EXPECT_NE(FmuLog().back().find("more than 100 s after contact"), std::string::npos)
      << FmuLog().back();
  EXPECT_EQ(reactive.fmi2DoStep(c, 0, 1e-3, fmi2True), fmi2OK);
  reactive.fmi2FreeInstance(c);
}

}  // namespace
}  // namespace hrimpact
