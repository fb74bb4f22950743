// PMLA model (passive mechanical lower arm, 1 DOF elbow, Stribeck stick-slip), MODEL.md §3.
#include <cmath>

#include "hybrid.hpp"
#include "models.hpp"

namespace hrimpact::detail {
namespace {

/// The PMLA in one hybrid mode. State: φ, ω [, ∫rFω, ∫bω², ∫Nω when tracking energy].
template <std::size_t N>
struct PmlaSystem {
  using State = std::array<double, N>;
  static constexpr int kNumWitness = 3;  // robot stop, elbow stick/slip, contact
  static constexpr bool kEnergy = N == 5;

  const PmlaParams& p;
  RobotMotion robot;
  bool unilateral;
  double v0, t_imp, Ns;
  // Modes.
  bool stopped = false;  // robot at rest at depth h
  int elbow = 0;         // 0 stick, ±1 slip direction
  bool pushing = true;   // unilateral contact: in contact with positive force
  mutable long rhs_evals = 0;

  PmlaSystem(const PmlaParams& params, const Scenario& sc)
      : p(params),
        robot(sc.robot),
        unilateral(sc.contact == hrimpact::Contact::kUnilateral),
        v0(sc.robot.ContactSpeed()),
        t_imp(sc.robot.StopTime()),
        Ns(params.PL * params.Kcoul * (1 + params.Kstat)) {}

  // Robot position/speed/acceleration in the current phase (smooth within the phase).
  void Robot(double t, double& s, double& sd, double& sdd) const {
    if (stopped) {
      s = robot.depth; sd = 0; sdd = 0;
    } else {
      s = v0 * t - 0.5 * robot.decel * t * t; sd = v0 - robot.decel * t; sdd = -robot.decel;
    }
  }
  // Compression, its rate, and the raw spring-damper force.
  struct ContactState { double x, xd, f_raw, f; };
  ContactState ContactAt(double t, double phi, double omega) const {
    double s, sd, sdd;
    Robot(t, s, sd, sdd);
    const double c = std::cos(phi);
    ContactState k;
    k.x = s - p.r * std::sin(phi);
    k.xd = sd - p.r * c * omega;
    k.f_raw = p.Kr * k.x + p.br * k.xd;
    k.f = (!unilateral || pushing) ? k.f_raw : 0.0;
    return k;
  }
  // Friction torque N in slip direction d (eq. 11-12), with |ω| = d ω.
  double Friction(double omega) const {
    const double d = elbow;
    return p.PL * (d * p.Kcoul * (1 + p.Kstat * std::exp(-p.Kstri * d * omega)) + p.Kvisc * omega);
  }

  void operator()(const State& x, State& dxdt, double t) const {
    ++rhs_evals;
    const double phi = x[0], omega = x[1];
    const double f = ContactAt(t, phi, omega).f;
    double n_fr = 0, wd = 0;
    if (elbow != 0) {
      n_fr = Friction(omega);
      wd = (p.r * f - p.b * omega - n_fr) / p.J;
    }
    dxdt[0] = elbow != 0 ? omega : 0.0;
    dxdt[1] = wd;
    if constexpr (kEnergy) {
      dxdt[2] = p.r * f * omega;
      dxdt[3] = p.b * omega * omega;
      dxdt[4] = n_fr * omega;
    }
  }

  void Witnesses(double t, const State& x, std::array<double, kNumWitness>& g) const {
    const ContactState k = ContactAt(t, x[0], x[1]);
    g[0] = stopped ? 1.0 : t_imp - t;
    g[1] = elbow == 0 ? Ns - std::abs(p.r * k.f) : elbow * x[1];
    if (!unilateral) g[2] = 1.0;
    else g[2] = pushing ? k.f_raw : -std::min(k.x, k.f_raw);
  }

  void Apply(int k, double t, State& x, SimResult& res) {
    if (k == 0) {
      stopped = true;
      res.events.push_back({t, Event::Kind::kRobotStop, -1});
    } else if (k == 1) {
      if (elbow == 0) {
        const double f = ContactAt(t, x[0], x[1]).f;
        elbow = (p.r * f >= 0) ? 1 : -1;
        res.events.push_back({t, Event::Kind::kStickToSlip, 0});
      } else {
        x[1] = 0.0;
        const double rf = p.r * ContactAt(t, x[0], 0.0).f;
        if (std::abs(rf) <= Ns) {
          elbow = 0;
          res.events.push_back({t, Event::Kind::kSlipToStick, 0});
        } else {
          elbow = rf > 0 ? 1 : -1;
          res.events.push_back({t, Event::Kind::kReversal, 0});
        }
      }
    } else {
      pushing = !pushing;
      res.events.push_back(
          {t, pushing ? Event::Kind::kContactRegained : Event::Kind::kContactLost, -1});
    }
  }

  void InitModes(double t, State& x) {
    if (t == 0 && !stopped) {
      pushing = true;
      elbow = 0;
    }
    // Stuck but the torque already exceeds the static limit: break away now
    // (at t = 0: r br v_init >= Ns).
    if (elbow == 0) {
      const double rf = p.r * ContactAt(t, x[0], x[1]).f;
      if (std::abs(rf) >= Ns && rf != 0) elbow = rf > 0 ? 1 : -1;
    }
    (void)x;
  }

  Observables Observe(double t, const State& x, const State& dxdt) const {
    double s, sd, sdd;
    Robot(t, s, sd, sdd);
    const double phi = x[0], omega = x[1], wd = dxdt[1];
    const double c = std::cos(phi), sn = std::sin(phi);
    const ContactState k = ContactAt(t, phi, omega);
    Observables o;
    o.disp = p.r * sn;
    o.vel = p.r * c * omega;
    o.ddisp = o.vel;
    o.dvel = -p.r * sn * omega * omega + p.r * c * wd;
    o.force = k.f;
    const double xdd = sdd - o.dvel;
    o.dforce = (!unilateral || pushing) ? p.Kr * k.xd + p.br * xdd : 0.0;
    o.rotation = std::abs(phi);
    return o;
  }

  Sample MakeSample(double t, const State& x) const {
    double s, sd, sdd;
    Robot(t, s, sd, sdd);
    const ContactState k = ContactAt(t, x[0], x[1]);
    return Sample{t, s, k.f, k.x, x[0], x[1], 0.0, 0.0,
                  p.r * std::sin(x[0]), p.r * std::cos(x[0]) * x[1], elbow, 0};
  }

  bool Stationary() const { return stopped && elbow == 0; }

  void Finish(double, const State& x, Metrics& m) const {
    if constexpr (kEnergy) {
      m.work_robot = x[2];
      m.dissipated_damper = x[3];
      m.dissipated_friction = x[4];
      m.kinetic = 0.5 * p.J * x[1] * x[1];
    }
  }
};

}  // namespace

void SimulatePmla(const PmlaParams& p, const Scenario& sc, const SimOptions& opt,
                  SimResult& res) {
  if (opt.track_energy) {
    PmlaSystem<5> sys(p, sc);
    RunHybrid(sys, sc, opt, res);
  } else {
    PmlaSystem<2> sys(p, sc);
    RunHybrid(sys, sc, opt, res);
  }
}

}  // namespace hrimpact::detail
