// Drive mode's real-time session (see session.hpp).
#include "session.hpp"

#include <emscripten/bind.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "hrimpact/core/error.hpp"
#include "hrimpact/core/realtime.hpp"
#include "request.hpp"

namespace hrimpact::wasm {
namespace {

using nlohmann::json;

std::optional<RealtimeSession>& Current() {
  static std::optional<RealtimeSession> session;
  return session;
}

json TickJson(const TickResult& r) {
  return {{"t", r.t},
          {"s", r.s},
          {"force", r.force},
          {"render_force", r.render_force},
          {"peak_force", r.peak_force},
          {"x", r.x},
          {"disp", r.disp},
          {"vel", r.vel},
          {"phi1", r.phi1},
          {"omega1", r.omega1},
          {"phi2", r.phi2},
          {"omega2", r.omega2},
          {"steps", r.steps},
          {"n_events", r.n_events},
          {"status", std::string(TickStatusName(r.status))}};
}

json NoSession() { return {{"error", "real-time session: sessionStart() first"}}; }

bool Accepted(TickStatus s) { return s == TickStatus::kOk || s == TickStatus::kFirst; }

}  // namespace

std::string SessionStart(const std::string& config) {
  const json cfg = ParseObject(config);
  RefuseUnknownFields(cfg, kSessionFields);
  const ModelKind kind = RequireModel(StringField(cfg, "model"));
  RealtimeConfig rc;
  rc.params = LoadParams(kind, cfg);
  rc.contact = ContactField(StringField(cfg, "contact").value_or("unilateral"));
  rc.haptic_scale = NumberField(cfg, "haptic_scale").value_or(rc.haptic_scale);
  rc.force_max = QuantityField(cfg, "force_max", Quantity::kForce).value_or(rc.force_max);
  Current().reset();
  Current().emplace(rc);  // validates: InputError "real-time session: ..."
  const RealtimeConfig& c = Current()->config();
  return json{{"model", std::string(ModelName(kind))},
              {"contact", std::string(ContactName(c.contact))},
              {"haptic_scale", c.haptic_scale},
              {"force_max", c.force_max}}
      .dump();
}

std::string SessionStep(double t, double s, double v) {
  if (!Current()) return NoSession().dump();
  return TickJson(Current()->Step(t, s, v)).dump();
}

namespace {

// Steps `n` knots (t, s, v) x n in order; stops at the first tick not accepted.
std::string StepKnots(const double* k, std::size_t n) {
  if (!Current()) return NoSession().dump();
  RealtimeSession& session = *Current();
  std::size_t count = 0;
  double max_render = 0;
  TickResult last;
  for (std::size_t i = 0; i < n; ++i) {
    last = session.Step(k[3 * i], k[3 * i + 1], k[3 * i + 2]);
    if (!Accepted(last.status)) break;
    ++count;
    max_render = std::max(max_render, last.render_force);
  }
  return json{{"count", count},
              {"max_render_force", max_render},
              {"peak_force", session.metrics().peak_force},
              {"last", count == 0 && n == 0 ? json(nullptr) : TickJson(last)}}
      .dump();
}

std::array<double, 3 * kKnotBufferTicks>& Knots() {
  static std::array<double, 3 * kKnotBufferTicks> knots{};
  return knots;
}

}  // namespace

std::string SessionTicks(const emscripten::val& knots) {
  const std::vector<double> k = emscripten::convertJSArrayToNumberVector<double>(knots);
  return StepKnots(k.data(), k.size() / 3);
}

emscripten::val KnotBuffer() {
  return emscripten::val(emscripten::typed_memory_view(Knots().size(), Knots().data()));
}

std::string SessionTicksBuffered(int n) {
  if (n < 0 || static_cast<std::size_t>(n) > kKnotBufferTicks)
    return json{{"error", fmt::format("real-time session: {} ticks do not fit the buffer ({})", n,
                                      kKnotBufferTicks)}}
        .dump();
  return StepKnots(Knots().data(), static_cast<std::size_t>(n));
}

void SessionReset() {
  if (Current()) Current()->Reset();
}

std::string ProfileCsv(const emscripten::val& knots) {
  const std::vector<double> k = emscripten::convertJSArrayToNumberVector<double>(knots);
  std::string out = "t,s,v\n";
  for (std::size_t i = 0; i + 2 < k.size(); i += 3)
    out += fmt::format("{},{},{}\n", k[i], k[i + 1], k[i + 2]);
  return out;
}

}  // namespace hrimpact::wasm
