// Motions beyond decel (docs/model.md §9): reactive and profile against decel, the
// detection event against bisection, retract, knots as break points, profile CSV errors.
#include "hrimpact/core/motion.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "hrimpact/core/error.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact {
namespace {

void ExpectSameMetrics(const Metrics& a, const Metrics& b, double rel) {
  auto near = [&](double x, double y, const char* what) {
    EXPECT_NEAR(x, y, rel * std::max(1.0, std::abs(y))) << what;
  };
  near(a.peak_force, b.peak_force, "peak_force");
  near(a.t_peak_force, b.t_peak_force, "t_peak_force");
  near(a.max_disp, b.max_disp, "max_disp");
  near(a.peak_vel, b.peak_vel, "peak_vel");
  near(a.final_force, b.final_force, "final_force");
  near(a.final_disp, b.final_disp, "final_disp");
  near(a.stop_depth, b.stop_depth, "stop_depth");
}

const SimResult& RunSim(ModelKind kind, const Scenario& sc, SimData& ws, SimOptions opt = {}) {
  opt.sampling = Sampling::None();
  const SimResult& r = Simulate(ModelParams(kind), sc, opt, ws);
  EXPECT_EQ(r.status, SimStatus::kOk) << r.message;
  return r;
}

TEST(Reactive, DetectedAtContactWithoutLatencyEqualsDecel) {
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    for (Contact c : {Contact::kBilateral, Contact::kUnilateral}) {
      const double h = 0.02, a = 3.0;
      Scenario dec{.robot = {.depth = h, .decel = a}, .contact = c};
      SimData w1, w2;
      const Metrics md = RunSim(kind, dec, w1).metrics;
      // F(0) = br v > 0 >= F_det: detected at t = 0, braking at once at a_b = a.
      Scenario re = dec;
      re.robot = RobotMotion::Reactive(
          {.speed = std::sqrt(2 * a * h), .detect_force = 1e-6, .latency = 0, .brake = a});
      const SimResult& r = RunSim(kind, re, w2);
      ASSERT_TRUE(r.metrics.t_detect);
      EXPECT_EQ(*r.metrics.t_detect, 0.0);
      EXPECT_EQ(*r.metrics.t_react, 0.0);
      ExpectSameMetrics(r.metrics, md, 1e-9);
      EXPECT_NEAR(r.metrics.stop_depth, h, 1e-12);
      EXPECT_NEAR(md.stop_depth, h, 1e-15);
    }
  }
}

// The detection time against a bisection on F(t) = F_det of the approach phase (the
// robot at constant speed until the detection, whatever happens after).
TEST(Reactive, DetectionTimeMatchesBisection) {
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    const ReactiveParams rp{.speed = 0.3, .detect_force = 25.0, .latency = 0.01, .brake = 4.0};
    Scenario sc{.robot = RobotMotion::Reactive(rp)};
    SimData ws;
    const SimResult& r = RunSim(kind, sc, ws);
    ASSERT_TRUE(r.metrics.t_detect);
    const double td = *r.metrics.t_detect;
    // F along the undetected approach, from SimulateAt on a never-detecting threshold.
    Scenario approach = sc;
    approach.robot.reactive.detect_force = 1e5;
    auto force_at = [&](double t) {
      std::vector<Sample> out;
      const double times[] = {t};
      SimData w;
      SimulateAt(ModelParams(kind), approach, {}, w, times, out);
      return out.at(0).force;
    };
    // The first 0.1 ms grid point at or above F_det brackets the first crossing.
    double lo = 0, hi = 0;
    while (force_at(hi) < rp.detect_force && hi < 0.2) {
      lo = hi;
      hi += 1e-4;
    }
    ASSERT_LT(force_at(lo), rp.detect_force);
    ASSERT_GE(force_at(hi), rp.detect_force);
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (force_at(mid) >= rp.detect_force ? hi : lo) = mid;
    }
    EXPECT_NEAR(td, hi, 1e-9) << ModelName(kind);
    EXPECT_NEAR(*r.metrics.t_react, td + rp.latency, 1e-15);
    EXPECT_NEAR(*r.metrics.t_stop, td + rp.latency + rp.speed / rp.brake, 1e-15);
    const double t_r = td + rp.latency;
    EXPECT_NEAR(r.metrics.stop_depth, rp.speed * t_r + rp.speed * rp.speed / (2 * rp.brake), 1e-12);
    // The events: detect, brake_start, robot_stop, in order, at those times.
    std::vector<Event::Kind> kinds;
    for (const Event& e : r.events)
      if (e.joint < 0) kinds.push_back(e.kind);
    const std::vector<Event::Kind> want{Event::Kind::kDetect, Event::Kind::kBrakeStart,
                                        Event::Kind::kRobotStop};
    EXPECT_EQ(kinds, want);
  }
}

