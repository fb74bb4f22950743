// PMLA model (passive mechanical lower arm, 1 DOF elbow, Stribeck stick-slip), docs/model.md §3;
// the robot prescribed (§1, §9) or a body of finite mass (§11), the tissue law of §2/§12.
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

/// The PMLA's reset maps, one per witness row (Apply() selects by it).
enum class PmlaReset : std::uint8_t { kMotionBreak, kElbow, kContact, kDetect, kRobotSpeed };
inline constexpr std::array<WitnessSpec<PmlaReset>, 5> kPmlaWitnesses{{
    MotionBreakWitness(PmlaReset::kMotionBreak),
    {"elbow_stick_slip", Crossing::kPositiveThenNonPositive, PmlaReset::kElbow},
    {"contact", Crossing::kPositiveThenNonPositive, PmlaReset::kContact},
    DetectionWitness(PmlaReset::kDetect),
    RobotSpeedWitness(PmlaReset::kRobotSpeed),
}};

/// The PMLA in one hybrid mode. State: φ, ω [, s, s' of a robot with finite mass]
/// [, ∫rFω, ∫bω², ∫Nω [, ∫F s', ∫F_c s'] when tracking energy].
/// kDetect: the motion may detect the collision (reactive), so the detection witness is
/// armed; without it a decel or profile run evaluates and scans one witness less.
/// kBody: the robot has a finite mass (docs/model.md §11); its speed witness is armed.
template <bool kEnergy, bool kDetect, bool kBody = false>
struct PmlaSystem {
  using Body = RobotBodyLayout<2, kBody, kEnergy ? 3 : 0>;
  using State = std::array<double, Body::kSize>;
  using Reset = PmlaReset;
  static constexpr auto kWitnesses = WitnessPrefix < kBody ? 5 : kDetect ? 4 : 3 > (kPmlaWitnesses);
  static constexpr auto kMonitors = kArmMonitors;
  using Modes = ArmModes;
  static constexpr std::size_t kE = Body::kExtra;  // the arm's energy terms
  static constexpr int W(Reset r) { return WitnessIndex(kWitnesses, r); }

  // Copies of the model's parameters and constants: next to the stepper on the stack
  // (see performance.md).
  const PmlaParams p;
  const PmlaConstants pre;
  const TissueLaw law;
  ArmModes m;  // the robot's motion track, the elbow (joint[0]) and the contact
  mutable long rhs_evals = 0;
  mutable double s_end = 0;  // kBody: the robot's s at t_end (Finish)

  PmlaSystem(const PmlaParams& params, const PmlaConstants& constants, Contact contact,
             const MotionTrack& track)
      : p(params), pre(constants), law(constants.law, contact, params.Kr, params.br, params.hc) {
    m.track = track;
  }

  // Kinematics at a point: robot motion, sin/cos of φ (one evaluation), compression,
  // its rate and the force.
  struct Kin {
    double s, sd, sdd, sn, c, x, xd, f;
  };
  Kin KinAt(double t, const State& x) const {
    Kin k;
    Body::Robot(m.track, t, x, k.s, k.sd, k.sdd);
    SinCos(x[0], k.sn, k.c);
    k.x = k.s - p.r * k.sn;
    k.xd = k.sd - p.r * k.c * x[1];
    k.f = law.Force(k.x, k.xd, m.pushing);
    if constexpr (kBody) k.sdd = Body::Acceleration(m.track, k.f);
    return k;
  }
  double ForceAt(double t, const State& x) const { return KinAt(t, x).f; }
  // Friction torque N in slip direction d (eq. 11-12), with |ω| = d ω:
  //   N = PL (d Kcoul (1 + Kstat exp(-Kstri d ω)) + Kvisc ω),
  // expanded with the mode's constants (SetElbow: the model's, times d) so that after
  // the exp only a multiply-add remains on the RHS's critical path.
  double fr_coul = 0, fr_stat = 0, fr_rate = 0, fr_visc = 0;
  void SetElbow(int d) {
    m.joint[0] = d;
    fr_coul = pre.fr_coul * d;
    fr_stat = pre.fr_stat * d;
    fr_rate = pre.fr_rate * d;
    fr_visc = pre.fr_visc;
  }
  double Friction(double omega) const {
    return fr_stat * std::exp(fr_rate * omega) + (fr_coul + fr_visc * omega);
  }
  void EnergyRates(double f, double omega, double friction_power, State& dxdt) const {
    dxdt[kE] = p.r * f * omega;
    dxdt[kE + 1] = p.b * omega * omega;
    dxdt[kE + 2] = friction_power;
  }

