// The model behind one FMU instance. Driven: a RealtimeSession ticked at each
// communication point. Built-in motions (decel, reactive): simulated from contact to each
// communication point with the batch engine, so that the results do not depend on the
// communication step (the session restarts the integrator at every tick).
#include "fmu/fmu_engine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "fmu/fmu_state.hpp"
#include "hrimpact/core/realtime.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact::fmu {
namespace {

RealtimeConfig SessionConfig(const FmuConfig& c) {
  RealtimeConfig rc;
  rc.params = c.params;
  rc.contact = c.contact;
  rc.options.rtol = c.rtol;
  rc.haptic_scale = c.haptic_scale;
  rc.force_max = c.force_max;
  // A co-simulation step is not a real-time tick: the whole simulation's step budget
  // may go into one communication step (a master may take a single 0.5 s step).
  rc.max_steps_per_tick = SimOptions{}.max_steps;
  rc.motion = c.Robot();
  // A built-in motion runs on the batch engine (AdvanceBuiltIn), which takes a robot with
  // finite mass; the session, which does not, is then unused: it gets the motion without.
  rc.motion.robot_mass = std::numeric_limits<double>::infinity();
  rc.motion.drive_force = 0;
  return rc;
}

// The checks a driven FMU can make without its robot's plan: those of the arm.
constexpr std::uint32_t kDrivenChecks = kRunForceRising | kRunBadGeometry | kRunRotationOutside;
// Every flag a run check may report (the bits of RunFlag).
constexpr std::uint32_t kKnownChecks = kRunInvalidMask | kRunDomainMask;

// The reason CheckRun gave for `bit`: within `invalid` and within `domain` its reasons
// follow their flags' bit order, one each (src/safety/run_checks.cpp); should the lists
// not match the flags, every reason of the list is given.
std::string ReasonOf(const RunChecks& c, std::uint32_t bit) {
  const bool domain = (bit & kRunDomainMask) != 0;
  const std::vector<std::string>& list = domain ? c.domain : c.invalid;
  const std::uint32_t set = c.flags & (domain ? kRunDomainMask : kRunInvalidMask);
  const std::string prefix = domain ? "outside the validated domain: " : "no verdict: ";
  if (static_cast<std::size_t>(std::popcount(set)) == list.size())
    return prefix + list[std::popcount(set & (bit - 1))];
  std::string all;
  for (const std::string& r : list) all += (all.empty() ? "" : "; ") + r;
  return prefix + all;
}

// `c` with only the checks of `mask`.
RunChecks Only(const RunChecks& c, std::uint32_t mask) {
  RunChecks out;
  out.flags = c.flags & mask;
  for (std::uint32_t f = out.flags; f != 0; f &= f - 1) {
    const std::uint32_t bit = f & -f;
    const std::string_view prefix =
        (bit & kRunDomainMask) ? "outside the validated domain: " : "no verdict: ";
    ((bit & kRunDomainMask) ? out.domain : out.invalid)
        .push_back(ReasonOf(c, bit).substr(prefix.size()));
  }
  return out;
}

FmuRunStatus StatusOf(const RunChecks& c) {
  if (!c.geometry_valid()) return FmuRunStatus::kInvalidGeometry;
  if (!c.valid()) return FmuRunStatus::kTruncated;
  if (!c.in_domain()) return FmuRunStatus::kOutsideDomain;
  return FmuRunStatus::kOk;
}

double TimeOr(const std::optional<double>& t) { return t ? *t : -1.0; }

}  // namespace

struct Engine::Impl {
  explicit Impl(const FmuConfig& c)
      : config(c), driven(c.motion == FmuMotion::kDriven), session(SessionConfig(c)) {}
  FmuConfig config;
  bool driven;
  RealtimeSession session;
  TickResult last{};
  // Built-in motions: the session restarts the integrator at every tick, which moves
  // the results with the communication step (about 1e-6 relative); re-simulating from
  // contact to each communication point with the batch engine does not.
  SimData ws;
  std::vector<Sample> samples;
  double t = 0;
};

