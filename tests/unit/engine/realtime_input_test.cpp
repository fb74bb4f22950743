// RealtimeSession as a bounded, total function of its input: out-of-range ticks refused
// with the field named and the state unchanged, refusals answered with the latest
// accepted tick's figures, long gaps at rest, no per-tick growth, the tick text.
#include <gtest/gtest.h>
#include <malloc.h>

#include <cmath>
#include <limits>
#include <string>

#include "hrimpact/core/realtime.hpp"

namespace hrimpact {
namespace {

constexpr double kPi = 3.14159265358979323846;

RealtimeConfig Unilateral(ModelKind kind = ModelKind::kPmla) {
  return {.params = ModelParams(kind), .contact = Contact::kUnilateral};
}

// The figures a refusal must answer with: those of the latest accepted tick.
void ExpectSameFigures(const TickResult& a, const TickResult& b) {
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.s, b.s);
  EXPECT_EQ(a.force, b.force);
  EXPECT_EQ(a.render_force, b.render_force);
  EXPECT_EQ(a.peak_force, b.peak_force);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.disp, b.disp);
  EXPECT_EQ(a.phi1, b.phi1);
  EXPECT_EQ(a.omega1, b.omega1);
}

TEST(RealtimeInput, HugeFiniteTicksAreRefusedNamingTheFieldAndChangeNothing) {
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    RealtimeSession s(Unilateral(kind)), ref(Unilateral(kind));
    TickResult last;
    struct Bad {
      double t, s, v;
      TickStatus status;
      TickField field;
    };
    const Bad bad[] = {
        {0, 0, 1e308, TickStatus::kOutOfRange, TickField::kV},
        {0, 0, -2e307, TickStatus::kOutOfRange, TickField::kV},
        {0, 0, 10.5, TickStatus::kOutOfRange, TickField::kV},
        {0, 1e300, 0.25, TickStatus::kOutOfRange, TickField::kS},
        {0, -1.5, 0, TickStatus::kOutOfRange, TickField::kS},
        {1e300, 0, 0.25, TickStatus::kOutOfRange, TickField::kT},
        {0, std::nan(""), 0, TickStatus::kNonFinite, TickField::kS},
        {0, 0, -std::numeric_limits<double>::infinity(), TickStatus::kNonFinite, TickField::kV}};
    for (int k = 0; k <= 40; ++k) {
      const double t = k * 1e-3, sp = -0.002 + 0.25 * t;
      for (const Bad& b : bad) {
        const double bt = b.t == 0 ? t + 5e-4 : b.t;
        const TickResult r = s.Step(bt, b.s, b.v);
        EXPECT_EQ(r.status, b.status) << k;
        EXPECT_EQ(r.field, b.field) << k;
        EXPECT_EQ(r.steps, 0);
        if (k > 0) ExpectSameFigures(r, last);
        const std::string why = s.RefusalReason(r, bt, b.s, b.v);
        EXPECT_NE(why.find(std::string(TickFieldName(b.field)) + " = "), std::string::npos) << why;
      }
      last = s.Step(t, sp, 0.25);
      const TickResult want = ref.Step(t, sp, 0.25);
      ASSERT_EQ(last.status, k == 0 ? TickStatus::kFirst : TickStatus::kOk) << k;
      EXPECT_EQ(last.force, want.force) << k;
      EXPECT_EQ(last.x, want.x) << k;
      EXPECT_EQ(last.phi1, want.phi1) << k;
      EXPECT_EQ(s.GetState().bytes, ref.GetState().bytes) << k;
    }
    EXPECT_GT(last.force, 0);  // the impact happened, undisturbed by the refusals
    EXPECT_EQ(s.metrics().peak_force, ref.metrics().peak_force);
  }
}

TEST(RealtimeInput, TicksLessThanAMicrosecondApartAreLate) {
  RealtimeSession s(Unilateral());
  ASSERT_EQ(s.Step(0, -0.001, 0.1).status, TickStatus::kFirst);
  const TickResult r = s.Step(0.9e-6, -0.001, 0.1);
  EXPECT_EQ(r.status, TickStatus::kLate);
  EXPECT_EQ(r.field, TickField::kT);
  EXPECT_EQ(s.Step(1.1e-6, -0.001, 0.1).status, TickStatus::kOk);
}

