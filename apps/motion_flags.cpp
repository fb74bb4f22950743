#include "motion_flags.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string_view>
#include <tuple>

#include "cli_common.hpp"
#include "hrimpact/core/request.hpp"
#include "hrimpact/core/units.hpp"
#include "hrimpact/data/profile_csv.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact::cli {

void AddBodyFlags(CLI::App* cmd, MotionArgs& a);

void AddMotionFlags(CLI::App* cmd, MotionArgs& a) {
  cmd->add_option("--motion", a.motion, "decel (default, the paper's) | reactive | profile");
  cmd->add_option("--detect-force", a.detect_force,
                  "reactive: detection threshold F_det (100N, 0.1kN or 100 [N])");
  cmd->add_option("--latency", a.latency, "reactive: reaction latency (10ms or 0.01 [s])");
  cmd->add_option("--brake", a.brake, "reactive: braking deceleration a_b [m/s^2]");
  cmd->add_option("--after", a.after, "reactive: after the stop, hold (default) | retract");
  cmd->add_option("--retract-speed", a.retract_speed,
                  "reactive retract: retract speed (100mm/s or 0.1 [m/s])");
  cmd->add_option("--profile", a.profile,
                  "profile: CSV with columns t [s], s [m] and optionally v [m/s]");
  cmd->add_option("--profile-columns", a.profile_columns,
                  "profile: the CSV columns of t, s, v (t=time_ms,s=pos_mm[,v=vel])");
  cmd->add_option("--profile-scale", a.profile_scale,
                  "profile: factors to SI per column, numbers or units (t=ms,s=mm or t=1e-3)");
  AddBodyFlags(cmd, a);
}

void AddBodyFlags(CLI::App* cmd, MotionArgs& a) {
  cmd->add_option("--robot-mass", a.robot_mass,
                  "decel, reactive: robot effective mass m_R (10kg or 10 [kg]); the arm slows "
                  "the robot (default: a prescribed motion)");
  cmd->add_option("--drive-force", a.drive_force,
                  "with --robot-mass: the controller's force before the reaction [N] (default 0)");
}

void AddDepthSpeedFlags(CLI::App* cmd, std::string& depth, MotionArgs& a) {
  cmd->add_option("--depth", depth, "stop depth h (20mm, 2cm, 0.02m or 0.02 [m])");
  cmd->add_option("--speed", a.speed,
                  "contact speed V [m/s] (decel: instead of --depth, h = V^2/(2a); reactive)");
}

std::span<const FieldFlag> MotionFieldFlags() {
  static constexpr FieldFlag kFields[] = {{"motion", "--motion"},
                                          {"depth", "--depth"},
                                          {"decel", "--decel"},
                                          {"speed", "--speed"},
                                          {"detect_force", "--detect-force"},
                                          {"latency", "--latency"},
                                          {"brake", "--brake"},
                                          {"after", "--after"},
                                          {"retract_speed", "--retract-speed"},
                                          {"profile", "--profile"},
                                          {"robot_mass", "--robot-mass"},
                                          {"drive_force", "--drive-force"},
                                          {"min_speed", "--min-speed"},
                                          {"max_speed", "--max-speed"},
                                          {"max_depth", "--max-depth"}};
  return kFields;
}

std::string MotionFlagsMessage(const std::string& message) {
  std::string out = FieldsToFlags(message, MotionFieldFlags());
  // The request layer's "required by motion reactive", "only with after retract": the
  // words followed by one of their values (not "a prescribed motion has").
  for (const char* word :
       {" motion decel", " motion reactive", " motion profile", " after hold", " after retract"})
    for (std::size_t p = out.find(word); p != std::string::npos; p = out.find(word, p + 3))
      out.insert(p + 1, "--");
  return out;
}

