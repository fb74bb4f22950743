// RealtimeSession: the hybrid model driven tick by tick (docs/model.md §10).
#include "hrimpact/core/realtime.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>

#include "engine/session_engine.hpp"
#include "hrimpact/util/error.hpp"
#include "util/from_chars.hpp"
#include "util/message_text.hpp"
#include "util/name_table.hpp"

namespace hrimpact {

namespace {
constexpr auto kTickStatusNames = util::MakeNameTable<TickStatus::kOutOfRange>(
    "ok", "first", "late", "non_finite", "bad_start", "wrong_mode", "over_budget", "failed",
    "out_of_range");
constexpr auto kTickFieldNames = util::MakeNameTable<TickField::kV>("", "t", "s", "v");
}  // namespace

std::string_view TickStatusName(TickStatus s) { return kTickStatusNames.Name(s); }
std::string_view TickFieldName(TickField f) { return kTickFieldNames.Name(f); }

std::string ParseTickText(std::string_view text, TickText& out) {
  if (text.size() > kMaxTickTextBytes)
    return fmt::format("{} bytes, longer than the {} bytes of a tick", text.size(),
                       kMaxTickTextBytes);
  if (!text.empty() && text.back() == '\n') text.remove_suffix(1);
  if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\t') || c == 0x7f)
      return fmt::format("control byte 0x{:02X} at byte {}", c, i + 1);
  }
  double vals[3];
  int n = 0;
  for (std::size_t pos = 0; pos <= text.size();) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    std::string_view cell = text.substr(pos, comma - pos);
    while (!cell.empty() && (cell.front() == ' ' || cell.front() == '\t')) cell.remove_prefix(1);
    while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\t')) cell.remove_suffix(1);
    if (n == 3) return "more than 3 fields (expected t,s[,v])";
    const auto [p, ec] = detail::FromChars(cell.data(), cell.data() + cell.size(), vals[n]);
    if (cell.empty() || ec != std::errc() || p != cell.data() + cell.size())
      return fmt::format("field {} '{}' is not a number", n + 1, detail::ShownInMessage(cell));
    ++n;
    pos = comma + 1;
  }
  if (n < 2) return "expected t,s[,v]";
  out = TickText{vals[0], vals[1], n == 3 ? vals[2] : 0.0, n == 3};
  return {};
}

namespace {

enum class Drive : std::uint8_t { kNone, kDriven, kBuiltIn };

// The session's own state besides the engine's: how it is driven, the latest knot and
// the origin of the engine's clock (engine time = t - origin).
struct Header {
  Drive drive = Drive::kNone;
  double t = 0, s = 0, v = 0;  // the latest tick (t_k, s_k, v_k)
  double origin = 0;
};

// A driven session's engine counts time from its first tick and, once it has counted
// kRebaseAfter, from the latest tick again: the events are located to 1e-12 s, which a
// clock far from 0 cannot resolve (at 1 000 s its rounding is 1.1e-13 s, and contacts
// began to fail there).
constexpr double kRebaseAfter = 64.0;  // [s]

// FNV-1a over the bytes of the configuration's numbers: a snapshot's configuration tag.
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void Add(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  template <class T>
  void Add(const T& v) {
    Add(&v, sizeof v);
  }
};

// The configuration and the engine's snapshot size: a state saved by a build whose
// integrator state has another layout (a stepper with more fields) is refused, not misread.
std::uint64_t ConfigTag(const RealtimeConfig& c, std::size_t snapshot_bytes) {
  Fnv f;
  f.Add(snapshot_bytes);
  f.Add(c.params.kind());
  if (c.params.kind() == ModelKind::kPmla)
    f.Add(c.params.pmla());
  else
    f.Add(c.params.human());
  f.Add(c.contact);
  f.Add(c.params.contact_law());
  const SimOptions& o = c.options;
  for (double v : {o.rtol, o.atol_scale, o.max_step, o.event_tol, c.haptic_scale, c.force_max})
    f.Add(v);
  f.Add(o.max_switches);
  f.Add(c.max_steps_per_tick);
  const RobotMotion& m = c.motion;
  f.Add(m.kind);
  for (double v : {m.depth, m.decel, m.reactive.speed, m.reactive.detect_force, m.reactive.latency,
                   m.reactive.brake, m.reactive.retract_speed})
    f.Add(v);
  f.Add(m.reactive.after);
  if (m.profile)
    for (const auto* col : {&m.profile->t, &m.profile->s, &m.profile->v})
      f.Add(col->data(), col->size() * sizeof(double));
  return f.h;
}

std::string ValidateConfig(const RealtimeConfig& c) {
  if (std::string why = c.params.Validate(); !why.empty()) return why;
  if (std::string why = ValidateTolerances(c.options, kMinMeetableRtol); !why.empty()) return why;
  if (!(c.haptic_scale > 0 && c.haptic_scale <= 1))
    return fmt::format("haptic scale must be in (0, 1] (got {})", c.haptic_scale);
  if (!(c.force_max > 0)) return fmt::format("force max must be > 0 N (got {})", c.force_max);
  if (c.max_steps_per_tick < 1)
    return fmt::format("max steps per tick must be >= 1 (got {})", c.max_steps_per_tick);
  if (c.motion.finite_mass())
    return "robot_mass: a real-time session's robot is prescribed (driven or built in); a "
           "finite robot mass is for batch simulations";
  return c.motion.Validate();
}

}  // namespace