TEST(Reactive, NotDetectedApproachesToTheEnd) {
  Scenario sc{.robot = RobotMotion::Reactive({.speed = 0.1, .detect_force = 1e4, .brake = 3}),
              .t_end = 0.05};
  SimData ws;
  const SimResult& r = RunSim(ModelKind::kPmla, sc, ws);
  EXPECT_FALSE(r.metrics.t_detect);
  EXPECT_FALSE(r.metrics.t_stop);
  EXPECT_NEAR(r.metrics.stop_depth, 0.1 * 0.05, 1e-15);
}

TEST(Reactive, RetractWithUnilateralContactSeparates) {
  const ReactiveParams rp{.speed = 0.25,
                          .detect_force = 20,
                          .latency = 0.005,
                          .brake = 5,
                          .after = AfterStop::kRetract,
                          .retract_speed = 0.2};
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    Scenario sc{.robot = RobotMotion::Reactive(rp), .contact = Contact::kUnilateral, .t_end = 0.5};
    SimData ws;
    const SimResult& r = RunSim(kind, sc, ws);
    bool lost = false, full = false;
    for (const Event& e : r.events) {
      lost = lost || e.kind == Event::Kind::kContactLost;
      full = full || e.kind == Event::Kind::kRetractFull;
    }
    EXPECT_TRUE(lost) << ModelName(kind);
    EXPECT_TRUE(full);
    EXPECT_EQ(r.metrics.final_force, 0.0);
    // Bilateral: the retracting robot pulls on the arm.
    sc.contact = Contact::kBilateral;
    EXPECT_LT(RunSim(kind, sc, ws).metrics.final_force, 0.0);
  }
}

ProfileKnots SampledDecel(double h, double a, int n_before, double t_end) {
  const RobotMotion dec = RobotMotion::Decel(h, a);
  const double ti = dec.StopTime();
  std::vector<double> t, s, v;
  for (int i = 0; i <= n_before; ++i) t.push_back(ti * i / n_before);
  for (double tt = ti + 0.01; tt < t_end; tt += 0.01) t.push_back(tt);
  t.back() = t_end;
  for (double tt : t) {
    s.push_back(tt >= ti ? h : dec.Position(tt));
    v.push_back(tt >= ti ? 0.0 : dec.Speed(tt));
  }
  s[n_before] = h;
  v[n_before] = 0;
  return MakeProfileKnots(t, s, v);
}

// A profile sampled from decel with its speeds and a knot at t_imp is decel exactly
// (a cubic Hermite reproduces a quadratic), up to the restarts at the knots.
TEST(Profile, SampledFromDecelEqualsDecel) {
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    Scenario dec{.robot = {.depth = 0.02, .decel = 3.0}};
    SimData w1, w2;
    const Metrics md = RunSim(kind, dec, w1).metrics;
    Scenario pr = dec;
    pr.robot = RobotMotion::Profile(SampledDecel(0.02, 3.0, 12, 0.5));
    const SimResult& r = RunSim(kind, pr, w2);
    ExpectSameMetrics(r.metrics, md, 2e-7);
    EXPECT_NEAR(*r.metrics.t_stop, 0.5, 0);
  }
}

TEST(Profile, EveryKnotIsABreakPoint) {
  const ProfileKnots k =
      MakeProfileKnots({0, 0.01, 0.03, 0.045, 0.08}, {0, 0.002, 0.008, 0.01, 0.012});
  Scenario sc{.robot = RobotMotion::Profile(k)};
  SimData ws;
  const SimResult& r = RunSim(ModelKind::kPmla, sc, ws);
  std::vector<double> knots;
  for (const Event& e : r.events)
    if (e.kind == Event::Kind::kKnot) knots.push_back(e.t);
  ASSERT_EQ(knots.size(), 4u);
  for (std::size_t i = 0; i < knots.size(); ++i) {
    EXPECT_GE(knots[i], k.t[i + 1]);
    EXPECT_LE(knots[i], k.t[i + 1] + 1e-12);
  }
  // Without a v column: §9.3's finite-difference speeds.
  EXPECT_DOUBLE_EQ(k.v[0], 0.2);
  EXPECT_DOUBLE_EQ(k.v[2], (0.01 - 0.002) / (0.045 - 0.01));
  EXPECT_DOUBLE_EQ(k.v[4], 0.002 / 0.035);
  // After the last knot the robot holds s_n.
  EXPECT_DOUBLE_EQ(sc.robot.Position(0.3), 0.012);
  EXPECT_DOUBLE_EQ(sc.robot.Speed(0.3), 0.0);
}

