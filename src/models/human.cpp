// Human arm model (2 DOF shoulder + elbow, posture-dependent inertia, per-joint muscle
// stick-slip), docs/model.md §4; the robot prescribed (§1, §9) or a body of finite mass
// (§11), the tissue law of §2/§12.
//
// Note on energy: the paper's decoupled equations (22, 24) omit the inertia-coupling
// term ½·J'(φ2)·φ̇2·φ̇1² (and the off-diagonal inertia), so this model does not conserve
// energy exactly; no energy balance is asserted for it.
#include <cmath>

#include "engine/session_engine.hpp"
#include "engine/sincos.hpp"
#include "hrimpact/core/probes.hpp"
#include "models/arm_modes.hpp"
#include "models/arm_runs.hpp"
#include "models/contact_law.hpp"
#include "models/models.hpp"
#include "models/robot_body.hpp"

namespace hrimpact::detail {
namespace {

/// The human arm's reset maps, one per witness row (Apply() selects by it).
enum class HumanReset : std::uint8_t {
  kMotionBreak,
  kShoulder,
  kElbow,
  kContact,
  kDetect,
  kRobotSpeed
};
inline constexpr std::array<WitnessSpec<HumanReset>, 6> kHumanWitnesses{{
    MotionBreakWitness(HumanReset::kMotionBreak),
    {"shoulder_stick_slip", Crossing::kPositiveThenNonPositive, HumanReset::kShoulder},
    {"elbow_stick_slip", Crossing::kPositiveThenNonPositive, HumanReset::kElbow},
    {"contact", Crossing::kPositiveThenNonPositive, HumanReset::kContact},
    DetectionWitness(HumanReset::kDetect),
    RobotSpeedWitness(HumanReset::kRobotSpeed),
}};

/// The human arm in one hybrid mode. State: φ1, ω1, φ2, ω2 [, s, s' of a robot with
/// finite mass]. kDetect: the motion may detect the collision (reactive), so the
/// detection witness is armed. kBody: the robot has a finite mass (docs/model.md §11).
template <bool kDetect, bool kBody = false>
struct HumanSystem {
  using Body = RobotBodyLayout<4, kBody, 0>;
  using State = std::array<double, Body::kSize>;
  using Reset = HumanReset;
  static constexpr auto kWitnesses = WitnessPrefix < kBody ? 6
                                     : kDetect             ? 5
                                                           : 4 > (kHumanWitnesses);
  static constexpr auto kMonitors = kArmMonitors;
  using Modes = ArmModes;
  using Witness = std::array<double, kWitnesses.size()>;
  static constexpr int W(Reset r) { return WitnessIndex(kWitnesses, r); }

  // Copies of the model's parameters and constants: next to the stepper on the stack
  // (see performance.md).
  const HumanParams p;
  const HumanConstants pre;
  const TissueLaw law;
  ArmModes m;  // the robot's motion track, the joints (0 stick, ±1 slip) and the contact
  mutable long rhs_evals = 0;
  mutable double s_end = 0;  // kBody: the robot's s at t_end (Finish)

  HumanSystem(const HumanParams& params, const HumanConstants& constants, Contact contact,
              const MotionTrack& track)
      : p(params), pre(constants), law(constants.law, contact, params.Kr, params.br, params.hc) {
    m.track = track;
  }

  /// Shoulder inertia J(φ2), eq. 21 (with the cylinder's (1/12) m l² [choice]).
  /// From cos φ2, sin φ2 (no further trigonometry): cos(φ0 + φ2) expanded.
  double JShoulder(double c2, double s2) const {
    return pre.J_const - pre.J_coupling * (pre.cos_phi0 * c2 - pre.sin_phi0 * s2);
  }

  /// Kinematics of the impact point and the contact force at a state.
  struct Kin {
    double Px, Py, c12, s12;  // impact point, cos/sin(φ1+φ2)
    double vel;               // -dPy/dt [m/s]
    double x, xd, f;          // compression, rate, force
    double Q1, Q2;            // generalized forces [N m]
    double c2, s2;            // cos/sin φ2
    double s, sd, sdd;        // robot position, speed, acceleration
  };
  [[gnu::always_inline]] Kin KinAt(double t, const State& q) const {
    Kin k;
    Body::Robot(m.track, t, q, k.s, k.sd, k.sdd);
    const double s = k.s, sd = k.sd;
    double c1, s1, c2, s2;
    SinCos(q[0], s1, c1);
    SinCos(q[2], s2, c2);
    k.c2 = c2;
    k.s2 = s2;
    const double ax = pre.Rx + p.r * c2, ay = pre.Ry - p.r * s2;
    k.Px = c1 * ax + s1 * ay;
    k.Py = -s1 * ax + c1 * ay;
    k.c12 = c1 * c2 - s1 * s2;
    k.s12 = s1 * c2 + c1 * s2;
    // Terms that do not depend on the angles are grouped so that they are ready
    // before sin/cos are: the RHS's latency is the chain angle -> force -> torque.
    const double lever2 = p.r * k.c12;
    k.vel = k.Px * q[1] + lever2 * q[3];
    k.x = k.Py + (s - pre.Ry);
    k.xd = sd - k.vel;
    k.f = law.Force(k.x, k.xd, m.pushing);
    if constexpr (kBody) k.sdd = Body::Acceleration(m.track, k.f);
    k.Q1 = k.f * k.Px;
    k.Q2 = k.f * lever2;
    return k;
  }