TEST(RealtimeInput, OverBudgetTickAnswersWithTheLastGoodTickAndKeepsTheState) {
  RealtimeConfig cfg = Unilateral();
  cfg.max_steps_per_tick = 6;
  RealtimeSession s(cfg);
  TickResult good;
  int over = 0;
  for (int k = 0; k <= 30; ++k) {
    const double t = k * 2e-3;
    const SessionState before = s.GetState();
    const TickResult r = s.Step(t, -0.001 + 0.25 * t, 0.25);
    if (r.status != TickStatus::kOk && r.status != TickStatus::kFirst) {
      // over_budget, or (once the latest accepted tick is far behind) out_of_range
      over += r.status == TickStatus::kOverBudget;
      ExpectSameFigures(r, good);
      EXPECT_EQ(r.steps, 0);
      EXPECT_EQ(r.n_events, 0u);
      EXPECT_EQ(s.GetState().bytes, before.bytes);
      EXPECT_EQ(s.time(), good.t);
    } else {
      good = r;
    }
  }
  EXPECT_GT(over, 0);  // the contact ticks need more than 6 steps
}

TEST(RealtimeInput, AnyGapAtRestIsAcceptedAndChangesNothing) {
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    const double gap = 3600.0;
    RealtimeSession s(Unilateral(kind)), ref(Unilateral(kind));
    ASSERT_EQ(s.Step(0, -0.001, 0).status, TickStatus::kFirst);
    ASSERT_EQ(ref.Step(gap, -0.001, 0).status, TickStatus::kFirst);
    for (double t : {0.001, 30.0, gap}) {
      const TickResult r = s.Step(t, -0.001, 0);
      ASSERT_EQ(r.status, TickStatus::kOk) << t;
      EXPECT_EQ(r.steps, 0) << t;
    }
    // Then an impact: the same as in a session that started at the end of the gap.
    double peak = 0;
    for (int k = 1; k <= 60; ++k) {
      const double dt = k * 1e-3, sp = -0.001 + 0.2 * dt;
      const TickResult r = s.Step(gap + dt, sp, 0.2), w = ref.Step(gap + dt, sp, 0.2);
      ASSERT_EQ(r.status, TickStatus::kOk) << k;
      EXPECT_NEAR(r.force, w.force, 1e-9 * std::max(1.0, w.force)) << k;
      peak = std::max(peak, r.force);
    }
    EXPECT_GT(peak, 1.0);
  }
}

TEST(RealtimeInput, HeldInContactAGapIsAcceptedOnceTheJointsStick) {
  RealtimeSession s({.params = ModelParams(ModelKind::kPmla)});  // bilateral: starts at 0
  TickResult r = s.Step(0, 0, 0);
  for (int k = 1; k <= 10; ++k) r = s.Step(k * 1e-3, 2e-4 * k, 0.2);  // 2 mm in 10 ms
  r = s.Step(0.011, 0.002, 0);
  ASSERT_EQ(r.status, TickStatus::kOk);
  for (int k = 12; k <= 2000; ++k) r = s.Step(k * 1e-3, 0.002, 0);  // held 2 s
  ASSERT_EQ(r.status, TickStatus::kOk);
  const TickResult after = s.Step(62.0, 0.002, 0);  // a minute later, still held
  ASSERT_EQ(after.status, TickStatus::kOk) << s.RefusalReason(after, 62, 0.002, 0);
  EXPECT_LT(after.steps, 2000);
  EXPECT_NEAR(after.force, r.force, 1e-9 * std::max(1.0, r.force));
  EXPECT_NEAR(after.phi1, r.phi1, 1e-12);
}

TEST(RealtimeInput, AMovingTickLongerThanTheBudgetCanSpanIsRefusedNamingT) {
  RealtimeSession s(Unilateral());
  ASSERT_EQ(s.Step(0, -0.005, 0.001).status, TickStatus::kFirst);
  const TickResult r = s.Step(30, -0.004, 0);  // 2000 steps of at most 5 ms: 10 s
  EXPECT_EQ(r.status, TickStatus::kOutOfRange);
  EXPECT_EQ(r.field, TickField::kT);
  EXPECT_NE(s.RefusalReason(r, 30, -0.004, 0).find("longer than the 10 s"), std::string::npos)
      << s.RefusalReason(r, 30, -0.004, 0);
  EXPECT_EQ(s.Step(5, -0.004, 0).status, TickStatus::kOk);  // within the span: integrated
}