struct RealtimeSession::Impl {
  RealtimeConfig cfg;
  std::uint64_t tag = 0;
  std::unique_ptr<detail::SessionEngine> engine;
  Header head{};
  Metrics metrics{};
  SessionState backup{};  // the state before the current tick (rollback)

  void Save(SessionState& st) const {
    st.tag = tag;
    std::memcpy(st.bytes.data(), &head, sizeof head);
    engine->Save(st.bytes.data() + sizeof(Header));
  }
  void Load(const SessionState& st) {
    std::memcpy(&head, st.bytes.data(), sizeof head);
    engine->Load(st.bytes.data() + sizeof(Header));
  }
  TickResult last{};  // the latest accepted tick (a refusal answers with its figures)

  // Finishes a tick: the state reached, or (a failure, or a state that is not finite) the
  // state before the tick, answered as a refusal.
  TickResult Finish(TickResult& r, SimStatus st) {
    if (st == SimStatus::kOk) {
      engine->Fill(r);
      Render(r);
      if (!Finite(r)) st = SimStatus::kNonFinite;
    }
    if (st != SimStatus::kOk) {
      Load(backup);
      TickResult out =
          Refused(st == SimStatus::kTooManySteps ? TickStatus::kOverBudget : TickStatus::kFailed);
      out.sim_status = st;
      return out;
    }
    // The engine's times are counted from the origin: the tick's own, exactly.
    r.t = head.t;
    for (std::size_t i = 0; i < r.n_events; ++i) r.events[i].t += head.origin;
    engine->FillMetrics(metrics);
    ShiftMetrics(metrics, head.origin);
    last = r;
    return r;
  }
  static void ShiftMetrics(Metrics& m, double origin) {
    if (origin == 0) return;
    for (double* t : {&m.t_peak_force, &m.t_peak_vel, &m.t_max_disp}) *t += origin;
    for (std::optional<double>* t : {&m.t_detect, &m.t_react, &m.t_stop})
      if (*t) **t += origin;
    if (m.t_stop) m.t_imp = *m.t_stop;
  }
  static bool Finite(const TickResult& r) {
    for (double v : {r.t, r.s, r.force, r.render_force, r.peak_force, r.x, r.disp, r.vel, r.phi1,
                     r.omega1, r.phi2, r.omega2})
      if (!std::isfinite(v)) return false;
    return true;
  }
  void Render(TickResult& r) const {
    r.render_force = std::min(cfg.force_max, std::max(0.0, cfg.haptic_scale * r.force));
  }
  TickResult Refused(TickStatus s, TickField f = TickField::kNone) const {
    TickResult r = last;
    r.n_events = 0;
    r.events_truncated = false;
    r.steps = 0;
    r.status = s;
    r.sim_status = SimStatus::kOk;
    r.field = f;
    return r;
  }
  // The accepted state's figures (after SetState), its own peak being its force.
  void SetLast() {
    last = TickResult{};
    if (head.drive == Drive::kNone) return;
    engine->Fill(last);
    last.t = head.t;
    last.peak_force = last.force;
    Render(last);
  }
  // The longest tick the step budget can integrate (each step is at most max_step).
  double MaxTickSpan() const {
    return static_cast<double>(cfg.max_steps_per_tick) * cfg.options.max_step;
  }
};

