// The model behind one FMU instance. Driven: a RealtimeSession ticked at each
// communication point. Built-in motions (decel, reactive): simulated from contact to each
// communication point with the batch engine, so that the results do not depend on the
// communication step (the session restarts the integrator at every tick).
#include "fmu/fmu_engine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <type_traits>
#include <vector>

#include "hrimpact/core/error.hpp"
#include "hrimpact/core/realtime.hpp"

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
  return rc;
}

// What the FMU state holds of the engine: the session and the outputs it last gave.
struct Saved {
  SessionState session;
  double t;  // built-in motions: the time reached
  Outputs out;
};
static_assert(std::is_trivially_copyable_v<Saved>);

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
                           Outputs& out) {
  Scenario sc{.robot = c.Robot(), .contact = c.contact, .t_end = std::max(t, 1e-12)};
  SimOptions opt;
  opt.rtol = c.rtol;
  const double times[] = {t};
  const SimResult& res = SimulateAt(c.params, sc, opt, ws, times, samples);
  if (res.status != SimStatus::kOk)
    return fmt::format("{}: {}", SimStatusName(res.status), res.message);
  const Sample& q = samples.front();
  out = Outputs{q.force,
                std::min(c.force_max, std::max(0.0, c.haptic_scale * q.force)),
                q.x,
                q.disp,
                q.vel,
                q.phi1,
                q.omega1,
                q.phi2,
                q.omega2,
                t > 0 ? res.metrics.peak_force : q.force,
                t > 0 ? res.metrics.max_disp : 0.0,
                q.s,
                q.mode1,
                q.mode2};
  return {};
}
}  // namespace

Engine::Engine(const FmuConfig& config) : impl_(std::make_unique<Impl>(config)) {
  // A built-in motion starts at contact (its outputs at t = 0 are those of the contact
  // speed); a driven one starts at rest, before its first sample.
  if (!impl_->driven) {
    const std::string e = Advance(0, 0, 0);
    if (!e.empty()) throw InputError(e);
  }
}

Engine::~Engine() = default;

std::string Engine::Advance(double t, double s, double v) {
  if (!impl_->driven) {
    std::string e = AdvanceBuiltIn(impl_->config, t, impl_->ws, impl_->samples, out_);
    if (!e.empty())
      failed_ = true;
    else
      impl_->t = t;
    return e;
  }
  RealtimeSession& session = impl_->session;
  const TickResult r = impl_->driven ? session.Step(t, s, v) : session.AdvanceTo(t);
  switch (r.status) {
    case TickStatus::kOk:
    case TickStatus::kFirst:
      break;
    case TickStatus::kFailed:
      failed_ = true;
      return fmt::format("numerical failure at t = {} s ({})", r.t, SimStatusName(r.sim_status));
    case TickStatus::kOverBudget:
      failed_ = true;
      return fmt::format("step budget of {} integration steps exhausted at t = {} s",
                         session.config().max_steps_per_tick, r.t);
    case TickStatus::kBadStart:
      return fmt::format(
          "refused (bad_start): with bilateral contact the first sample "
          "must be at s = 0 (got s = {} m)",
          s);
    default:  // late, non_finite, wrong_mode: the session's state is unchanged
      return fmt::format("refused ({})", TickStatusName(r.status));
  }
  impl_->last = r;
  const Metrics& m = session.metrics();
  out_ = Outputs{r.force, r.render_force, r.x,          r.disp,     r.vel, r.phi1,  r.omega1,
                 r.phi2,  r.omega2,       m.peak_force, m.max_disp, r.s,   r.mode1, r.mode2};
  return {};
}

std::span<const Event> Engine::last_events() const {
  return {impl_->last.events.data(), impl_->last.n_events};
}

std::size_t Engine::StateSize() { return sizeof(Saved); }

void Engine::SaveState(unsigned char* out) const {
  const Saved s{impl_->session.GetState(), impl_->t, out_};
  std::memcpy(out, &s, sizeof s);
}

std::string Engine::RestoreState(const unsigned char* in) {
  Saved s;
  std::memcpy(&s, in, sizeof s);
  if (!impl_->session.SetState(s.session))
    return "the saved state belongs to a differently configured FMU";
  impl_->t = s.t;
  out_ = s.out;
  impl_->last = TickResult{};
  failed_ = false;
  return {};
}

}  // namespace hrimpact::fmu
