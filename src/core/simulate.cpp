// Simulate(): validation and dispatch to the model's hybrid system; SimulateAt().
#include "hrimpact/core/simulate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "hrimpact/util/error.hpp"
#include "models/models.hpp"
#include "util/name_table.hpp"

namespace hrimpact {

std::string_view ContactName(Contact c) {
  return c == Contact::kBilateral ? "bilateral" : "unilateral";
}
std::optional<Contact> ParseContact(std::string_view name) {
  if (name == "bilateral") return Contact::kBilateral;
  if (name == "unilateral") return Contact::kUnilateral;
  return std::nullopt;
}

namespace {
constexpr auto kMethodNames = util::MakeNameTable<Method::kDop853>("dopri5", "dop853");
constexpr auto kSimStatusNames = util::MakeNameTable<SimStatus::kInvalidInput>(
    "ok", "too_many_steps", "step_underflow", "non_finite", "too_many_switches", "invalid_input");
constexpr auto kEventKindNames = util::MakeNameTable<Event::Kind::kKnot>(
    "robot_stop", "stick_to_slip", "slip_to_stick", "reversal", "contact_lost", "contact_regained",
    "detect", "brake_start", "retract_full", "knot");
}  // namespace

std::string_view MethodName(Method m) { return kMethodNames.Name(m); }
std::optional<Method> ParseMethod(std::string_view name) { return kMethodNames.Parse(name); }

Method MethodNamed(std::string_view name, std::string_view field) {
  const std::optional<Method> m = ParseMethod(name);
  if (!m)
    throw InputError(
        fmt::format("{}: unknown integrator '{}' (expected dopri5 or dop853)", field, name));
  return *m;
}

std::string_view SimStatusName(SimStatus s) { return kSimStatusNames.Name(s); }

std::string_view EventKindName(Event::Kind k) { return kEventKindNames.Name(k); }

std::string ValidateDepthDecel(double depth, double decel) {
  auto bad = [](double v) { return !std::isfinite(v) || v <= 0; };
  if (bad(depth)) return fmt::format("depth must be a finite length > 0 (got {})", depth);
  if (depth > kMaxStopDepth)
    return fmt::format("depth {:g} m is implausible for a forearm impact (at most {:g} m)", depth,
                       kMaxStopDepth);
  if (bad(decel)) return fmt::format("deceleration must be finite and > 0 m/s^2 (got {})", decel);
  if (decel < kMinDeceleration)
    return fmt::format("deceleration {:g} m/s^2 is below {:g} m/s^2", decel, kMinDeceleration);
  if (decel > kMaxDeceleration)
    return fmt::format("deceleration {:g} m/s^2 is implausible (at most {:g} m/s^2)", decel,
                       kMaxDeceleration);
  const RobotMotion m = RobotMotion::Decel(depth, decel);
  const double v = m.ContactSpeed(), t = m.StopTime();
  if (bad(v) || !std::isfinite(t))
    return fmt::format("depth {:g} m and deceleration {:g} m/s^2 give no finite contact speed",
                       depth, decel);
  if (t > kMaxEndTime)
    return fmt::format("the robot would need {:g} s to stop (at most {:g} s)", t, kMaxEndTime);
  return {};
}

std::string ValidateScenario(const Scenario& sc) {
  auto bad = [](double v) { return !std::isfinite(v) || v <= 0; };
  if (std::string why = sc.robot.Validate(); !why.empty()) return why;
  if (bad(sc.t_end)) return fmt::format("t_end must be finite and > 0 s (got {})", sc.t_end);
  if (sc.t_end > kMaxEndTime)
    return fmt::format("t_end {:g} s is longer than {:g} s", sc.t_end, kMaxEndTime);
  return {};
}

std::string ValidateTolerances(const SimOptions& o, double rtol_min) {
  if (!(std::isfinite(o.rtol) && o.rtol >= rtol_min && o.rtol > 0 && o.rtol < 1))
    return rtol_min > 0 ? fmt::format("rtol must be in [{}, 1) (got {})", rtol_min, o.rtol)
                        : fmt::format("rtol must be in (0, 1) (got {})", o.rtol);
  if (!(std::isfinite(o.atol_scale) && o.atol_scale > 0))
    return fmt::format("atol_scale must be > 0 (got {})", o.atol_scale);
  if (!(std::isfinite(o.max_step) && o.max_step > 0))
    return fmt::format("max_step must be > 0 (got {})", o.max_step);
  if (!(o.event_tol > 0)) return "event_tol must be > 0";
  return {};
}

namespace {

std::string ValidateSampling(const Sampling& s, double t_end) {
  switch (s.kind) {
    case Sampling::Kind::kGrid:
      if (!(std::isfinite(s.dt) && s.dt > 0))
        return fmt::format("sample dt must be finite and > 0 s (got {})", s.dt);
      // A sane count (1e8 samples = several GB).
      if (t_end / s.dt > 5e7)
        return fmt::format("t_end / dt = {:.3g} samples is too many (at most 5e7)", t_end / s.dt);
      return {};
    case Sampling::Kind::kTimes:
      // A NaN compares false both ways: is_sorted would pass it, and the samples after it.
      for (std::size_t i = 0; i < s.times.size(); ++i)
        if (!std::isfinite(s.times[i]))
          return fmt::format("sample time {} s (times[{}]) is not finite", s.times[i], i);
      if (!s.times.empty() && !(s.times.back() <= t_end))
        return fmt::format("sample time {} s is beyond t_end = {} s", s.times.back(), t_end);
      if (!std::is_sorted(s.times.begin(), s.times.end()))
        return "sample times must be sorted ascending";
      return {};
    case Sampling::Kind::kNone:
      return {};
  }
  return "unknown sampling";
}

std::string ValidateOptions(const SimOptions& o, double t_end) {
  // A batch run takes any rtol > 0: one too small for double precision is a numerical
  // failure (a status), not bad input.
  if (std::string why = ValidateTolerances(o, 0); !why.empty()) return why;
  return ValidateSampling(o.sampling, t_end);
}

// The result cleared for a new run, with the figures known before it.
SimResult& BeginResult(const Scenario& scenario, SimResult& res) {
  res.status = SimStatus::kOk;
  res.message.clear();
  res.metrics = Metrics{};
  res.samples.clear();
  res.events.clear();
  res.metrics.v_init = scenario.robot.ContactSpeed();
  res.metrics.t_imp = scenario.robot.kind == MotionKind::kReactive
                          ? std::numeric_limits<double>::quiet_NaN()  // known after the run
                          : scenario.robot.StopTime();
  return res;
}

const SimResult& Invalid(SimResult& res, std::string why) {
  res.status = SimStatus::kInvalidInput;
  res.message = std::move(why);
  return res;
}

// The result begun and the run's options, or false with the result invalid: what every
// run does before the engine. The options' given sample times before contact are
// emitted here (the arm at rest, the robot approaching at v_init: gap = s < 0); the
// engine samples the rest.
bool Prepare(const Scenario& scenario, const SimOptions& options, SimResult& res, SimOptions& opt) {
  BeginResult(scenario, res);
  std::string why = ValidateScenario(scenario);
  if (why.empty()) why = ValidateOptions(options, scenario.t_end);
  if (!why.empty()) {
    Invalid(res, std::move(why));
    return false;
  }
  opt = options;
  if (opt.sampling.kind == Sampling::Kind::kTimes) {
    const std::span<const double> times = opt.sampling.times;
    const auto first = std::lower_bound(times.begin(), times.end(), 0.0);
    res.samples.reserve(times.size());
    for (auto it = times.begin(); it != first; ++it) {
      const double s = res.metrics.v_init * *it;
      res.samples.push_back(
          Sample{*it, s, 0.0, s, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0, 0, res.metrics.v_init});
    }
    opt.sampling.times = times.subspan(static_cast<std::size_t>(first - times.begin()));
  }
  return true;
}

}  // namespace

const SimResult& Simulate(const Model& model, const Scenario& scenario, const SimOptions& options,
                          SimData& data) {
  SimResult& res = data.result;
  SimOptions opt;
  if (!Prepare(scenario, options, res, opt)) return res;
  if (model.kind() == ModelKind::kPmla)
    detail::SimulatePmla(model.params().pmla(), model.pmla_constants(), scenario, opt, res);
  else
    detail::SimulateHuman(model.params().human(), model.human_constants(), scenario, opt, res);
  return res;
}

void SimulateBatch(const Model& model, std::span<const Scenario> scenarios,
                   const SimOptions& options, std::span<SimResult> results) {
  if (scenarios.size() != results.size())
    throw InputError(fmt::format("SimulateBatch: {} results for {} scenarios", results.size(),
                                 scenarios.size()));
  // Up to a block of valid scenarios at a time, on the stack: no allocation per call.
  constexpr std::size_t kBlock = 64;
  std::array<const Scenario*, kBlock> sc;
  std::array<SimResult*, kBlock> res;
  SimOptions opt;  // the same for every scenario (Prepare depends on them only to check)
  const std::size_t count = scenarios.size();
  for (std::size_t a = 0; a < count;) {
    std::size_t n = 0;
    for (; a < count && n < kBlock; ++a) {
      if (!Prepare(scenarios[a], options, results[a], opt)) continue;
      sc[n] = &scenarios[a];
      res[n++] = &results[a];
    }
    if (n == 0) continue;
    const std::span<const Scenario* const> s(sc.data(), n);
    const std::span<SimResult* const> r(res.data(), n);
    if (model.kind() == ModelKind::kPmla)
      detail::SimulatePmlaBatch(model.params().pmla(), model.pmla_constants(), s, opt, r);
    else
      detail::SimulateHumanBatch(model.params().human(), model.human_constants(), s, opt, r);
  }
}

const SimResult& Simulate(const ModelParams& params, const Scenario& scenario,
                          const SimOptions& options, SimData& data) {
  try {
    return Simulate(Model(params), scenario, options, data);
  } catch (const InputError& e) {
    return Invalid(BeginResult(scenario, data.result), e.what());
  }
}

const SimResult& SimulateAt(const ModelParams& params, const Scenario& scenario,
                            const SimOptions& options, SimData& data, std::span<const double> times,
                            std::vector<Sample>& out) {
  SimOptions opt = options;
  opt.sampling = Sampling::At(times);
  const SimResult& res = Simulate(params, scenario, opt, data);
  // A fit calls this once per experiment and evaluation: the two buffers trade places
  // instead of the samples being copied, and both keep their capacity for the next run.
  out.swap(data.result.samples);
  data.result.samples.clear();
  if (res.status != SimStatus::kOk) out.clear();
  return res;
}

}  // namespace hrimpact
