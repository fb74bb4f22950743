// The engine under a real-time session: one model's HybridRun advanced tick by tick,
// with a trivially copyable snapshot for rollback and GetState/SetState (private header).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstring>
#include <limits>
#include <memory>
#include <type_traits>

#include "engine/hybrid.hpp"
#include "hrimpact/core/realtime.hpp"

namespace hrimpact::detail {

/// The events of one tick, into the tick's fixed-capacity array (no allocation).
struct TickEvents {
  TickResult* r = nullptr;
  void push_back(const Event& e) {
    if (r->n_events < TickResult::kMaxEvents)
      r->events[r->n_events++] = e;
    else
      r->events_truncated = true;
  }
};

/// True when `next` (from next.t0 to t_end) is the cubic `cur` continued, to rounding:
/// their difference's terms over the tick relative to the size of the motion there. A
/// host sampling one cubic gives Hermite pieces equal to it up to the rounding of its
/// samples (the coefficients come from differences of s over the tick: ~1e-16 of s).
inline bool SamePiece(const MotionSegment& cur, const MotionSegment& next, double t_end) {
  double s, sd, sdd;
  cur.Eval(next.t0, s, sd, sdd);
  const double d = std::max(t_end - next.t0, 0.0), d2 = d * d, d3 = d2 * d;
  const double diff = std::abs(next.c0 - s) + std::abs(next.c1 - sd) * d +
                      std::abs(next.c2 - 0.5 * sdd) * d2 + std::abs(next.c3 - cur.c3) * d3;
  const double size =
      std::abs(s) + std::abs(sd) * d + std::abs(0.5 * sdd) * d2 + std::abs(cur.c3) * d3;
  return diff <= 1e-12 * size;
}

/// A model behind a session (one implementation per model, in its own source file).
class SessionEngine {
 public:
  virtual ~SessionEngine() = default;
  /// At rest at t0 with the robot on `track`; false: the start modes already chatter.
  virtual bool Start(double t0, const MotionTrack& track, TickResult& r) = 0;
  /// The driven piece of the next tick (to t_end); when it is not the current piece
  /// continued, the integrator restarts at its start with consistent modes.
  virtual void Drive(const MotionSegment& seg, double t_end, TickResult& r) = 0;
  /// Integrates to t with at most `budget` steps (events into r).
  virtual SimStatus Advance(double t, long budget, TickResult& r) = 0;
  /// The state at the current time into r (t, s, force, x, angles, modes, peak in tick).
  virtual void Fill(TickResult& r) = 0;
  virtual void FillMetrics(Metrics& m) = 0;
  virtual double time() const = 0;
  /// Every time of the state less `dt`, the integrator restarted at the current time
  /// (called at a tick's end: the session's clock gets a new origin).
  virtual void Shift(double dt) = 0;
  /// The snapshot's size and copies (trivially copyable bytes).
  virtual std::size_t SnapshotSize() const = 0;
  virtual void Save(unsigned char* out) const = 0;
  virtual void Load(const unsigned char* in) = 0;
};

/// What a session asks of a system beyond HybridSystem: its modes as one trivially
/// copyable value (the snapshot's), the robot's motion track it follows, whether its
/// state stays constant while the robot holds still (Frozen: every joint sticks), and the
/// tick's figures at a point (with the monitors' maxima over the tick).
template <class S>
concept SessionSystem = HybridSystem<S> && std::is_trivially_copyable_v<typename S::Modes> &&
    requires(S& s, const S& cs, const typename S::State& x, double t, TickResult& r,
             const std::array<ExtremumTracker, S::kMonitors.size()>& tick_max) {
  { cs.modes() } -> std::same_as<const typename S::Modes&>;
  s.SetModes(cs.modes());
  { s.track() } -> std::same_as<MotionTrack&>;
  { cs.track() } -> std::same_as<const MotionTrack&>;
  { cs.Frozen() } -> std::same_as<bool>;
  cs.FillTick(t, x, tick_max, r);
};

template <SessionSystem System, template <std::size_t> class StepperT>
class SessionEngineT final : public SessionEngine {
 public:
  using State = typename System::State;
  using Run = HybridRun<System, TickEvents, StepperT>;
  struct Snapshot {
    typename Run::Core core;
    typename Run::PhaseState phase;  // with the step in progress
    typename System::Modes modes;
    long rhs_evals;
    long long switches_before;  // the switches of the earlier ticks
  };
  static_assert(std::is_trivially_copyable_v<Snapshot>);
  static_assert(sizeof(Snapshot) + 64 <= SessionState::kBytes);

  SessionEngineT(System sys, const SimOptions& opt) : opt_(opt), sys_(sys), run_(sys_, opt_) {}