RealtimeSession::RealtimeSession(const RealtimeConfig& config) : impl_(std::make_unique<Impl>()) {
  if (std::string why = ValidateConfig(config); !why.empty())
    throw InputError(fmt::format("real-time session: {}", why));
  impl_->cfg = config;
  const SimOptions& o = config.options;
  // Driven ticks never detect; a built-in reactive motion does.
  const bool detect = config.motion.kind == MotionKind::kReactive;
  impl_->engine = config.params.kind() == ModelKind::kPmla
                      ? detail::MakePmlaEngine(config.params.pmla(), config.params.contact_law(),
                                               config.contact, o, detect)
                      : detail::MakeHumanEngine(config.params.human(), config.params.contact_law(),
                                                config.contact, o, detect);
  if (impl_->engine->SnapshotSize() + sizeof(Header) > SessionState::kBytes)
    throw InputError("real-time session: state snapshot too large");  // a build defect
  impl_->tag = ConfigTag(config, impl_->engine->SnapshotSize());
}

RealtimeSession::~RealtimeSession() = default;
RealtimeSession::RealtimeSession(RealtimeSession&&) noexcept = default;
RealtimeSession& RealtimeSession::operator=(RealtimeSession&&) noexcept = default;

void RealtimeSession::Reset() {
  impl_->head = Header{};
  impl_->metrics = Metrics{};
  impl_->last = TickResult{};
}

namespace {
// The physical check of a tick's input: its first failure, or kOk.
TickStatus CheckInput(double t, double s, double v, TickField& field) {
  const double vals[] = {t, s, v};
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(vals[i])) {
      field = static_cast<TickField>(i + 1);
      return TickStatus::kNonFinite;
    }
  field = std::abs(t) > kMaxTickTime    ? TickField::kT
          : std::abs(s) > kMaxStopDepth ? TickField::kS
          : std::abs(v) > kMaxSpeed     ? TickField::kV
                                        : TickField::kNone;
  return field == TickField::kNone ? TickStatus::kOk : TickStatus::kOutOfRange;
}
}  // namespace

TickResult RealtimeSession::Step(double t, double s, double v) {
  Impl& m = *impl_;
  TickField field;
  if (const TickStatus st = CheckInput(t, s, v, field); st != TickStatus::kOk)
    return m.Refused(st, field);
  if (m.head.drive == Drive::kBuiltIn) return m.Refused(TickStatus::kWrongMode);
  TickResult r;
  if (m.head.drive == Drive::kNone) {
    if (m.cfg.contact == Contact::kBilateral && s != 0) return m.Refused(TickStatus::kBadStart);
    m.Save(m.backup);
    m.head = Header{Drive::kDriven, t, s, v, t};
    m.metrics = Metrics{};
    m.metrics.v_init = v;
    const bool ok = m.engine->Start(0, MotionTrack::Driven(MotionSegment::Ramp(0, s, v)), r);
    TickResult out = m.Finish(r, ok ? SimStatus::kOk : SimStatus::kTooManySwitches);
    if (ok)
      out.status = TickStatus::kFirst;
    else
      m.head = Header{};
    return out;
  }
  if (!(t - m.head.t >= kMinTickInterval)) return m.Refused(TickStatus::kLate, TickField::kT);
  const bool held = s == m.head.s && v == 0 && m.head.v == 0;
  if (!held && t - m.head.t > m.MaxTickSpan())
    return m.Refused(TickStatus::kOutOfRange, TickField::kT);
  m.Save(m.backup);
  const double o = m.head.origin;
  m.engine->Drive(MotionSegment::Hermite(m.head.t - o, m.head.s, m.head.v, t - o, s, v), t - o, r);
  const SimStatus st = m.engine->Advance(t - o, m.cfg.max_steps_per_tick, r);
  if (st == SimStatus::kOk) m.head = Header{Drive::kDriven, t, s, v, o};
  TickResult out = m.Finish(r, st);
  if (out.status == TickStatus::kOk && t - o > kRebaseAfter) {
    m.engine->Shift(t - o);
    m.head.origin = t;
  }
  return out;
}