  // Inlined into the stepper's stages and flattened (as the other per-point functions
  // below), whatever the inliner's budget says: a call per stage, with the state spilled
  // around it, cost 15-20 % of a simulation once the motion made the RHS larger.
  [[gnu::flatten]] void operator()(const State& x, State& dxdt, double t) const {
    ++rhs_evals;
    const double omega = x[1];
    if (m.joint[0] == 0) {
      // Stuck: φ and ω are frozen (the force only moves the robot and the energy terms).
      dxdt[0] = 0.0;
      dxdt[1] = 0.0;
      if constexpr (kEnergy || kBody) {
        const double f = ForceAt(t, x);
        if constexpr (kEnergy) EnergyRates(f, omega, 0.0, dxdt);
        Body::Rates(m.track, x, f, dxdt);
      }
      return;
    }
    const double f = ForceAt(t, x);
    const double n_fr = Friction(omega);
    dxdt[0] = omega;
    dxdt[1] = (p.r * f - p.b * omega - n_fr) * pre.inv_J;
    if constexpr (kEnergy) EnergyRates(f, omega, n_fr * omega, dxdt);
    Body::Rates(m.track, x, f, dxdt);
  }

  void WitnessesOf(double t, const State& x, const Kin& k,
                   std::array<double, kWitnesses.size()>& g) const {
    const int elbow = m.joint[0];
    g[W(Reset::kMotionBreak)] = m.track.BreakWitness(t);
    g[W(Reset::kElbow)] = elbow == 0 ? pre.Ns - std::abs(p.r * k.f) : elbow * x[1];
    g[W(Reset::kContact)] = law.Witness(k.x, k.xd, m.pushing);
    if constexpr (kDetect || kBody) g[W(Reset::kDetect)] = m.track.DetectWitness(k.f);
    if constexpr (kBody) g[W(Reset::kRobotSpeed)] = m.track.SpeedWitness(k.sd);
  }
  ArmMonitors ObserveOf(const State& x, const State& dxdt, const Kin& k) const {
    const double phi = x[0], omega = x[1], wd = dxdt[1];
    const double vel = p.r * k.c * omega;
    const double dvel = -p.r * k.sn * omega * omega + p.r * k.c * wd;
    const double dforce = law.ForceRate(k.x, k.xd, k.sdd - dvel, m.pushing);
    return {{{k.f, dforce}, {p.r * k.sn, vel}, {vel, dvel}, {std::abs(phi), 0.0}, {k.sd, 0.0}}};
  }

  using Witness = std::array<double, kWitnesses.size()>;
  [[gnu::flatten]] void Witnesses(double t, const State& x, Witness& g) const {
    WitnessesOf(t, x, KinAt(t, x), g);
  }
  [[gnu::flatten]] void Probe(double t, const State& x, const State& dxdt, Witness& g,
                              ArmMonitors& o) const {
    const Kin k = KinAt(t, x);
    WitnessesOf(t, x, k, g);
    o = ObserveOf(x, dxdt, k);
  }