namespace {
std::string AdvanceBuiltIn(const FmuConfig& c, double t, SimData& ws, std::vector<Sample>& samples,
                           Outputs& out, Metrics& metrics) {
  Scenario sc{.robot = c.Robot(), .contact = c.contact, .t_end = std::max(t, 1e-12)};
  SimOptions opt;
  opt.rtol = c.rtol;
  const double times[] = {t};
  const SimResult& res = SimulateAt(c.params, sc, opt, ws, times, samples);
  if (res.status != SimStatus::kOk)
    return fmt::format("{}: {}", SimStatusName(res.status), res.message);
  const Sample& q = samples.front();
  const Metrics& m = res.metrics;
  out = Outputs{q.force,
                std::min(c.force_max, std::max(0.0, c.haptic_scale * q.force)),
                q.x,
                q.disp,
                q.vel,
                q.phi1,
                q.omega1,
                q.phi2,
                q.omega2,
                t > 0 ? m.peak_force : q.force,
                t > 0 ? m.max_disp : 0.0,
                q.s,
                q.sdot,
                TimeOr(m.t_detect),
                TimeOr(m.t_stop),
                q.mode1,
                q.mode2,
                FmuRunStatus::kOk};
  metrics = m;
  return {};
}

// A driven session's outputs after tick `r`. Its extremes start at -inf before the first
// integrated tick: the outputs are then those at the start.
Outputs DrivenOutputs(const TickResult& r, const Metrics& m) {
  const auto or_start = [](double extreme, double start) {
    return std::isfinite(extreme) ? std::max(extreme, start) : start;
  };
  return Outputs{r.force,
                 r.render_force,
                 r.x,
                 r.disp,
                 r.vel,
                 r.phi1,
                 r.omega1,
                 r.phi2,
                 r.omega2,
                 or_start(m.peak_force, r.force),
                 or_start(m.max_disp, r.disp),
                 r.s,
                 0,  // v: a driven FMU's speed is its input, not an output
                 -1,
                 -1,
                 r.mode1,
                 r.mode2,
                 FmuRunStatus::kOk};
}
}  // namespace

Engine::Engine(const FmuConfig& config) : impl_(std::make_unique<Impl>(config)) {
  // A built-in motion starts at contact (its outputs at t = 0 are those of the contact
  // speed); a driven one starts at rest, before its first sample.
  if (!impl_->driven) {
    const std::string e = Advance(0, 0, 0);
    if (!e.empty()) throw InputError(e);
  } else {
    Check(Metrics{}, 0);
  }
}

Engine::~Engine() = default;

void Engine::Check(const Metrics& m, double t_end) {
  const FmuConfig& c = impl_->config;
  const ModelKind kind = c.params.kind();
  // A driven FMU's robot is its importer's: the scenario's motion only fills the place
  // of the checks that are then left out.
  const Scenario sc{.robot = impl_->driven ? RobotMotion{} : c.Robot(),
                    .contact = c.contact,
                    .t_end = std::max(t_end, 1e-12)};
  const RunChecks all = CheckRun(kind, sc, m);
  checks_ = impl_->driven ? Only(all, kDrivenChecks) : all;
  sticky_ = kRunBadGeometry | kRunRotationOutside | kRunSpeedOutside | kRunDecelOutside;
  // A decel robot's depth is its parameter; another's is the depth reached so far,
  // which can still grow into the validated range, not out of it.
  if (c.motion == FmuMotion::kDecel || m.stop_depth > DomainOf(kind).depth_max)
    sticky_ |= kRunDepthOutside;
  out_.status = StatusOf(checks_);
}

std::vector<std::string> Engine::TakeWarnings(bool at_end) {
  std::vector<std::string> out;
  const std::uint32_t fresh = checks_.flags & ~warned_ & (at_end ? ~0u : sticky_);
  for (std::uint32_t f = fresh; f != 0; f &= f - 1) out.push_back(ReasonOf(checks_, f & -f));
  warned_ |= fresh;
  return out;
}