namespace {

// The text of a quantity flag, parsed with its unit (syntax only: the request layer
// checks the value); nullopt when not given.
std::optional<double> Quantity_(const std::string& text, Quantity q, const char* flag) {
  if (text.empty()) return std::nullopt;
  return ParseQuantity(text, q, flag);
}

// The request of the reactive flags (speed from --speed).
void ReactiveFields(const MotionArgs& a, MotionSpec& m) {
  m.speed = Quantity_(a.speed, Quantity::kSpeed, "--speed");
  m.detect_force = Quantity_(a.detect_force, Quantity::kForce, "--detect-force");
  m.latency = Quantity_(a.latency, Quantity::kTime, "--latency");
  m.brake = Quantity_(a.brake, Quantity::kAcceleration, "--brake");
  m.retract_speed = Quantity_(a.retract_speed, Quantity::kSpeed, "--retract-speed");
  const auto after = ParseAfterStop(a.after);
  if (!after) throw InputError(fmt::format("--after: '{}' is not hold or retract", a.after));
  m.after = *after;
}

// The request of the body flags.
void BodyFields(const MotionArgs& a, MotionSpec& m) {
  m.robot_mass = Quantity_(a.robot_mass, Quantity::kMass, "--robot-mass");
  m.drive_force = Quantity_(a.drive_force, Quantity::kForce, "--drive-force");
}

}  // namespace

RobotMotion ResolveMotionFlags(const MotionSpec& spec) {
  try {
    return ResolveMotion(spec);
  } catch (const InputError& e) {
    throw InputError(MotionFlagsMessage(e.what()));
  }
}

ReactiveParams ParseReactiveFlags(const MotionArgs& a, const ReactiveParams* defaults) {
  MotionSpec m;
  m.kind = MotionKind::kReactive;
  ReactiveFields(a, m);
  if (defaults) {  // a start value for each flag not given
    if (!m.speed) m.speed = defaults->speed;
    if (!m.detect_force) m.detect_force = defaults->detect_force;
    if (!m.latency) m.latency = defaults->latency;
    if (!m.brake) m.brake = defaults->brake;
    // --retract-speed is accepted with --after hold (the FMU's `after` can be changed):
    // resolved as the retract motion's, the one check of its range.
    MotionSpec retract = m;
    retract.after = AfterStop::kRetract;
    retract.retract_speed = m.retract_speed.value_or(defaults->retract_speed);
    ReactiveParams r = ResolveMotionFlags(retract).reactive;
    r.after = *m.after;
    return r;
  }
  return ResolveMotionFlags(m).reactive;
}

MotionKind ParseMotionKindFlag(const std::string& text) {
  const auto kind = ParseMotionKind(text);
  if (!kind)
    throw InputError(
        fmt::format("--motion: unknown motion '{}' (expected decel, reactive or profile)", text));
  return *kind;
}

void RefuseOtherMotionFlags(const MotionArgs& a, MotionKind kind) {
  auto refuse = [&](const std::string& text, const char* flag) {
    if (!text.empty())
      throw InputError(fmt::format("{}: not used by --motion {}", flag, MotionKindName(kind)));
  };
  if (kind != MotionKind::kReactive) {
    refuse(a.detect_force, "--detect-force");
    refuse(a.latency, "--latency");
    refuse(a.brake, "--brake");
    refuse(a.retract_speed, "--retract-speed");
    if (a.after != "hold") refuse(a.after, "--after");
  }
  if (kind != MotionKind::kProfile) {
    refuse(a.profile, "--profile");
    refuse(a.profile_columns, "--profile-columns");
    refuse(a.profile_scale, "--profile-scale");
  }
}

namespace {

// "t=a,s=b" -> calls f(channel, value) for each item; names the flag and the item.
template <class F>
void ForEachChannel(const std::string& text, const char* flag, F&& f) {
  bool seen[3] = {false, false, false};
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq + 1 == item.size())
      throw InputError(fmt::format("{}: '{}' is not CHANNEL=VALUE (channels t, s, v)", flag, item));
    const std::string ch = item.substr(0, eq);
    const int i = ch == "t" ? 0 : ch == "s" ? 1 : ch == "v" ? 2 : -1;
    if (i < 0)
      throw InputError(fmt::format("{}: unknown channel '{}' (expected t, s or v)", flag, ch));
    if (seen[i]) throw InputError(fmt::format("{}: channel '{}' given twice", flag, ch));
    seen[i] = true;
    f(i, item.substr(eq + 1));
    start = comma + 1;
  }
}