TEST(Profile, HermiteIsTheSpecFormula) {
  const MotionSegment seg = MotionSegment::Hermite(0.1, 0.003, 0.2, 0.15, 0.01, -0.05);
  for (double tau : {0.0, 0.13, 0.5, 0.77, 1.0}) {
    const double d = 0.05, t = 0.1 + tau * d;
    const double want = (2 * tau * tau * tau - 3 * tau * tau + 1) * 0.003 +
                        (tau * tau * tau - 2 * tau * tau + tau) * d * 0.2 +
                        (-2 * tau * tau * tau + 3 * tau * tau) * 0.01 +
                        (tau * tau * tau - tau * tau) * d * -0.05;
    double s, sd, sdd;
    seg.Eval(t, s, sd, sdd);
    EXPECT_NEAR(s, want, 1e-16);
  }
  double s, sd, sdd;
  seg.Eval(0.15, s, sd, sdd);
  EXPECT_NEAR(sd, -0.05, 1e-14);
}

TEST(Profile, BadCsvNamesFileLineColumn) {
  auto msg = [](std::string_view text) {
    try {
      ParseProfileCsv(text, "p.csv");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(msg("t,s\n0,0\n0.01,0.001\n0.01,0.002\n"),
            "p.csv:4:1: times must be strictly increasing (t = 0.01 after 0.01)");
  EXPECT_EQ(msg("t,s\n0.001,0\n0.01,0.001\n"),
            "p.csv:2:1: the profile must start at t = 0 (got 0.001)");
  EXPECT_EQ(msg("t,s\n0,0.001\n0.01,0.001\n"),
            "p.csv:2:3: the profile must start at s = 0, the contact (got 0.001)");
  EXPECT_EQ(msg("t,s\n0,0\n"), "p.csv:2:1: a profile needs at least 2 rows (got 1)");
  EXPECT_NE(msg("t,x\n0,0\n0.01,0.001\n").find("p.csv:1:1: missing column 's'"), std::string::npos);
  EXPECT_NE(msg("t,s\n0,0\n0.01,nan\n").find("p.csv:3:6:"), std::string::npos);
  EXPECT_EQ(msg("t,s,v\n0,0,0.1\n0.01,0.001,0.1\n"), "no error");
}

// No window is longer than kMaxEndTime, so no knot may lie beyond it: the knot is named
// where it is (a scaled column too), and a knot at the bound itself is accepted.
TEST(Profile, KnotBeyondTheLongestWindowIsRefusedAtItsCell) {
  auto msg = [](std::string_view text, ProfileColumns cols = {}) {
    try {
      ParseProfileCsv(text, "p.csv", cols);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(msg("t,s\n0,0\n50,0.001\n100.5,0.002\n"),
            "p.csv:4:1: t = 100.5 s is beyond the longest profile, 100 s");
  EXPECT_EQ(msg("s,t\n0,0\n0.001,100\n"), "no error");
  ProfileColumns ms;
  ms.t_scale = 1e-3;
  EXPECT_EQ(msg("t,s\n0,0\n100001,0.001\n", ms).rfind("p.csv:3:1: t = 100.001 s", 0), 0u);
  EXPECT_THROW(MakeProfileKnots({0, 1, 101}, {0, 0.001, 0.002}), InputError);
}

// A speed scale needs a speed column: without one it is refused by its field, not ignored.
TEST(Profile, SpeedScaleWithoutSpeedColumnIsRefused) {
  ProfileColumns cols;
  cols.v_scale = 2;
  try {
    ParseProfileCsv("t,s\n0,0\n0.01,0.001\n", "p.csv", cols);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("p.csv: v_scale: the profile has no v column", 0), 0u)
        << e.what();
  }
  // With a v column the scale applies.
  const ProfileKnots k = ParseProfileCsv("t,s,v\n0,0,0.1\n0.01,0.001,0.1\n", "p.csv", cols);
  EXPECT_EQ(k.v[0], 0.2);
}

}  // namespace
}  // namespace hrimpact
