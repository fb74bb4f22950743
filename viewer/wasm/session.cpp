// Drive mode's real-time session (see session.hpp).
#include "session.hpp"

#include <emscripten/bind.h>
#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "cli_common.hpp"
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

double Number(const json& cfg, const char* key, double fallback) {
  const auto it = cfg.find(key);
  if (it == cfg.end() || it->is_null()) return fallback;
  if (!it->is_number()) throw InputError(fmt::format("{}: expected a number", key));
  return it->get<double>();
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
  const ModelKind kind = RequireModel(cfg.value("model", std::string()));
  RealtimeConfig rc;
  rc.params = LoadParams(kind, cfg);
  rc.contact = cli::ParseContactFlag(cfg.value("contact", std::string("unilateral")));
  rc.haptic_scale = Number(cfg, "haptic_scale", rc.haptic_scale);
  rc.force_max = Number(cfg, "force_max", rc.force_max);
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

std::string SessionTicks(const emscripten::val& knots) {
  if (!Current()) return NoSession().dump();
  const std::vector<double> k = emscripten::convertJSArrayToNumberVector<double>(knots);
  RealtimeSession& session = *Current();
  std::size_t count = 0;
  double max_render = 0;
  TickResult last;
  for (std::size_t i = 0; i + 2 < k.size(); i += 3) {
    last = session.Step(k[i], k[i + 1], k[i + 2]);
    if (!Accepted(last.status)) break;
    ++count;
    max_render = std::max(max_render, last.render_force);
  }
  return json{{"count", count},
              {"max_render_force", max_render},
              {"peak_force", session.metrics().peak_force},
              {"last", count == 0 && k.empty() ? json(nullptr) : TickJson(last)}}
      .dump();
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