// A factor to SI: a nonzero finite number, or a unit of the channel's quantity ("ms").
double ChannelFactor(const std::string& value, Quantity q, const std::string& what) {
  if (const auto u = FindUnit(value, q); u && u->quantity == q) return u->to_si;
  double f = 0;
  try {
    f = ParseNumber(value, what);
  } catch (const InputError&) {
    throw InputError(
        fmt::format("{}: '{}' is neither a number nor a unit of {}", what, value, QuantityName(q)));
  }
  if (!(std::isfinite(f) && f != 0))
    throw InputError(fmt::format("{}: the factor must be finite and nonzero (got {})", what, f));
  return f;
}

}  // namespace

ProfileColumns ParseProfileColumnFlags(const MotionArgs& a) {
  ProfileColumns c;
  if (!a.profile_columns.empty())
    ForEachChannel(a.profile_columns, "--profile-columns", [&](int i, const std::string& col) {
      (i == 0 ? c.t_column : i == 1 ? c.s_column : c.v_column) = col;
    });
  if (!a.profile_scale.empty())
    ForEachChannel(a.profile_scale, "--profile-scale", [&](int i, const std::string& v) {
      static constexpr Quantity kQ[] = {Quantity::kTime, Quantity::kLength, Quantity::kSpeed};
      static constexpr const char* kName[] = {"t", "s", "v"};
      const double f = ChannelFactor(v, kQ[i], fmt::format("--profile-scale {}", kName[i]));
      (i == 0 ? c.t_scale : i == 1 ? c.s_scale : c.v_scale) = f;
    });
  return c;
}

namespace {
// The profile reader's fields as flags.
constexpr FieldFlag kProfileFlags[] = {{"v_scale", "--profile-scale v"}};
ProfileKnots ProfileFromFlags(const MotionArgs& a) {
  ProfileKnots k;
  WithFlags([&] { k = LoadProfileCsv(a.profile, ParseProfileColumnFlags(a)); }, kProfileFlags);
  return k;
}
}  // namespace

RobotMotion ParseMotionFlags(const MotionArgs& a, const std::string& depth,
                             const std::string& decel, std::optional<ProfileKnots> knots) {
  const MotionKind kind = ParseMotionKindFlag(a.motion);
  RefuseOtherMotionFlags(a, kind);
  MotionSpec m;
  m.kind = kind;
  m.depth = Quantity_(depth, Quantity::kLength, "--depth");
  m.decel = Quantity_(decel, Quantity::kAcceleration, "--decel");
  switch (kind) {
    case MotionKind::kDecel:
      if (decel.empty()) throw InputError("--decel is required (by --motion decel)");
      if (!depth.empty() && !a.speed.empty())
        throw InputError("--depth and --speed are mutually exclusive");
      if (depth.empty() && a.speed.empty())
        throw InputError(
            "give exactly one of --depth LEN (stop depth) or --speed V (contact speed, m/s)");
      m.speed = Quantity_(a.speed, Quantity::kSpeed, "--speed");
      break;
    case MotionKind::kReactive:
      ReactiveFields(a, m);
      break;
    case MotionKind::kProfile:
      m.speed = Quantity_(a.speed, Quantity::kSpeed, "--speed");
      if (a.profile.empty()) throw InputError("--profile: required by --motion profile");
      m.profile =
          std::make_shared<const ProfileKnots>(knots ? std::move(*knots) : ProfileFromFlags(a));
      break;
  }
  BodyFields(a, m);
  return ResolveMotionFlags(m);
}