  template <class Sink>
  int Apply(Reset ev, double t, State& x, Sink& events) {
    if (const std::optional<int> n = ApplyArmReset(ev, m, t, events)) return *n;
    if (ev == Reset::kRobotSpeed) return Body::SpeedZero(m.track, t, x, events);
    ElbowReset(t, x, events);  // kElbow: the model's one joint
    return 1;
  }
  // The elbow's stick/slip witness crossed: break away, stick or reverse.
  template <class Sink>
  void ElbowReset(double t, State& x, Sink& events) {
    if (m.joint[0] == 0) {
      const double f = ForceAt(t, x);
      SetElbow((p.r * f >= 0) ? 1 : -1);
      events.push_back({t, Event::Kind::kStickToSlip, 0});
      return;
    }
    x[1] = 0.0;
    const double rf = p.r * ForceAt(t, x);
    if (std::abs(rf) <= pre.Ns) {
      SetElbow(0);
      events.push_back({t, Event::Kind::kSlipToStick, 0});
    } else {
      SetElbow(rf > 0 ? 1 : -1);
      events.push_back({t, Event::Kind::kReversal, 0});
    }
  }

  // The start of a free robot: s = 0, s' = v (docs/model.md §11).
  void InitialState(State& x) const { Body::Initial(m.track, x); }
  // At rest at t: the elbow stuck; a unilateral contact pushes unless the robot is away
  // (x < 0) or pulling; the elbow slips from the start when r br v_init >= Ns already.
  void StartModes(double t, const State& x) {
    SetElbow(0);
    const Kin k = KinAt(t, x);
    m.pushing = law.StartsPushing(k.x, k.xd);
    if (BreaksAway(t, x)) SetElbow(p.r * ForceAt(t, x) > 0 ? 1 : -1);
  }
  // Stuck with the torque already at the static limit (e.g. contact regained at speed).
  bool BreaksAway(double t, const State& x) const {
    const double rf = p.r * ForceAt(t, x);
    return m.joint[0] == 0 && std::abs(rf) >= pre.Ns && rf != 0;
  }
  template <class Sink>
  int InitModes(double t, State& x, Sink& events) {
    int n = SettleMotion(m.track, t, events, [&] { return ForceAt(t, x); });
    n += Body::Settle(m.track, t, x, events);
    // A stuck elbow whose torque already reaches the static limit breaks away now: a
    // switch like the witness's (after the start, which StartModes settled).
    if (BreaksAway(t, x)) {
      ElbowReset(t, x, events);
      ++n;
    }
    return n;
  }
  void SetModes(const ArmModes& modes) {
    m = modes;
    SetElbow(modes.joint[0]);
  }

  ArmMonitors Observe(double t, const State& x, const State& dxdt) const {
    return ObserveOf(x, dxdt, KinAt(t, x));
  }

  Sample MakeSample(double t, const State& x) const {
    const Kin k = KinAt(t, x);
    return Sample{t,          k.s, k.f, k.x, x[0], x[1], 0.0, 0.0, p.r * k.sn, p.r * k.c * x[1],
                  m.joint[0], 0,   k.sd};
  }

  bool Stationary() const { return m.track.at_rest() && m.joint[0] == 0; }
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
  bool Frozen() const { return !kBody && m.joint[0] == 0; }
  void FillTick(double t, const State& x,
                const std::array<ExtremumTracker, kMonitors.size()>& tick_max,
                TickResult& r) const {
    FillArmTick(MakeSample(t, x), tick_max, r);
  }

  void Finish(double t, const State& x, const MonitorSummary<kMonitors.size()>& sum,
              Metrics& out) const {
    ArmMetrics(sum, out);
    MotionMetrics(m.track, t, out);
    if constexpr (kEnergy) {
      out.work_robot = x[kE];
      out.dissipated_damper = x[kE + 1];
      out.dissipated_friction = x[kE + 2];
      out.kinetic = 0.5 * p.J * x[1] * x[1];
    }
    Body::Finish(m.track, x, out);
    if constexpr (kBody) s_end = x[Body::kS];
  }
};

static_assert(HybridSystem<PmlaSystem<false, false>> && HybridSystem<PmlaSystem<true, true>> &&
              HybridSystem<PmlaSystem<true, true, true>>);

