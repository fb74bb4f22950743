// SimulateBatch (the hybrid driver's lanes, src/engine/hybrid_batch.hpp): every result is
// Simulate()'s bit for bit, for every system type, stepper, contact and sampling, with
// scenarios that finish at different times (a lane takes the next one while the others
// go on), invalid ones among them, and stretches of different system types.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "hrimpact/core/simulate.hpp"
#include "same_bits.hpp"

namespace hrimpact {
namespace {

using testing::SameBits;
#define EXPECT_BITS(a, b, what) EXPECT_TRUE(SameBits(a, b)) << what << ": " << (a) << " vs " << (b)

void ExpectSame(const SimResult& a, const SimResult& b, const std::string& where) {
  ASSERT_EQ(a.status, b.status) << where << ": " << a.message << " / " << b.message;
  EXPECT_EQ(a.message, b.message) << where;
  EXPECT_EQ(testing::MetricsDiffer(a.metrics, b.metrics), "") << where;
  ASSERT_EQ(a.events.size(), b.events.size()) << where;
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_BITS(a.events[i].t, b.events[i].t, where + " event t");
    EXPECT_EQ(a.events[i].kind, b.events[i].kind) << where;
    EXPECT_EQ(a.events[i].joint, b.events[i].joint) << where;
  }
  ASSERT_EQ(a.samples.size(), b.samples.size()) << where;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const Sample &p = a.samples[i], &q = b.samples[i];
    for (auto f :
         {&Sample::t, &Sample::s, &Sample::force, &Sample::x, &Sample::phi1, &Sample::omega1,
          &Sample::phi2, &Sample::omega2, &Sample::disp, &Sample::vel, &Sample::sdot})
      EXPECT_BITS(p.*f, q.*f, where + " sample " + std::to_string(i));
    EXPECT_EQ(p.mode1, q.mode1) << where;
    EXPECT_EQ(p.mode2, q.mode2) << where;
  }
}

// A mix of every system type: decel over a grid of depths and decelerations (runs of
// different lengths), reactive ones (hold, retract), robots of finite mass, an invalid
// scenario, and a stretch of one type shorter than the lanes.
std::vector<Scenario> Mixed(Contact contact) {
  std::vector<Scenario> v;
  for (double h : {0.010, 0.017, 0.024, 0.030})
    for (double a : {1.0, 2.3, 5.0})
      v.push_back({.robot = RobotMotion::Decel(h, a), .contact = contact});
  v.push_back({.robot = RobotMotion::Decel(0.02, -1.0), .contact = contact});  // invalid
  for (double speed : {0.2, 0.5, 0.9}) {
    ReactiveParams r{.speed = speed, .detect_force = 40.0, .latency = 0.01};
    v.push_back({.robot = RobotMotion::Reactive(r), .contact = contact});
    r.after = AfterStop::kRetract;
    v.push_back({.robot = RobotMotion::Reactive(r), .contact = contact});
  }
  for (double mass : {2.0, 10.0, 40.0, 5.0, 80.0}) {
    Scenario s{.robot = RobotMotion::Decel(0.02, 3.0), .contact = contact};
    s.robot.robot_mass = mass;
    v.push_back(s);
  }
  v.push_back({.robot = RobotMotion::Decel(0.015, 2.0), .contact = contact});
  return v;
}

struct BatchCase {
  ModelKind kind;
  Method method;
  Contact contact;
  bool energy;
  Sampling::Kind sampling;
};
void PrintTo(const BatchCase& c, std::ostream* os) {
  *os << ModelName(c.kind) << '_' << MethodName(c.method) << '_' << ContactName(c.contact)
      << (c.energy ? "_energy" : "") << "_sampling" << static_cast<int>(c.sampling);
}

class BatchIsSimulate : public ::testing::TestWithParam<BatchCase> {};

TEST_P(BatchIsSimulate, BitForBit) {
  const BatchCase& c = GetParam();
  const Model model{ModelParams(c.kind)};
  SimOptions opt;
  opt.method = c.method;
  opt.track_energy = c.energy;
  const std::vector<double> times{-0.01, 0.0, 0.004, 0.0333, 0.1, 0.25};
  opt.sampling = Sampling::None();
  if (c.sampling == Sampling::Kind::kGrid) opt.sampling = Sampling::Grid(1e-3);
  if (c.sampling == Sampling::Kind::kTimes) opt.sampling = Sampling::At(times);
  const std::vector<Scenario> sc = Mixed(c.contact);
  std::vector<SimResult> batch(sc.size());
  // Twice into the same results: the second call starts from filled buffers.
  for (int round = 0; round < 2; ++round) {
    SimulateBatch(model, sc, opt, batch);
    SimData data;
    int ok = 0;
    for (std::size_t i = 0; i < sc.size(); ++i) {
      const SimResult& one = Simulate(model, sc[i], opt, data);
      ok += one.status == SimStatus::kOk ? 1 : 0;
      ExpectSame(batch[i], one, "scenario " + std::to_string(i));
    }
    EXPECT_EQ(ok, static_cast<int>(sc.size()) - 1);  // all but the invalid one ran
  }
}

std::vector<BatchCase> Cases() {
  std::vector<BatchCase> v;
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman})
    for (Method method : {Method::kDopri5, Method::kDop853})
      for (Contact contact : {Contact::kBilateral, Contact::kUnilateral})
        v.push_back({kind, method, contact, false, Sampling::Kind::kNone});
  for (ModelKind kind : {ModelKind::kPmla, ModelKind::kHuman})
    for (Sampling::Kind s : {Sampling::Kind::kGrid, Sampling::Kind::kTimes})
      v.push_back({kind, Method::kDopri5, Contact::kUnilateral, false, s});
  v.push_back(
      {ModelKind::kPmla, Method::kDopri5, Contact::kUnilateral, true, Sampling::Kind::kNone});
  return v;
}
INSTANTIATE_TEST_SUITE_P(Lanes, BatchIsSimulate, ::testing::ValuesIn(Cases()));

TEST(SimulateBatch, EmptyAndShortBatches) {
  const Model model{ModelParams(ModelKind::kPmla)};
  std::vector<SimResult> none;
  SimulateBatch(model, {}, SimOptions{}, none);  // nothing to do, nothing touched
  const std::vector<Scenario> one{{.robot = RobotMotion::Decel(0.02, 3.0)}};
  std::vector<SimResult> r(1);
  SimulateBatch(model, one, SimOptions{}, r);
  SimData data;
  ExpectSame(r[0], Simulate(model, one[0], SimOptions{}, data), "one scenario");
}

}  // namespace
}  // namespace hrimpact