// A session whose host clock starts far from 0 (here 10^6 s, where t's rounding is
// 1.2e-10 s, beyond the events' 1e-12 s) gives the impact of one that starts at 0.
TEST(RealtimeInput, AClockFarFromZeroGivesTheSameImpact) {
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman}) {
    const double t0 = 1e6;
    RealtimeSession s(Unilateral(kind)), ref(Unilateral(kind));
    double peak = 0;
    for (int k = 0; k <= 60; ++k) {
      // The contact at 5.25 ms, between ticks (t0 + dt is dt to 1.2e-10 s only).
      const double dt = k * 1e-3, sp = -0.00105 + 0.2 * dt;
      const TickResult r = s.Step(t0 + dt, sp, 0.2), w = ref.Step(dt, sp, 0.2);
      ASSERT_EQ(r.status, w.status) << k << ": " << s.RefusalReason(r, t0 + dt, sp, 0.2);
      EXPECT_EQ(r.t, t0 + dt);
      EXPECT_NEAR(r.force, w.force, 1e-6 * std::max(1.0, w.force)) << k;
      ASSERT_EQ(r.n_events, w.n_events) << k;
      for (std::size_t i = 0; i < r.n_events; ++i)
        EXPECT_NEAR(r.events[i].t, t0 + w.events[i].t, 1e-9) << k;
      peak = std::max(peak, r.force);
    }
    EXPECT_GT(peak, 1.0);
    EXPECT_NEAR(s.metrics().t_peak_force, t0 + ref.metrics().t_peak_force, 1e-6);
  }
}

// 10^6 ticks at 500 Hz (2 000 s: a clock counted from 0 no longer resolves the events
// after ~1 000 s), a touch every 0.1 s: no tick fails (the chattering guard bounds a
// tick, not the session, whose switches add up far beyond max_switches) and the heap
// does not grow.
TEST(RealtimeInput, AMillionTicksOfTouchesNeitherFailNorGrow) {
  RealtimeSession s(Unilateral());
  const double w = 2 * kPi * 10.0, amp = 0.003;
  std::size_t heap_after_warmup = 0;
  long refused = 0;
  for (long k = 0; k < 1000000; ++k) {
    const double t = k * 2e-3, sn = std::sin(w * t), cs = std::cos(w * t);
    const double sp = -0.001 + (sn > 0 ? amp * sn * sn : 0.0);
    const double v = sn > 0 ? amp * 2 * sn * cs * w : 0.0;
    const TickResult r = s.Step(t, sp, v);
    if (r.status != TickStatus::kOk && r.status != TickStatus::kFirst) {
      if (++refused < 5) ADD_FAILURE() << "tick " << k << ": " << s.RefusalReason(r, t, sp, v);
    }
    if (k == 1000) heap_after_warmup = mallinfo2().uordblks;
  }
  EXPECT_EQ(refused, 0);
  EXPECT_GT(s.metrics().switches, 10000);  // more than a batch run's max_switches
  EXPECT_EQ(mallinfo2().uordblks, heap_after_warmup);
}

TEST(RealtimeInput, TickTextIsRefusedWholeWhenNotExactlyATick) {
  TickText in;
  EXPECT_EQ(ParseTickText("0.001, -0.002 ,\t0.25\r\n", in), "");
  EXPECT_EQ(in.t, 0.001);
  EXPECT_EQ(in.s, -0.002);
  EXPECT_EQ(in.v, 0.25);
  EXPECT_TRUE(in.has_v);
  EXPECT_EQ(ParseTickText("0.001,-0.002", in), "");
  EXPECT_FALSE(in.has_v);
  EXPECT_NE(ParseTickText(std::string("0.001,0\0,0", 10), in).find("control byte 0x00"),
            std::string::npos);
  EXPECT_NE(ParseTickText("0.001,\x1b]0;x\x07,0", in).find("control byte 0x1B"), std::string::npos);
  EXPECT_NE(ParseTickText("0.001,0\n0.002,0", in).find("control byte 0x0A"), std::string::npos);
  const std::string tail = std::string(kMaxTickTextBytes, ' ') + "0.002,0.0004,0.2";
  EXPECT_NE(ParseTickText(tail, in).find("longer than the 1024 bytes"), std::string::npos);
  const std::string why = ParseTickText("0.001,\xff\xfe,0", in);
  EXPECT_NE(why.find("is not a number"), std::string::npos);
  EXPECT_EQ(why.find('\xff'), std::string::npos) << why;  // escaped in the reason
  EXPECT_NE(ParseTickText("1,2,3,4", in), "");
  EXPECT_NE(ParseTickText("1", in), "");
  EXPECT_NE(ParseTickText("1,,2", in), "");
}

}  // namespace
}  // namespace hrimpact
