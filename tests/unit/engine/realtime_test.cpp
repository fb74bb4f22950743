// RealtimeSession (docs/model.md §10): replay equivalence with the batch profile, refused
// ticks, render force, built-in motions in steps, state snapshots.
#include "hrimpact/core/realtime.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "hrimpact/util/error.hpp"

namespace hrimpact {
namespace {

ProfileKnots SomeProfile() {
  // An approach that slows, pauses a little deeper and comes back out (with v given).
  std::vector<double> t, s, v;
  for (int i = 0; i <= 120; ++i) {
    const double tt = i * 1e-3;
    t.push_back(tt);
    s.push_back(0.3 * tt - 2.0 * tt * tt + 1e-4 * std::sin(200 * tt));
    v.push_back(0.3 - 4.0 * tt + 0.02 * std::cos(200 * tt));
  }
  return MakeProfileKnots(t, s, v);
}

double Rel(double a, double b) { return std::abs(a - b) / std::max(1e-3, std::abs(b)); }

TEST(Realtime, ReplayOfProfileKnotsEqualsBatchAtEveryKnot) {
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    for (Contact c : {Contact::kBilateral, Contact::kUnilateral}) {
      const ProfileKnots k = SomeProfile();
      Scenario sc{.robot = RobotMotion::Profile(k), .contact = c, .t_end = k.t.back()};
      SimData ws;
      std::vector<Sample> batch;
      const SimResult& res = SimulateAt(ModelParams(kind), sc, {}, ws, k.t, batch);
      ASSERT_EQ(res.status, SimStatus::kOk) << res.message;
      RealtimeSession session({.params = ModelParams(kind), .contact = c});
      double peak = -1e300;
      for (std::size_t i = 0; i < k.t.size(); ++i) {
        const TickResult r = session.Step(k.t[i], k.s[i], k.v[i]);
        ASSERT_EQ(r.status, i == 0 ? TickStatus::kFirst : TickStatus::kOk) << i;
        const Sample& b = batch[i];
        EXPECT_LT(Rel(r.force, b.force), 1e-9) << ModelName(kind) << " knot " << i;
        EXPECT_LT(Rel(r.disp, b.disp), 1e-9) << i;
        EXPECT_LT(Rel(r.vel, b.vel), 1e-9) << i;
        EXPECT_LT(Rel(r.phi1, b.phi1), 1e-9) << i;
        EXPECT_EQ(r.mode1, b.mode1) << i;
        EXPECT_EQ(r.mode2, b.mode2) << i;
        peak = std::max(peak, r.peak_force);
      }
      EXPECT_LT(Rel(peak, res.metrics.peak_force), 1e-9);
      EXPECT_LT(Rel(session.metrics().peak_force, res.metrics.peak_force), 1e-9);
    }
  }
}

TEST(Realtime, LateRepeatedAndNonFiniteTicksAreRefusedStateUnchanged) {
  RealtimeSession s({.params = ModelParams(ModelKind::kPmla)});
  EXPECT_EQ(s.Step(0, 0, 0.3).status, TickStatus::kFirst);
  const TickResult a = s.Step(0.001, 0.0003, 0.3);
  ASSERT_EQ(a.status, TickStatus::kOk);
  const SessionState before = s.GetState();
  EXPECT_EQ(s.Step(0.001, 0.0004, 0.3).status, TickStatus::kLate);
  EXPECT_EQ(s.Step(0.0005, 0.0004, 0.3).status, TickStatus::kLate);
  EXPECT_EQ(s.Step(0.002, std::nan(""), 0.3).status, TickStatus::kNonFinite);
  EXPECT_EQ(s.Step(std::numeric_limits<double>::infinity(), 0, 0).status, TickStatus::kNonFinite);
  EXPECT_EQ(s.AdvanceTo(0.01).status, TickStatus::kWrongMode);
  EXPECT_EQ(s.GetState().bytes, before.bytes);
  EXPECT_EQ(s.time(), 0.001);
  // Bilateral contact must start at the surface.
  RealtimeSession b({.params = ModelParams(ModelKind::kPmla)});
  EXPECT_EQ(b.Step(0, -0.01, 0.3).status, TickStatus::kBadStart);
  EXPECT_TRUE(std::isnan(b.time()));
}

TEST(Realtime, UnilateralStartsAwayAndRendersScaledClampedForce) {
  RealtimeSession s({.params = ModelParams(ModelKind::kHuman),
                     .contact = Contact::kUnilateral,
                     .haptic_scale = 0.5,
                     .force_max = 10.0});
  const double v = 0.3;
  bool touched = false, clamped = false;
  for (int k = 0; k <= 200; ++k) {
    const double t = k * 1e-3, sp = -0.005 + v * t;  // 5 mm away at t = 0
    const TickResult r = s.Step(t, sp, v);
    ASSERT_TRUE(r.status == TickStatus::kOk || r.status == TickStatus::kFirst);
    if (sp < 0) EXPECT_EQ(r.force, 0.0) << t;
    EXPECT_EQ(r.render_force, std::min(10.0, std::max(0.0, 0.5 * r.force)));
    touched = touched || r.force > 0;
    clamped = clamped || r.render_force == 10.0;
    for (std::size_t i = 0; i < r.n_events; ++i)
      if (r.events[i].kind == Event::Kind::kContactRegained)
        EXPECT_NEAR(r.events[i].t, 0.005 / v, 1e-9);
  }
  EXPECT_TRUE(touched);
  EXPECT_TRUE(clamped);
}

TEST(Realtime, BuiltInMotionAdvancedInStepsMatchesBatch) {
  const ReactiveParams rp{.speed = 0.3, .detect_force = 25, .latency = 0.008, .brake = 4};
  Scenario sc{.robot = RobotMotion::Reactive(rp), .t_end = 0.3};
  SimData ws;
  SimOptions opt;
  opt.sampling = Sampling::None();
  const Metrics mb = Simulate(ModelParams(ModelKind::kPmla), sc, opt, ws).metrics;
  RealtimeSession s({.params = ModelParams(ModelKind::kPmla), .motion = sc.robot});
  EXPECT_EQ(s.AdvanceTo(0).status, TickStatus::kOk);
  bool detected = false;
  for (int k = 1; k <= 300; ++k) {
    const TickResult r = s.AdvanceTo(k * 1e-3);
    ASSERT_EQ(r.status, TickStatus::kOk);
    for (std::size_t i = 0; i < r.n_events; ++i)
      if (r.events[i].kind == Event::Kind::kDetect) {
        detected = true;
        EXPECT_NEAR(r.events[i].t, *mb.t_detect, 1e-7);
        EXPECT_GT(r.events[i].t, (k - 1) * 1e-3);
      }
  }
  EXPECT_TRUE(detected);
  const Metrics& m = s.metrics();
  EXPECT_LT(Rel(m.peak_force, mb.peak_force), 1e-6);
  EXPECT_LT(Rel(m.max_disp, mb.max_disp), 1e-6);
  EXPECT_LT(Rel(m.stop_depth, mb.stop_depth), 1e-6);
  EXPECT_NEAR(m.final_force, mb.final_force, 1e-5 * std::abs(mb.peak_force));
}

// Tick targets are not break points: the session takes up the step that crossed each
// target, so its steps are the batch run's and the state at every tick is the batch
// dense output there (a restart per tick was ~1e-6 off, step-size dependent).
// With either stepper (the snapshot holds the step in progress of each).
TEST(Realtime, BuiltInTicksAtAnyTimeFollowTheBatchSteps) {
  for (const Method method : {Method::kDopri5, Method::kDop853})
    for (const RobotMotion& motion :
         {RobotMotion::Decel(0.02, 3.0),
          RobotMotion::Reactive(
              {.speed = 0.3, .detect_force = 25, .latency = 0.008, .brake = 4})}) {
      Scenario sc{.robot = motion, .t_end = 0.3};
      SimOptions opt;
      opt.method = method;
      opt.sampling = Sampling::Grid(0.7e-3);  // ticks at no knot or break of either motion
      SimData ws;
      const SimResult& batch = Simulate(ModelParams(ModelKind::kPmla), sc, opt, ws);
      ASSERT_EQ(batch.status, SimStatus::kOk);
      SimOptions session_opt;
      session_opt.method = method;
      RealtimeSession s(
          {.params = ModelParams(ModelKind::kPmla), .options = session_opt, .motion = motion});
      ASSERT_EQ(s.AdvanceTo(0).status, TickStatus::kOk);
      double worst = 0;
      for (std::size_t k = 1; k + 1 < batch.samples.size(); ++k) {
        const Sample& b = batch.samples[k];
        const TickResult r = s.AdvanceTo(b.t);
        ASSERT_EQ(r.status, TickStatus::kOk);
        worst = std::max(worst, std::abs(r.force - b.force) / batch.metrics.peak_force);
        worst = std::max(worst, std::abs(r.phi1 - b.phi1) / std::abs(batch.metrics.max_rotation));
      }
      EXPECT_LT(worst, 1e-9) << MotionKindName(motion.kind) << " " << MethodName(method);
      EXPECT_EQ(s.metrics().steps, batch.metrics.steps)
          << MotionKindName(motion.kind) << " " << MethodName(method);
      EXPECT_LT(Rel(s.metrics().peak_force, batch.metrics.peak_force), 1e-12);
    }
}

TEST(Realtime, GetSetStateRollsBack) {
  RealtimeSession s(
      {.params = ModelParams(ModelKind::kPmla), .motion = RobotMotion::Decel(0.02, 3.0)});
  s.AdvanceTo(0.02);
  const SessionState st = s.GetState();
  const TickResult a = s.AdvanceTo(0.05);
  s.AdvanceTo(0.08);
  ASSERT_TRUE(s.SetState(st));
  const TickResult b = s.AdvanceTo(0.05);
  EXPECT_EQ(a.force, b.force);
  EXPECT_EQ(a.phi1, b.phi1);
  RealtimeSession other({.params = ModelParams(ModelKind::kHuman)});
  EXPECT_FALSE(other.SetState(st));
}

TEST(Realtime, InvalidConfigurationThrows) {
  EXPECT_THROW(RealtimeSession({.haptic_scale = 1.5}), InputError);
  EXPECT_THROW(RealtimeSession({.force_max = 0}), InputError);
  EXPECT_THROW(RealtimeSession({.max_steps_per_tick = 0}), InputError);
}

// A session and a batch run check the tolerances alike; only the session refuses an rtol
// double precision cannot meet (it must not fail mid-run): a batch run makes it a status.
TEST(Realtime, TolerancesAreCheckedAsInABatchRun) {
  auto session_error = [](const SimOptions& o) {
    try {
      RealtimeSession s({.options = o});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const Model model(ModelParams(ModelKind::kPmla));
  const Scenario sc;
  SimData data;
  const std::pair<SimOptions, const char*> bad[] = {
      {{.rtol = 0}, "rtol must be in "},
      {{.rtol = 1}, "rtol must be in "},
      {{.atol_scale = 0}, "atol_scale must be > 0 (got 0)"},
      {{.max_step = std::numeric_limits<double>::infinity()}, "max_step must be > 0 (got inf)"},
      {{.event_tol = -1}, "event_tol must be > 0"}};
  for (const auto& [o, why] : bad) {
    EXPECT_NE(session_error(o).find(why), std::string::npos) << session_error(o);
    const SimResult& r = Simulate(model, sc, o, data);
    EXPECT_EQ(r.status, SimStatus::kInvalidInput) << why;
    EXPECT_NE(r.message.find(why), std::string::npos) << r.message;
  }
  EXPECT_NE(session_error({.rtol = 0}).find("rtol must be in [1e-13, 1) (got 0)"),
            std::string::npos);
  EXPECT_NE(Simulate(model, sc, {.rtol = 0}, data).message.find("rtol must be in (0, 1) (got 0)"),
            std::string::npos);
  const SimOptions tiny{.rtol = 1e-14, .max_steps = 2000};
  EXPECT_NE(session_error(tiny).find("rtol must be in [1e-13, 1) (got 1e-14)"), std::string::npos);
  EXPECT_EQ(session_error({.rtol = 1e-13}), "");
  EXPECT_NE(Simulate(model, sc, tiny, data).status, SimStatus::kInvalidInput);
}

std::vector<Event::Kind> Kinds(const TickResult& r) {
  std::vector<Event::Kind> out;
  for (std::size_t i = 0; i < r.n_events; ++i) out.push_back(r.events[i].kind);
  return out;
}

// Contact regained at speed on a tick boundary: r br v = 3.2 N m > Ns = 3 N m, so the
// elbow breaks away at the contact itself; that switch is the tick's event like the
// contact (it was made silently, the mode changing with no event).
TEST(Realtime, BreakawayAtContactOnATickBoundaryIsInThatTicksEvents) {
  RealtimeSession s({.params = ModelParams(ModelKind::kPmla), .contact = Contact::kUnilateral});
  const double v = 1.0;
  for (int k = 0; k <= 4; ++k) {
    const double t = k * 1e-3;
    const TickResult r = s.Step(t, -0.002 + v * t, v);  // s = 0 exactly at t = 2 ms
    ASSERT_TRUE(r.status == TickStatus::kOk || r.status == TickStatus::kFirst);
    if (k < 2) {
      EXPECT_EQ(r.n_events, 0u) << k;
      EXPECT_EQ(r.mode1, 0) << k;
    } else if (k == 2) {
      ASSERT_EQ(Kinds(r), (std::vector{Event::Kind::kContactRegained, Event::Kind::kStickToSlip}));
      EXPECT_EQ(r.events[1].t, 0.002);
      EXPECT_EQ(r.events[1].joint, 0);
      EXPECT_EQ(r.mode1, 1);
    } else {
      EXPECT_EQ(r.mode1, 1) << k;
    }
  }
  EXPECT_EQ(s.metrics().switches, 2);
}

// The human arm likewise, per joint: at 9 m/s both joints break away at the contact,
// and every joint that leaves stick has its event.
TEST(Realtime, HumanBreakawayAtContactIsAnEventPerJoint) {
  RealtimeSession s({.params = ModelParams(ModelKind::kHuman), .contact = Contact::kUnilateral});
  const double v = 9.0;
  int slips = 0;
  std::array<int, 2> mode_seen{0, 0};
  for (int k = 0; k <= 4; ++k) {
    const double t = k * 1e-3;
    const TickResult r = s.Step(t, -0.005 + v * t, v);
    ASSERT_TRUE(r.status == TickStatus::kOk || r.status == TickStatus::kFirst);
    for (std::size_t i = 0; i < r.n_events; ++i)
      if (r.events[i].kind == Event::Kind::kStickToSlip) {
        ++slips;
        mode_seen[static_cast<std::size_t>(r.events[i].joint)] = 1;
      }
    if (r.mode1 != 0) EXPECT_EQ(mode_seen[0], 1) << "joint 0 slips with no event, tick " << k;
    if (r.mode2 != 0) EXPECT_EQ(mode_seen[1], 1) << "joint 1 slips with no event, tick " << k;
  }
  EXPECT_EQ(slips, 2);
}

// TickResult::steps: the tick's integration steps, adding up to the run's.
TEST(Realtime, TickStepsAddUpToTheRunsSteps) {
  const RobotMotion motion =
      RobotMotion::Reactive({.speed = 0.3, .detect_force = 25, .latency = 0.008, .brake = 4});
  Scenario sc{.robot = motion, .t_end = 0.3};
  SimData ws;
  SimOptions opt;
  opt.sampling = Sampling::None();
  const SimResult& batch = Simulate(ModelParams(ModelKind::kPmla), sc, opt, ws);
  ASSERT_EQ(batch.status, SimStatus::kOk);
  RealtimeSession built_in({.params = ModelParams(ModelKind::kPmla), .motion = motion});
  RealtimeSession driven({.params = ModelParams(ModelKind::kPmla)});
  long sum_built_in = built_in.AdvanceTo(0).steps, sum_driven = 0, busy_ticks = 0;
  for (int k = 0; k <= 300; ++k) {
    const double t = k * 1e-3;
    if (k > 0) sum_built_in += built_in.AdvanceTo(t).steps;
    const TickResult r = driven.Step(t, 0.3 * t - 2.0 * t * t, 0.3 - 4.0 * t);
    EXPECT_GE(r.steps, 0);
    sum_driven += r.steps;
    busy_ticks += r.steps > 0;
  }
  EXPECT_EQ(sum_built_in, batch.metrics.steps);
  EXPECT_EQ(sum_driven, driven.metrics().steps);
  EXPECT_GT(busy_ticks, 10);
  // A refused tick takes none.
  EXPECT_EQ(driven.Step(0.1, 0, 0).steps, 0);
}

}  // namespace
}  // namespace hrimpact
