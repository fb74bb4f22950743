// Robot motions (docs/model.md §1, §9): values, validation and their tracks.
#include "hrimpact/core/motion.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hrimpact/core/error.hpp"
#include "hrimpact/core/simulate.hpp"
#include "util/name_table.hpp"

namespace hrimpact {

namespace {
constexpr auto kMotionKindNames =
    util::MakeNameTable<MotionKind::kProfile>("decel", "reactive", "profile");
}  // namespace

std::string_view MotionKindName(MotionKind k) { return kMotionKindNames.Name(k); }
std::optional<MotionKind> ParseMotionKind(std::string_view name) {
  return kMotionKindNames.Parse(name);
}
std::string_view AfterStopName(AfterStop a) { return a == AfterStop::kHold ? "hold" : "retract"; }
std::optional<AfterStop> ParseAfterStop(std::string_view name) {
  if (name == "hold") return AfterStop::kHold;
  if (name == "retract") return AfterStop::kRetract;
  return std::nullopt;
}

MotionSegment MotionSegment::Hermite(double t_i, double s_i, double v_i, double t_i1, double s_i1,
                                     double v_i1) {
  // §9.3's Hermite basis in powers of τ = t - t_i: with Δ = t_i1 - t_i and
  // m = (s_i1 - s_i)/Δ, s = s_i + v_i τ + (3m - 2v_i - v_i1)/Δ τ² + (v_i + v_i1 - 2m)/Δ² τ³.
  const double d = t_i1 - t_i;
  const double m = (s_i1 - s_i) / d;
  return {t_i, s_i, v_i, (3 * m - 2 * v_i - v_i1) / d, (v_i + v_i1 - 2 * m) / (d * d)};
}

double MotionSegment::MaxOn(double a, double b) const {
  double s, sd, sdd;
  Eval(a, s, sd, sdd);
  double best = s;
  Eval(b, s, sd, sdd);
  best = std::max(best, s);
  // s' = c1 + 2 c2 τ + 3 c3 τ² = 0 inside (a, b).
  const double qa = 3 * c3, qb = 2 * c2, qc = c1;
  double roots[2];
  int n = 0;
  if (qa == 0) {
    if (qb != 0) roots[n++] = -qc / qb;
  } else {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc >= 0) {
      const double r = std::sqrt(disc);
      roots[n++] = (-qb + r) / (2 * qa);
      roots[n++] = (-qb - r) / (2 * qa);
    }
  }
  for (int i = 0; i < n; ++i) {
    const double t = t0 + roots[i];
    if (t > a && t < b) {
      Eval(t, s, sd, sdd);
      best = std::max(best, s);
    }
  }
  return best;
}

double RobotMotion::ContactSpeed() const {
  switch (kind) {
    case MotionKind::kDecel:
      return std::sqrt(2.0 * decel * depth);
    case MotionKind::kReactive:
      return reactive.speed;
    case MotionKind::kProfile:
      return profile && !profile->v.empty() ? profile->v[0] : 0.0;
  }
  return 0.0;
}

double RobotMotion::StopTime() const {
  switch (kind) {
    case MotionKind::kDecel:
      return std::sqrt(2.0 * depth / decel);
    case MotionKind::kReactive:
      return std::numeric_limits<double>::infinity();
    case MotionKind::kProfile:
      return profile && !profile->t.empty() ? profile->t.back() : 0.0;
  }
  return 0.0;
}

namespace {
// s and s' of an arm-independent motion at t: its track advanced past every break <= t.
void OpenLoopAt(const RobotMotion& m, double t, double& s, double& sd) {
  RobotMotion unloaded = m;  // a finite mass: the unloaded robot's motion
  unloaded.robot_mass = std::numeric_limits<double>::infinity();
  MotionTrack tr(unloaded);
  while (t >= tr.next_break()) tr.Advance(tr.next_break());
  double sdd;
  tr.Eval(t, s, sd, sdd);
}
}  // namespace

double RobotMotion::Position(double t) const {
  double s, sd;
  OpenLoopAt(*this, t, s, sd);
  return s;
}

double RobotMotion::Speed(double t) const {
  double s, sd;
  OpenLoopAt(*this, t, s, sd);
  return sd;
}

namespace {
std::string CheckPositive(double v, double max, std::string_view name, std::string_view unit) {
  if (!std::isfinite(v) || v <= 0)
    return fmt::format("{} must be finite and > 0 {} (got {})", name, unit, v);
  if (v > max)
    return fmt::format("{} {:g} {} is implausible (at most {:g} {})", name, v, unit, max, unit);
  return {};
}
}  // namespace