MotionKind LimitSetup(const MotionArgs& motion, const std::string& decel,
                      const std::string& max_depth, const std::string& min_speed,
                      const std::string& max_speed, const std::string& contact,
                      const std::string* t_end, Scenario& sc, LimitOptions& lim) {
  const MotionKind kind = ParseMotionKindFlag(motion.motion);
  RefuseOtherMotionFlags(motion, kind);
  if (kind == MotionKind::kProfile)
    throw InputError(
        "--motion profile: limit has nothing to search (a profile is one fixed trajectory, "
        "with no speed or depth to scale); judge it with `hrimpact assess --motion profile`");
  sc.contact = ParseContactFlag(contact);
  lim.settled_window = t_end == nullptr;
  if (t_end) sc.t_end = ParseEndTime(*t_end, "--t-end");
  if (kind == MotionKind::kReactive) {
    if (!decel.empty()) throw InputError("--decel: not used by --motion reactive (use --brake)");
    if (!max_depth.empty())
      throw InputError(
          "--max-depth: not used by --motion reactive (the search is over the contact speed: "
          "--max-speed)");
    auto speed = [](const std::string& text, const char* flag) {
      if (text.empty()) return 0.0;  // the validated domain's end
      const double v = ParseQuantity(text, Quantity::kSpeed, flag);
      if (!(v > 0 && v <= kMaxSpeed))
        throw InputError(fmt::format("{}: must be a finite speed in (0, {:g}] m/s (got {})", flag,
                                     kMaxSpeed, v));
      return v;
    };
    lim.max_speed = speed(max_speed, "--max-speed");
    lim.min_speed = speed(min_speed, "--min-speed");
    MotionSpec m;  // the searched speed is set per candidate; any valid start value
    m.kind = MotionKind::kReactive;
    ReactiveFields(motion, m);
    if (m.speed) throw InputError("--speed: not used by limit (it searches the contact speed)");
    m.speed = lim.max_speed > 0 ? lim.max_speed : 0.25;
    BodyFields(motion, m);
    sc.robot = ResolveMotionFlags(m);
    return kind;
  }
  if (!min_speed.empty())
    throw InputError("--min-speed: only with --motion reactive (a depth search starts at 0)");
  if (decel.empty()) throw InputError("--decel is required (by --motion decel)");
  sc.robot.decel = ParseDecel(decel, "--decel");
  lim.max_depth = ParseLimitMaxDepth(max_depth, max_speed, sc.robot.decel, lim.max_depth);
  MotionSpec body;  // the robot's body on the searched depths (1 mm: any valid start value)
  BodyFields(motion, body);
  if (body.robot_mass || body.drive_force)
    WithFlags(
        [&] {
          sc.robot = WithRobotBody(RobotMotion::Decel(1e-3, sc.robot.decel), body.robot_mass,
                                   body.drive_force);
        },
        MotionFieldFlags());
  return kind;
}

void AddMotionAxisFlags(CLI::App* cmd, std::string& depth, std::string& decel, MotionArgs& m) {
  AddOptions(
      cmd, {{"--depth", &depth, "decel: stop depth range A:B:STEP (e.g. 5mm:30mm:5mm), or a value"},
            {"--decel", &decel, "decel: deceleration range A:B:STEP [m/s^2], or a value"},
            {"--motion", &m.motion, "decel (default) | reactive"},
            {"--speed", &m.speed, "reactive: contact speed range A:B:STEP [m/s], or a value"},
            {"--detect-force", &m.detect_force, "reactive: F_det range [N], or a value"},
            {"--latency", &m.latency, "reactive: latency range [s], or a value (default 0)"},
            {"--brake", &m.brake, "reactive: braking deceleration range [m/s^2], or a value"},
            {"--after", &m.after, "reactive: hold (default) | retract"},
            {"--retract-speed", &m.retract_speed, "reactive retract: speed range [m/s]"},
            {"--robot-mass", &m.robot_mass,
             "robot effective mass range A:B:STEP (5kg:20kg:5kg), or a value (default: "
             "prescribed)"},
            {"--drive-force", &m.drive_force,
             "with --robot-mass: controller force range [N], or a value (default 0)"}});
}

namespace {
// --robot-mass and --drive-force as axes, their ends checked as a request's.
void BodyAxes(const MotionArgs& m, ModelKind kind, bool random, SweepPlan& plan) {
  std::optional<SweepAxis> axes[2];
  for (auto [i, name, text, flag] : {std::tuple{0, "robot_mass", &m.robot_mass, "--robot-mass"},
                                     {1, "drive_force", &m.drive_force, "--drive-force"}})
    if (!text->empty()) axes[i] = ParseSweepAxis(name, *text, kind, random, flag);
  constexpr double kPrescribed = std::numeric_limits<double>::infinity();
  for (double mass : {axes[0] ? axes[0]->lo : kPrescribed, axes[0] ? axes[0]->hi : kPrescribed})
    for (double f : {axes[1] ? axes[1]->lo : 0.0, axes[1] ? axes[1]->hi : 0.0})
      WithFlags([&] { WithRobotBody(plan.motion, mass, f); }, MotionFieldFlags());
  for (auto& a : axes)
    if (a) plan.axes.push_back(std::move(*a));
}
}  // namespace