std::string Engine::Advance(double t, double s, double v) {
  if (!impl_->driven) {
    Metrics m;
    std::string e = AdvanceBuiltIn(impl_->config, t, impl_->ws, impl_->samples, out_, m);
    if (!e.empty()) {
      failed_ = true;
      out_.status = FmuRunStatus::kFailed;
      return e;
    }
    impl_->t = t;
    Check(m, t);
    return {};
  }
  RealtimeSession& session = impl_->session;
  // Each sample passes its variable's range; between two samples the robot may not move
  // faster than a robot can either (a jump of 1 m in 1 us would be simulated as a cubic
  // pushing 1e7 N into the arm).
  const double t0 = session.time();
  if (t > t0 && std::abs(s - out_.s) > kMaxSpeed * (t - t0) * (1 + 1e-9) + 1e-15)
    return fmt::format(
        "refused: s moves from {} m to {} m in {} s ({:.4g} m/s, more than {} m/s between two "
        "samples)",
        out_.s, s, t - t0, std::abs(s - out_.s) / (t - t0), kMaxSpeed);
  const TickResult r = session.Step(t, s, v);
  switch (r.status) {
    case TickStatus::kOk:
    case TickStatus::kFirst:
      break;
    case TickStatus::kFailed:
      failed_ = true;
      out_.status = FmuRunStatus::kFailed;
      return fmt::format("numerical failure at t = {} s ({})", r.t, SimStatusName(r.sim_status));
    case TickStatus::kOverBudget:
      failed_ = true;
      out_.status = FmuRunStatus::kFailed;
      return fmt::format("step budget of {} integration steps exhausted at t = {} s",
                         session.config().max_steps_per_tick, r.t);
    case TickStatus::kBadStart:
      return fmt::format(
          "refused (bad_start): with bilateral contact the first sample "
          "must be at s = 0 (got s = {} m)",
          s);
    default:  // late, out of range, wrong mode: the session's state is unchanged
      return fmt::format("refused ({}): {}", TickStatusName(r.status),
                         session.RefusalReason(r, t, s, v));
  }
  impl_->last = r;
  out_ = DrivenOutputs(r, session.metrics());
  Check(session.metrics(), t);
  return {};
}

std::span<const Event> Engine::last_events() const {
  return {impl_->last.events.data(), impl_->last.n_events};
}

double Engine::time() const { return impl_->driven ? impl_->session.time() : impl_->t; }

void Engine::Save(StateWriter& w) const {
  w.U32(warned_);
  if (!impl_->driven) {
    w.F64(impl_->t);
    return;
  }
  for (double x : {out_.force, out_.render_force, out_.x, out_.disp, out_.vel, out_.phi1,
                   out_.omega1, out_.phi2, out_.omega2, out_.peak_force, out_.max_disp, out_.s})
    w.F64(x);
  w.U8(SmallByte(out_.mode1, -1));
  w.U8(SmallByte(out_.mode2, -1));
  const SessionState st = impl_->session.GetState();
  w.U32(static_cast<std::uint32_t>(sizeof st));
  w.Raw(&st, sizeof st);
}

std::string Engine::Restore(StateReader& r) {
  warned_ = r.U32("warned");
  if (r.ok() && (warned_ & ~kKnownChecks) != 0)
    r.Fail(fmt::format("field warned: {:#x} has bits of no run check", warned_));
  failed_ = false;
  impl_->last = TickResult{};
  if (!impl_->driven) {
    const double t = r.Real("t", 0, kMaxEndTime);
    if (!r.ok()) return r.error();
    // The outputs and checks are simulated again (the same simulation as the step that
    // reached t, so bit for bit the same), not read.
    if (std::string e = Advance(t, 0, 0); !e.empty())
      return fmt::format("field t: {} s cannot be simulated ({})", t, e);
    return {};
  }
  Outputs o;
  for (auto [name, field] : {std::pair{"force", &o.force},
                             {"render_force", &o.render_force},
                             {"x", &o.x},
                             {"disp", &o.disp},
                             {"vel", &o.vel},
                             {"phi1", &o.phi1},
                             {"omega1", &o.omega1},
                             {"phi2", &o.phi2},
                             {"omega2", &o.omega2},
                             {"peak_force", &o.peak_force},
                             {"max_disp", &o.max_disp},
                             {"s", &o.s}})
    *field = r.Finite(name);
  o.mode1 = r.Small("mode1", -1, 1);
  o.mode2 = r.Small("mode2", -1, 1);
  const std::uint32_t size = r.U32("session size");
  if (r.ok() && size != sizeof(SessionState))
    r.Fail(fmt::format("field session size: {} bytes, a session state has {}", size,
                       sizeof(SessionState)));
  const auto bytes = r.Raw("session", sizeof(SessionState));
  if (!r.ok()) return r.error();
  SessionState st;
  std::memcpy(&st, bytes.data(), sizeof st);
  if (!impl_->session.SetState(st))
    return "field session: the saved session belongs to a differently configured FMU";
  const Metrics& m = impl_->session.metrics();
  const double t = impl_->session.time();
  if (!(std::isnan(t) || std::isfinite(t)) || !std::isfinite(m.max_rotation) ||
      !std::isfinite(m.final_force) || !std::isfinite(m.final_force_rate))
    return "field session: not finite";
  out_ = o;
  Check(m, std::isnan(t) ? 0.0 : t);
  return {};
}

}  // namespace hrimpact::fmu