namespace {
// The robot's mass and drive force (docs/model.md §11); empty when valid.
std::string ValidateBody(const RobotMotion& m) {
  if (!(m.robot_mass > 0))
    return fmt::format("robot_mass must be > 0 kg (got {}; inf: a prescribed motion)",
                       m.robot_mass);
  if (m.finite_mass() && m.robot_mass > kMaxRobotMass)
    return fmt::format(
        "robot_mass {:g} kg is implausible (at most {:g} kg; inf: a prescribed "
        "motion)",
        m.robot_mass, kMaxRobotMass);
  if (!std::isfinite(m.drive_force) || m.drive_force < 0)
    return fmt::format("drive_force must be finite and >= 0 N (got {})", m.drive_force);
  if (m.drive_force > kMaxDetectForce)
    return fmt::format("drive_force {:g} N is implausible (at most {:g} N)", m.drive_force,
                       kMaxDetectForce);
  if (!m.finite_mass()) {
    if (m.drive_force != 0)
      return "drive_force needs a finite robot_mass (a prescribed motion has no controller force)";
    return {};
  }
  if (m.kind == MotionKind::kProfile)
    return "robot_mass: a profile motion is prescribed (its s(t) is given); a finite robot mass "
           "applies to decel and reactive motions";
  if (m.kind == MotionKind::kReactive && m.reactive.after == AfterStop::kRetract)
    return "robot_mass: a finite robot mass holds after its stop; retract is defined only for a "
           "prescribed motion";
  return {};
}
}  // namespace

std::string RobotMotion::Validate() const {
  std::string why = ValidateBody(*this);
  if (!why.empty()) return why;
  switch (kind) {
    case MotionKind::kDecel:
      return ValidateDepthDecel(depth, decel);
    case MotionKind::kReactive: {
      const ReactiveParams& r = reactive;
      if (!(why = CheckPositive(r.speed, kMaxSpeed, "speed", "m/s")).empty()) return why;
      if (!(why = CheckPositive(r.detect_force, kMaxDetectForce, "detect force", "N")).empty())
        return why;
      if (!std::isfinite(r.latency) || r.latency < 0)
        return fmt::format("latency must be finite and >= 0 s (got {})", r.latency);
      if (r.latency > kMaxLatency)
        return fmt::format("latency {:g} s is implausible (at most {:g} s)", r.latency,
                           kMaxLatency);
      if (!(why = CheckPositive(r.brake, kMaxDeceleration, "brake deceleration", "m/s^2")).empty())
        return why;
      if (r.after == AfterStop::kRetract &&
          !(why = CheckPositive(r.retract_speed, kMaxSpeed, "retract speed", "m/s")).empty())
        return why;
      return {};
    }
    case MotionKind::kProfile:
      if (!profile || profile->t.size() < 2) return "profile needs at least 2 knots";
      return {};
  }
  return "unknown motion kind";
}

// ---------------------------------------------------------------------------------------
// The track: one cubic piece at a time.

MotionTrack::MotionTrack(const RobotMotion& m) : kind_(m.kind) {
  if (m.finite_mass() && m.kind != MotionKind::kProfile) {
    InitFree(m);
    return;
  }
  switch (m.kind) {
    case MotionKind::kDecel: {
      // The paper's motion: s = v0 t - a t²/2 until t_imp, then h (docs/model.md §1).
      v_ = std::sqrt(2.0 * m.decel * m.depth);
      a_ = m.decel;
      h_ = m.depth;
      seg_ = {0.0, 0.0, v_, -0.5 * a_, 0.0};
      next_ = std::sqrt(2.0 * m.depth / m.decel);
      t_r_ = 0.0;
      break;
    }
    case MotionKind::kReactive: {
      const ReactiveParams& r = m.reactive;
      v_ = r.speed;
      a_ = r.brake;
      f_det_ = r.detect_force;
      t_lat_ = r.latency;
      retract_ = r.after == AfterStop::kRetract;
      v_ret_ = r.retract_speed;
      seg_ = MotionSegment::Ramp(0.0, 0.0, v_);  // phase A: approach at v
      detect_armed_ = true;
      break;
    }
    case MotionKind::kProfile: {
      knots_ = m.profile.get();
      const ProfileKnots& k = *knots_;
      seg_ = MotionSegment::Hermite(k.t[0], k.s[0], k.v[0], k.t[1], k.s[1], k.v[1]);
      next_ = k.t[1];
      break;
    }
  }
}

void MotionTrack::InitFree(const RobotMotion& m) {
  // docs/model.md §11: s(0) = 0, s'(0) = v; decel brakes from t_r = 0 (σ = +1), reactive
  // approaches under F_drive until t_r = t_det + t_lat. No time breaks but t_r.
  free_ = true;
  inv_m_ = 1.0 / m.robot_mass;
  f_drive_ = m.drive_force;
  v_ = m.ContactSpeed();
  seg_ = MotionSegment::Ramp(0.0, 0.0, v_);  // not the robot's s: the model's state is
  if (m.kind == MotionKind::kDecel) {
    a_ = m.decel;
    m_brake_ = m.robot_mass * a_;
    phase_ = 1;
    t_r_ = 0.0;
    fc_ = -m_brake_;
  } else {
    const ReactiveParams& r = m.reactive;
    a_ = r.brake;
    m_brake_ = m.robot_mass * a_;
    f_det_ = r.detect_force;
    t_lat_ = r.latency;
    detect_armed_ = true;
    fc_ = f_drive_;
  }
}