  // Inlined into the stepper's stages and flattened (as Witnesses and Probe), whatever
  // the inliner's budget says: a call per stage, with the state spilled around it, cost
  // 15-20 % of a simulation once the motion made the RHS larger.
  [[gnu::flatten]] void operator()(const State& q, State& dq, double t) const {
    ++rhs_evals;
    if (m.joint[0] == 0 && m.joint[1] == 0) {  // both joints stuck: the arm does not move
      for (std::size_t i = 0; i < 4; ++i) dq[i] = 0.0;
      if constexpr (kBody) Body::Rates(m.track, q, KinAt(t, q).f, dq);
      return;
    }
    const Kin k = KinAt(t, q);
    Body::Rates(m.track, q, k.f, dq);
    dq[0] = m.joint[0] != 0 ? q[1] : 0.0;
    // 1/J(φ2) depends on φ2 alone: computed while the force is, then a multiply.
    const double inv_J = 1.0 / JShoulder(k.c2, k.s2);
    dq[1] = m.joint[0] != 0 ? (k.Q1 - (p.b1 * q[1] + p.K1 * m.joint[0])) * inv_J : 0.0;
    dq[2] = m.joint[1] != 0 ? q[3] : 0.0;
    dq[3] = m.joint[1] != 0 ? (k.Q2 - (p.b2 * q[3] + p.K2 * m.joint[1])) * pre.inv_J_elbow : 0.0;
  }

  [[gnu::flatten]] void Witnesses(double t, const State& q, Witness& g) const {
    WitnessesOf(t, q, KinAt(t, q), g);
  }
  [[gnu::flatten]] void Probe(double t, const State& q, const State& dq, Witness& g,
                              ArmMonitors& o) const {
    const Kin k = KinAt(t, q);
    WitnessesOf(t, q, k, g);
    o = ObserveOf(q, dq, k);
  }
  void WitnessesOf(double t, const State& q, const Kin& k, Witness& g) const {
    g[W(Reset::kMotionBreak)] = m.track.BreakWitness(t);
    g[W(Reset::kShoulder)] = m.joint[0] == 0 ? p.K1 - std::abs(k.Q1) : m.joint[0] * q[1];
    g[W(Reset::kElbow)] = m.joint[1] == 0 ? p.K2 - std::abs(k.Q2) : m.joint[1] * q[3];
    g[W(Reset::kContact)] = law.Witness(k.x, k.xd, m.pushing);
    if constexpr (kDetect || kBody) g[W(Reset::kDetect)] = m.track.DetectWitness(k.f);
    if constexpr (kBody) g[W(Reset::kRobotSpeed)] = m.track.SpeedWitness(k.sd);
  }

  template <class Sink>
  int Apply(Reset ev, double t, State& q, Sink& events) {
    if (const std::optional<int> n = ApplyArmReset(ev, m, t, events)) return *n;
    if (ev == Reset::kRobotSpeed) return Body::SpeedZero(m.track, t, q, events);
    JointReset(ev == Reset::kShoulder ? 0 : 1, t, q, events);  // kShoulder or kElbow
    return 1;
  }
  // Joint j's stick/slip witness crossed: break away, stick or reverse.
  template <class Sink>
  void JointReset(int j, double t, State& q, Sink& events) {
    const double K = j == 0 ? p.K1 : p.K2;
    if (m.joint[j] == 0) {
      const Kin k = KinAt(t, q);
      const double Q = j == 0 ? k.Q1 : k.Q2;
      m.joint[j] = Q >= 0 ? 1 : -1;
      events.push_back({t, Event::Kind::kStickToSlip, j});
      return;
    }
    q[2 * j + 1] = 0.0;
    const Kin k = KinAt(t, q);
    const double Q = j == 0 ? k.Q1 : k.Q2;
    if (std::abs(Q) <= K) {
      m.joint[j] = 0;
      events.push_back({t, Event::Kind::kSlipToStick, j});
    } else {
      m.joint[j] = Q > 0 ? 1 : -1;
      events.push_back({t, Event::Kind::kReversal, j});
    }
  }