TickResult RealtimeSession::AdvanceTo(double t) {
  Impl& m = *impl_;
  if (!std::isfinite(t)) return m.Refused(TickStatus::kNonFinite, TickField::kT);
  if (std::abs(t) > kMaxTickTime) return m.Refused(TickStatus::kOutOfRange, TickField::kT);
  if (m.head.drive == Drive::kDriven) return m.Refused(TickStatus::kWrongMode);
  TickResult r;
  if (m.head.drive == Drive::kNone) {
    if (t < 0) return m.Refused(TickStatus::kLate);
    m.metrics = Metrics{};
    m.metrics.v_init = m.cfg.motion.ContactSpeed();
    m.Save(m.backup);
    if (!m.engine->Start(0.0, MotionTrack(m.cfg.motion), r)) {
      m.Load(m.backup);
      TickResult out = m.Refused(TickStatus::kFailed);
      out.sim_status = SimStatus::kTooManySwitches;
      return out;
    }
    m.head = Header{Drive::kBuiltIn, 0.0, 0.0, 0.0};
    if (t == 0) return m.Finish(r, SimStatus::kOk);
  }
  if (!(t > m.head.t)) return m.Refused(TickStatus::kLate);
  m.Save(m.backup);
  const SimStatus st = m.engine->Advance(t, m.cfg.max_steps_per_tick, r);
  if (st == SimStatus::kOk) m.head.t = t;
  return m.Finish(r, st);
}

const Metrics& RealtimeSession::metrics() const { return impl_->metrics; }

double RealtimeSession::time() const {
  return impl_->head.drive == Drive::kNone ? std::numeric_limits<double>::quiet_NaN()
                                           : impl_->head.t;
}

SessionState RealtimeSession::GetState() const {
  SessionState st;
  impl_->Save(st);
  return st;
}

bool RealtimeSession::SetState(const SessionState& state) {
  if (state.tag != impl_->tag) return false;
  impl_->Load(state);
  if (impl_->head.drive != Drive::kNone) impl_->engine->FillMetrics(impl_->metrics);
  impl_->SetLast();
  return true;
}

std::string RealtimeSession::RefusalReason(const TickResult& r, double t, double s,
                                           double v) const {
  const double prev = impl_->head.t;
  switch (r.status) {
    case TickStatus::kNonFinite: {
      const double val = r.field == TickField::kT ? t : r.field == TickField::kS ? s : v;
      return fmt::format("{} = {} is not finite", TickFieldName(r.field), val);
    }
    case TickStatus::kOutOfRange:
      if (r.field == TickField::kS)
        return fmt::format("s = {} m is out of range (|s| <= {} m)", s, kMaxStopDepth);
      if (r.field == TickField::kV)
        return fmt::format("v = {} m/s is out of range (|v| <= {} m/s)", v, kMaxSpeed);
      if (std::abs(t) > kMaxTickTime)
        return fmt::format("t = {} s is out of range (|t| <= {:g} s)", t, kMaxTickTime);
      return fmt::format(
          "t = {} s is {:.6g} s after the latest tick, longer than the {:.6g} s a tick may span "
          "unless the robot is held (max steps per tick x max step)",
          t, t - prev, impl_->MaxTickSpan());
    case TickStatus::kLate:
      return fmt::format("t = {} s is not {:g} s or more after the latest tick (t = {} s)", t,
                         kMinTickInterval, prev);
    case TickStatus::kBadStart:
      return fmt::format("bilateral contact: the first tick must be at s = 0 (got s = {} m)", s);
    case TickStatus::kWrongMode:
      return "the session is driven the other way (Step() or AdvanceTo())";
    case TickStatus::kOverBudget:
      return fmt::format("the budget of {} integration steps ran out inside the tick",
                         impl_->cfg.max_steps_per_tick);
    case TickStatus::kFailed:
      return fmt::format("numerical failure ({})", SimStatusName(r.sim_status));
    default:
      return std::string(TickStatusName(r.status));
  }
}

const RealtimeConfig& RealtimeSession::config() const { return impl_->cfg; }

}  // namespace hrimpact