MotionEvent MotionTrack::SpeedZero(double t, double s) {
  if (phase_ == 1) {  // phase B: stopped, the brakes hold
    phase_ = 2;
    at_rest_ = true;
    t_s_ = t;
    s_s_ = s;
    fc_ = 0.0;
    NoteDepth(s);
    return MotionEvent::kRobotStop;
  }
  if (dir_ > 0) NoteDepth(s);  // phase A: the end of a forward motion
  dir_ = -dir_;
  return MotionEvent::kNone;
}

MotionEvent MotionTrack::BeginBraking(double t, double s, double sd) {
  brake_pending_ = false;
  if (sd == 0) return SpeedZero(t, s);
  dir_ = sd > 0 ? 1.0 : -1.0;
  fc_ = -dir_ * m_brake_;
  return MotionEvent::kNone;
}

MotionTrack MotionTrack::Driven(const MotionSegment& seg) {
  MotionTrack tr;
  tr.seg_ = seg;
  tr.driven_ = true;
  tr.s_max_ = -std::numeric_limits<double>::infinity();
  return tr;
}

void MotionTrack::SetDriven(const MotionSegment& seg, double t_end) {
  (void)t_end;  // a driven track has no breaks: the host ends each piece with its tick
  s_max_ = std::max(s_max_, seg_.MaxOn(seg_.t0, seg.t0));
  seg_ = seg;
  next_ = kNever;
}

double MotionTrack::MaxDepth(double t) const {
  if (free_) return s_max_;
  return std::max(s_max_, seg_.MaxOn(seg_.t0, std::max(t, seg_.t0)));
}

void MotionTrack::Detect(double t) {
  detect_armed_ = false;
  t_det_ = t;
  t_r_ = t + t_lat_;
  next_ = t_r_;
}

MotionEvent MotionTrack::Advance(double t) {
  if (driven_) {  // the tick's end: the host gives the next piece
    next_ = kNever;
    return MotionEvent::kNone;
  }
  if (free_) {  // t_r, the one break of a free robot: braking, σ from s'(t_r)
    phase_ = 1;
    next_ = kNever;
    brake_pending_ = true;
    return MotionEvent::kBrakeStart;
  }
  s_max_ = std::max(s_max_, seg_.MaxOn(seg_.t0, std::max(t, seg_.t0)));
  switch (kind_) {
    case MotionKind::kDecel:
      seg_ = {next_, h_, 0.0, 0.0, 0.0};
      t_s_ = next_;
      next_ = kNever;
      at_rest_ = true;
      phase_ = 1;
      return MotionEvent::kRobotStop;
    case MotionKind::kReactive:
      if (phase_ == 0) {  // t_r: braking from s = v t_r at v
        phase_ = 1;
        seg_ = {t_r_, v_ * t_r_, v_, -0.5 * a_, 0.0};
        t_s_ = t_r_ + v_ / a_;
        next_ = t_s_;
        return MotionEvent::kBrakeStart;
      }
      if (phase_ == 1) {  // t_s: at rest at s_s = v t_r + v²/(2 a_b)
        phase_ = 2;
        const double s_s = v_ * t_r_ + v_ * v_ / (2 * a_);
        if (retract_) {
          seg_ = {t_s_, s_s, 0.0, -0.5 * a_, 0.0};
          next_ = t_s_ + v_ret_ / a_;
        } else {
          seg_ = {t_s_, s_s, 0.0, 0.0, 0.0};
          next_ = kNever;
          at_rest_ = true;
        }
        return MotionEvent::kRobotStop;
      }
      if (phase_ == 2) {  // t_v: retracting at -v_ret for good
        phase_ = 3;
        const double s_s = v_ * t_r_ + v_ * v_ / (2 * a_);
        seg_ = MotionSegment::Ramp(next_, s_s - v_ret_ * v_ret_ / (2 * a_), -v_ret_);
        next_ = kNever;
        return MotionEvent::kRetractFull;
      }
      return MotionEvent::kNone;
    case MotionKind::kProfile: {
      const ProfileKnots& k = *knots_;
      const std::size_t i = static_cast<std::size_t>(++phase_);  // the knot just reached
      if (i + 1 < k.t.size()) {
        seg_ = MotionSegment::Hermite(k.t[i], k.s[i], k.v[i], k.t[i + 1], k.s[i + 1], k.v[i + 1]);
        next_ = k.t[i + 1];
      } else {  // after the last knot: hold s_n with s' = 0
        seg_ = {k.t[i], k.s[i], 0.0, 0.0, 0.0};
        next_ = kNever;
        at_rest_ = true;
        t_s_ = k.t[i];
      }
      return MotionEvent::kKnot;
    }
  }
  return MotionEvent::kNone;
}

}  // namespace hrimpact