  // The start of a free robot: s = 0, s' = v (docs/model.md §11).
  void InitialState(State& q) const { Body::Initial(m.track, q); }
  // At rest at t: the joints stuck; a unilateral contact pushes unless the robot is away
  // (x < 0) or pulling.
  void StartModes(double t, const State& q) {
    m.joint = {0, 0};
    const Kin k = KinAt(t, q);
    m.pushing = law.StartsPushing(k.x, k.xd);
    const Kin kc = KinAt(t, q);  // the torques with the contact's mode
    for (int j = 0; j < 2; ++j)  // a joint slips from the start when its torque is at the limit
      if (BreaksAway(j, kc)) m.joint[j] = (j == 0 ? kc.Q1 : kc.Q2) > 0 ? 1 : -1;
  }
  // Joint j stuck with its torque already at its limit (e.g. contact regained at speed).
  bool BreaksAway(int j, const Kin& k) const {
    const double Q = j == 0 ? k.Q1 : k.Q2, K = j == 0 ? p.K1 : p.K2;
    return m.joint[j] == 0 && std::abs(Q) >= K && Q != 0;
  }
  void SetModes(const ArmModes& modes) { m = modes; }
  template <class Sink>
  int InitModes(double t, State& q, Sink& events) {
    int n = SettleMotion(m.track, t, events, [&] { return KinAt(t, q).f; });
    n += Body::Settle(m.track, t, q, events);
    // A stuck joint whose torque already reaches its limit breaks away now: a switch
    // like the witness's (after the start, which StartModes settled).
    const Kin k = KinAt(t, q);
    for (int j = 0; j < 2; ++j)
      if (BreaksAway(j, k)) {
        m.joint[j] = (j == 0 ? k.Q1 : k.Q2) > 0 ? 1 : -1;
        events.push_back({t, Event::Kind::kStickToSlip, j});
        ++n;
      }
    return n;
  }

  ArmMonitors Observe(double t, const State& q, const State& dq) const {
    return ObserveOf(q, dq, KinAt(t, q));
  }
  ArmMonitors ObserveOf(const State& q, const State& dq, const Kin& k) const {
    const double sdd = k.sdd;
    const double w1 = q[1], w2 = q[3];
    const double Pxd = k.Py * w1 - p.r * k.s12 * w2;
    const double dvel =
        Pxd * w1 + k.Px * dq[1] - p.r * k.s12 * (w1 + w2) * w2 + p.r * k.c12 * dq[3];
    const double dforce = law.ForceRate(k.x, k.xd, sdd - dvel, m.pushing);
    return {{{k.f, dforce},
             {pre.Ry - k.Py, k.vel},
             {k.vel, dvel},
             {std::max(std::abs(q[0]), std::abs(q[2])), 0.0},
             {k.sd, 0.0}}};
  }

  Sample MakeSample(double t, const State& q) const {
    const Kin k = KinAt(t, q);
    return Sample{t,    k.s,           k.f,   k.x,        q[0],       q[1], q[2],
                  q[3], pre.Ry - k.Py, k.vel, m.joint[0], m.joint[1], k.sd};
  }