void AddMotionAxes(const MotionArgs& m, const std::string& depth, const std::string& decel,
                   ModelKind kind, bool random, SweepPlan& plan) {
  const auto motion = ParseMotionKind(m.motion);
  if (!motion || *motion == MotionKind::kProfile)
    throw InputError(fmt::format("--motion: '{}' cannot be swept (decel or reactive)", m.motion));
  if (!m.profile.empty())
    throw InputError(fmt::format("--profile: not used by --motion {}", m.motion));
  auto axis = [&](const char* name, const std::string& text, const char* flag, bool required) {
    if (text.empty()) {
      if (required) throw InputError(fmt::format("{}: required by --motion {}", flag, m.motion));
      return;
    }
    plan.axes.push_back(ParseSweepAxis(name, text, kind, random, flag));
  };
  if (*motion == MotionKind::kDecel) {
    for (const auto& [text, flag] : {std::pair{&m.detect_force, "--detect-force"},
                                     {&m.latency, "--latency"},
                                     {&m.brake, "--brake"},
                                     {&m.retract_speed, "--retract-speed"},
                                     {&m.speed, "--speed"}})
      if (!text->empty()) throw InputError(fmt::format("{}: not used by --motion decel", flag));
    if (m.after != "hold") throw InputError("--after: not used by --motion decel");
    axis("depth", depth, "--depth", true);
    axis("decel", decel, "--decel", true);
    // v_init and t_imp are monotonic in h and a: the corners bound every row.
    for (double h : {plan.axes[0].lo, plan.axes[0].hi})
      for (double d : {plan.axes[1].lo, plan.axes[1].hi}) CheckMotion(h, d, "--depth/--decel");
    BodyAxes(m, kind, random, plan);
    return;
  }
  if (!depth.empty() || !decel.empty())
    throw InputError(
        fmt::format("{}: not used by --motion reactive", depth.empty() ? "--decel" : "--depth"));
  const auto after = ParseAfterStop(m.after);
  if (!after) throw InputError(fmt::format("--after: '{}' is not hold or retract", m.after));
  ReactiveParams r;
  r.after = *after;
  plan.motion = RobotMotion::Reactive(r);
  axis("speed", m.speed, "--speed", true);
  axis("detect_force", m.detect_force, "--detect-force", true);
  axis("latency", m.latency, "--latency", false);
  axis("brake", m.brake, "--brake", true);
  axis("retract_speed", m.retract_speed, "--retract-speed", r.after == AfterStop::kRetract);
  BodyAxes(m, kind, random, plan);
}

namespace {
std::string DescribeKind(const RobotMotion& m) {
  switch (m.kind) {
    case MotionKind::kDecel:
      return fmt::format("h = {:.4g} mm, a = {:.4g} m/s^2", m.depth * 1e3, m.decel);
    case MotionKind::kReactive: {
      const ReactiveParams& r = m.reactive;
      std::string s = fmt::format(
          "reactive: v = {:.4g} m/s, F_det = {:.4g} N, latency {:.4g} ms, a_b = {:.4g} m/s^2, {}",
          r.speed, r.detect_force, r.latency * 1e3, r.brake, AfterStopName(r.after));
      if (r.after == AfterStop::kRetract) s += fmt::format(" at {:.4g} m/s", r.retract_speed);
      return s;
    }
    case MotionKind::kProfile:
      return fmt::format("profile: {} knots over {:.4g} ms", m.profile->t.size(),
                         m.StopTime() * 1e3);
  }
  return {};
}
}  // namespace

std::string DescribeMotion(const RobotMotion& m) {
  std::string s = DescribeKind(m);
  if (m.finite_mass()) {
    s += fmt::format(", robot mass {:.4g} kg", m.robot_mass);
    if (m.drive_force != 0) s += fmt::format(" (drive force {:.4g} N)", m.drive_force);
  }
  return s;
}

}  // namespace hrimpact::cli