// Calls f.template operator()<Sys, kBody>() with the system type a scenario of this kind
// (RobotKindOf) runs as, with or without the energy terms: the one dispatch of both entry
// points.
template <class F>
void WithPmlaSystem(int kind, bool energy, F&& f) {
  switch (kind) {
    case kRobotBody:
      return energy ? f.template operator()<PmlaSystem<true, true, true>, true>()
                    : f.template operator()<PmlaSystem<false, true, true>, true>();
    case kRobotDetect:
      return energy ? f.template operator()<PmlaSystem<true, true, false>, false>()
                    : f.template operator()<PmlaSystem<false, true, false>, false>();
    default:
      return energy ? f.template operator()<PmlaSystem<true, false, false>, false>()
                    : f.template operator()<PmlaSystem<false, false, false>, false>();
  }
}
}  // namespace

PmlaConstants DerivePmla(const PmlaParams& p, ContactLaw law) {
  return {.inv_J = 1.0 / p.J,
          .Ns = p.PL * p.Kcoul * (1 + p.Kstat),
          .fr_coul = p.PL * p.Kcoul,
          .fr_stat = p.PL * p.Kcoul * p.Kstat,
          .fr_rate = -p.Kstri,
          .fr_visc = p.PL * p.Kvisc,
          .law = law};
}

void SimulatePmla(const PmlaParams& p, const PmlaConstants& k, const Scenario& sc,
                  const SimOptions& opt, SimResult& res) {
  WithPmlaSystem(RobotKindOf(sc), opt.track_energy,
                 [&]<class Sys, bool kBody>() { RunArm<Sys, kBody>(p, k, sc, opt, res); });
}

void SimulatePmlaBatch(const PmlaParams& p, const PmlaConstants& k,
                       std::span<const Scenario* const> sc, const SimOptions& opt,
                       std::span<SimResult* const> res) {
  ForStretchesOfRobotKind(sc, [&](int kind, std::size_t a, std::size_t n) {
    WithPmlaSystem(kind, opt.track_energy, [&]<class Sys, bool kBody>() {
      RunArmBatch<Sys, kBody>(p, k, sc.subspan(a, n), opt, res.subspan(a, n));
    });
  });
}

std::unique_ptr<SessionEngine> MakePmlaEngine(const PmlaParams& p, ContactLaw law, Contact contact,
                                              const SimOptions& opt, bool detect) {
  if (detect)
    return MakeSessionEngine(PmlaSystem<false, true>(p, DerivePmla(p, law), contact, MotionTrack{}),
                             opt);
  return MakeSessionEngine(PmlaSystem<false, false>(p, DerivePmla(p, law), contact, MotionTrack{}),
                           opt);
}

}  // namespace hrimpact::detail

// The benchmark probes (hrimpact/core/probes.hpp) on the system types above.
namespace hrimpact {
using namespace detail;

double PmlaRhsProbe(const PmlaParams& p, const Scenario& sc, long n) {
  PmlaSystem<false, false> sys(p, DerivePmla(p), sc.contact, MotionTrack(sc.robot));
  sys.SetElbow(1);  // slipping: the full right-hand side (contact, Stribeck friction)
  PmlaSystem<false, false>::State x{0.01, 0.3}, dx{};
  double t = 0.01, acc = 0;
  for (long i = 0; i < n; ++i) {
    sys(x, dx, t);
    // Chain the next state on this derivative, as the stages of a step do.
    x[0] += 1e-9 * dx[0];
    x[1] += 1e-9 * dx[1];
    t += 1e-9;
    acc += dx[1];
  }
  return acc + x[0];
}

double PmlaStepperProbe(const PmlaParams& p, const Scenario& sc, int steps, double rtol,
                        Method method, long& rhs_evals) {
  // Without friction (PL = 0; the exp is still evaluated, so the RHS costs the same):
  // a slipping elbow whose friction never reverses stays smooth, where the real model
  // would stick (past ω = 0 the slip mode's Stribeck term grows without bound).
  PmlaParams q = p;
  q.PL = 0;
  PmlaSystem<false, false> sys(q, DerivePmla(q), sc.contact, MotionTrack(sc.robot));
  sys.SetElbow(1);
  const double chk = WithStepper(method, [&]<template <std::size_t> class St>() {
    return BareSteps<St>(sys, {0.01, 0.3}, 0.01, steps, rtol);
  });
  rhs_evals += sys.rhs_evals;
  return chk;
}

}  // namespace hrimpact