  bool Stationary() const { return m.track.at_rest() && m.joint[0] == 0 && m.joint[1] == 0; }
  // The witness equal to the force monitor in this mode (unilateral, pushing), or none.
  WitnessMonitor WitnessAsMonitor() const {
    if (law.WitnessIsForce() && m.pushing) return {W(Reset::kContact), kForce};
    return {};
  }
  const ArmModes& modes() const { return m; }
  MotionTrack& track() { return m.track; }
  const MotionTrack& track() const { return m.track; }
  // Every joint sticks: the state is constant while the robot holds still (a robot body
  // moves under its own dynamics, so never).
  bool Frozen() const { return !kBody && m.joint[0] == 0 && m.joint[1] == 0; }
  void FillTick(double t, const State& q,
                const std::array<ExtremumTracker, kMonitors.size()>& tick_max,
                TickResult& r) const {
    FillArmTick(MakeSample(t, q), tick_max, r);
  }
  void Finish(double t, const State& q, const MonitorSummary<kMonitors.size()>& sum,
              Metrics& out) const {
    ArmMetrics(sum, out);
    MotionMetrics(m.track, t, out);
    if constexpr (kBody) s_end = q[Body::kS];
  }
};

static_assert(HybridSystem<HumanSystem<false>> && HybridSystem<HumanSystem<true>> &&
              HybridSystem<HumanSystem<true, true>>);

// Calls f.template operator()<Sys, kBody>() with the system type a scenario of this kind
// (RobotKindOf) runs as: the one dispatch of both entry points.
template <class F>
void WithHumanSystem(int kind, F&& f) {
  switch (kind) {
    case kRobotBody:
      return f.template operator()<HumanSystem<true, true>, true>();
    case kRobotDetect:
      return f.template operator()<HumanSystem<true, false>, false>();
    default:
      return f.template operator()<HumanSystem<false, false>, false>();
  }
}

}  // namespace

HumanConstants DeriveHuman(const HumanParams& p, ContactLaw law) {
  HumanConstants k;
  k.law = law;
  k.Rx = -p.l1 * std::cos(p.phi0);
  k.Ry = -p.l1 * std::sin(p.phi0);
  k.J_const = 0.25 * (p.m1 * p.r1 * p.r1 + p.m2 * p.r2 * p.r2) + p.m1 * p.l1 * p.l1 / 3 +
              p.m2 * p.l2 * p.l2 / 12 + p.m2 * (p.l1 * p.l1 + 0.25 * p.l2 * p.l2);
  k.J_elbow = 0.25 * p.m2 * p.r2 * p.r2 + p.m2 * p.l2 * p.l2 / 3;
  k.inv_J_elbow = 1.0 / k.J_elbow;
  k.J_coupling = p.m2 * p.l1 * p.l2;
  k.cos_phi0 = std::cos(p.phi0);
  k.sin_phi0 = std::sin(p.phi0);
  return k;
}

void SimulateHuman(const HumanParams& p, const HumanConstants& k, const Scenario& sc,
                   const SimOptions& opt, SimResult& res) {
  WithHumanSystem(RobotKindOf(sc),
                  [&]<class Sys, bool kBody>() { RunArm<Sys, kBody>(p, k, sc, opt, res); });
}

void SimulateHumanBatch(const HumanParams& p, const HumanConstants& k,
                        std::span<const Scenario* const> sc, const SimOptions& opt,
                        std::span<SimResult* const> res) {
  ForStretchesOfRobotKind(sc, [&](int kind, std::size_t a, std::size_t n) {
    WithHumanSystem(kind, [&]<class Sys, bool kBody>() {
      RunArmBatch<Sys, kBody>(p, k, sc.subspan(a, n), opt, res.subspan(a, n));
    });
  });
}

std::unique_ptr<SessionEngine> MakeHumanEngine(const HumanParams& p, ContactLaw law,
                                               Contact contact, const SimOptions& opt,
                                               bool detect) {
  if (detect)
    return MakeSessionEngine(HumanSystem<true>(p, DeriveHuman(p, law), contact, MotionTrack{}),
                             opt);
  return MakeSessionEngine(HumanSystem<false>(p, DeriveHuman(p, law), contact, MotionTrack{}), opt);
}

}  // namespace hrimpact::detail

// The benchmark probes (hrimpact/core/probes.hpp) on the system types above.
namespace hrimpact {
using namespace detail;

double HumanRhsProbe(const HumanParams& p, const Scenario& sc, long n) {
  HumanSystem<false> sys(p, DeriveHuman(p), sc.contact, MotionTrack(sc.robot));
  sys.m.joint = {1, 1};  // both joints slipping: the full right-hand side
  HumanSystem<false>::State q{0.01, 0.2, 0.02, 0.5}, dq{};
  double t = 0.01, acc = 0;
  for (long i = 0; i < n; ++i) {
    sys(q, dq, t);
    // Chain the next state on this derivative, as the stages of a step do.
    for (std::size_t j = 0; j < q.size(); ++j) q[j] += 1e-9 * dq[j];
    t += 1e-9;
    acc += dq[1];
  }
  return acc + q[0];
}

double HumanStepperProbe(const HumanParams& p, const Scenario& sc, int steps, double rtol,
                         Method method, long& rhs_evals) {
  HumanSystem<false> sys(p, DeriveHuman(p), sc.contact, MotionTrack(sc.robot));
  sys.m.joint = {1, 1};
  const double chk = WithStepper(method, [&]<template <std::size_t> class St>() {
    return BareSteps<St>(sys, {0.01, 0.2, 0.02, 0.5}, 0.01, steps, rtol);
  });
  rhs_evals += sys.rhs_evals;
  return chk;
}

}  // namespace hrimpact