  bool Start(double t0, const MotionTrack& track, TickResult& r) override {
    sys_.track() = track;
    run_.AimAtTargets(false);  // a built-in motion: AdvanceTo() targets are no breaks
    TickEvents ev{&r};
    run_.ResetTickPeak();
    switches_before_ = 0;
    return run_.Start(t0, State{}, ev);
  }
  void Drive(const MotionSegment& seg, double t_end, TickResult& r) override {
    run_.AimAtTargets(true);  // any tick may start a new piece: end a step there
    NewTick();
    const bool same = SamePiece(sys_.track().segment(), seg, t_end);
    sys_.track().SetDriven(seg, t_end);
    if (same) return;  // the same cubic: step on across the tick
    TickEvents ev{&r};
    run_.Restart(ev);
  }
  SimStatus Advance(double t, long budget, TickResult& r) override {
    TickEvents ev{&r};
    run_.ResetTickPeak();
    NewTick();
    auto& c = run_.core();
    const long steps0 = c.steps;
    SimStatus st = SimStatus::kOk;
    // A held robot over stuck joints changes nothing: the rest of the tick is skipped, so
    // a gap at rest of any length costs no steps. Until the joints stick, a held tick is
    // integrated in pieces of kHeldPiece, to look again.
    while (st == SimStatus::kOk && c.t < t) {
      if (Held(t)) {
        c.t = t;
        c.o_last_valid = false;
        run_.DropCarry();
        break;
      }
      const double to = HeldPiece(t) ? std::min(t, c.t + kHeldPiece) : t;
      st = run_.AdvanceTo(to, std::max(0L, steps0 + budget - c.steps), ev, nullptr);
    }
    r.steps = c.steps - steps0;
    return st;
  }
  void Fill(TickResult& r) override {
    const auto& c = run_.core();
    r.t = c.t;
    sys_.FillTick(c.t, c.x, run_.tick_max(), r);
  }
  void FillMetrics(Metrics& m) override {
    const auto summary = run_.Finish(m);
    sys_.Finish(run_.core().t, run_.core().x, summary, m);
    m.rhs_evals = sys_.rhs_evals;
    m.switches = static_cast<int>(
        std::min<long long>(switches_before_ + m.switches, std::numeric_limits<int>::max()));
  }
  double time() const override { return run_.core().t; }
  void Shift(double dt) override {
    auto& c = run_.core();
    c.t -= dt;
    for (ExtremumTracker& e : c.max) e.time -= dt;
    for (ExtremumTracker& e : c.neg_max) e.time -= dt;
    c.o_last_valid = false;
    run_.DropCarry();
    sys_.track().ShiftTime(dt);
  }
  std::size_t SnapshotSize() const override { return sizeof(Snapshot); }
  void Save(unsigned char* out) const override {
    const Snapshot s{run_.core(), run_.phase(), sys_.modes(), sys_.rhs_evals, switches_before_};
    std::memcpy(out, &s, sizeof s);
  }
  void Load(const unsigned char* in) override {
    Snapshot s{run_.core(), run_.phase(), sys_.modes(), sys_.rhs_evals, 0};  // overwritten whole
    std::memcpy(&s, in, sizeof s);
    run_.core() = s.core;
    run_.phase() = s.phase;
    sys_.SetModes(s.modes);
    sys_.rhs_evals = s.rhs_evals;
    switches_before_ = s.switches_before;
  }

 private:
  static constexpr double kHeldPiece = 0.1;  // [s]
  // The chattering guard (max_switches) bounds one tick, not the whole session: the
  // switches of the earlier ticks are set aside (metrics().switches adds them back).
  void NewTick() {
    switches_before_ += run_.core().switches;
    run_.core().switches = 0;
  }
  // The robot's piece is constant up to t (no break before it).
  bool HeldPiece(double t) const {
    const MotionTrack& tr = sys_.track();
    const MotionSegment& g = tr.segment();
    return g.c1 == 0 && g.c2 == 0 && g.c3 == 0 && tr.BreakWitness(t) > 0;
  }
  // ... and the system's state is frozen (every joint sticks): it stays as it is up to t.
  bool Held(double t) const { return HeldPiece(t) && sys_.Frozen(); }

  SimOptions opt_;
  System sys_;
  Run run_;
  long long switches_before_ = 0;
};

/// The session engine of `sys` with the stepper SimOptions::method names.
template <class System>
std::unique_ptr<SessionEngine> MakeSessionEngine(const System& sys, const SimOptions& opt) {
  return WithStepper(opt.method,
                     [&]<template <std::size_t> class St>() -> std::unique_ptr<SessionEngine> {
                       return std::make_unique<SessionEngineT<System, St>>(sys, opt);
                     });
}

/// The session engines of the two models (pmla.cpp, human.cpp); `detect`: the motion
/// may detect the collision (a built-in reactive motion), so the detection witness is armed.
std::unique_ptr<SessionEngine> MakePmlaEngine(const PmlaParams& p, ContactLaw law, Contact contact,
                                              const SimOptions& opt, bool detect);
std::unique_ptr<SessionEngine> MakeHumanEngine(const HumanParams& p, ContactLaw law,
                                               Contact contact, const SimOptions& opt, bool detect);

}  // namespace hrimpact::detail
