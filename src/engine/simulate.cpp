// Simulate(): validation and dispatch to the model's hybrid system.
#include "hrimpact/core/simulate.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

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
constexpr auto kSimStatusNames = util::MakeNameTable<SimStatus::kInvalidInput>(
    "ok", "too_many_steps", "step_underflow", "non_finite", "too_many_switches", "invalid_input");
constexpr auto kEventKindNames = util::MakeNameTable<Event::Kind::kKnot>(
    "robot_stop", "stick_to_slip", "slip_to_stick", "reversal", "contact_lost", "contact_regained",
    "detect", "brake_start", "retract_full", "knot");
}  // namespace

std::string_view SimStatusName(SimStatus s) { return kSimStatusNames.Name(s); }

std::string_view EventKindName(Event::Kind k) { return kEventKindNames.Name(k); }

Workspace::Workspace() = default;
Workspace::~Workspace() = default;
Workspace::Workspace(Workspace&&) noexcept = default;
Workspace& Workspace::operator=(Workspace&&) noexcept = default;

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

static std::string ValidateOptions(const SimOptions& o) {
  if (!(std::isfinite(o.rtol) && o.rtol > 0 && o.rtol < 1))
    return fmt::format("rtol must be in (0, 1) (got {})", o.rtol);
  if (!(std::isfinite(o.atol_scale) && o.atol_scale > 0))
    return fmt::format("atol_scale must be > 0 (got {})", o.atol_scale);
  if (o.store_samples && !(std::isfinite(o.output_dt)))
    return fmt::format("output dt must be finite (got {})", o.output_dt);
  if (!(std::isfinite(o.max_step) && o.max_step > 0))
    return fmt::format("max_step must be > 0 (got {})", o.max_step);
  if (!(o.event_tol > 0)) return "event_tol must be > 0";
  return {};
}

const SimResult& Simulate(const ModelParams& params, const Scenario& scenario,
                          const SimOptions& options, Workspace& ws) {
  SimResult& res = ws.result;
  res.status = SimStatus::kOk;
  res.message.clear();
  res.metrics = Metrics{};
  res.samples.clear();
  res.events.clear();
  res.metrics.v_init = scenario.robot.ContactSpeed();
  res.metrics.t_imp = scenario.robot.kind == MotionKind::kReactive
                          ? std::numeric_limits<double>::quiet_NaN()  // known after the run
                          : scenario.robot.StopTime();

  std::string why = ValidateScenario(scenario);
  if (why.empty()) why = params.Validate();
  if (why.empty()) why = ValidateOptions(options);
  if (!why.empty()) {
    res.status = SimStatus::kInvalidInput;
    res.message = std::move(why);
    return res;
  }
  // Samples must not exceed a sane count (1e8 samples = several GB).
  if (options.store_samples && options.output_dt > 0 && scenario.t_end / options.output_dt > 5e7) {
    res.status = SimStatus::kInvalidInput;
    res.message = fmt::format("t_end / dt = {:.3g} samples is too many (at most 5e7)",
                              scenario.t_end / options.output_dt);
    return res;
  }
  if (params.kind() == ModelKind::kPmla)
    detail::SimulatePmla(params.pmla(), scenario, options, res);
  else
    detail::SimulateHuman(params.human(), scenario, options, res);
  return res;
}

}  // namespace hrimpact
