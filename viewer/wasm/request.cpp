// Request parsing for the page's API (see request.hpp).
#include "request.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "hrimpact/data/params_io.hpp"
#include "hrimpact/util/error.hpp"
#include "util/message_text.hpp"

namespace hrimpact::wasm {
namespace {

using nlohmann::json;

// The texts api.js sends a non-finite number as (JSON has no NaN or Infinity).
bool NonFiniteText(const std::string& s) {
  return s == "NaN" || s == "Infinity" || s == "-Infinity";
}

const json* Find(const json& req, const char* key) {
  const auto it = req.find(key);
  if (it == req.end() || it->is_null()) return nullptr;
  return &*it;
}

[[noreturn]] void NotFinite(const char* key, const std::string& text) {
  throw InputError(fmt::format("{}: must be a finite number (got {})", key, text));
}

// The page's samples live in its memory: at most this many per run.
constexpr double kMaxSamples = 1e6;

}  // namespace

json ParseObject(const std::string& json_text) {
  json req = json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  if (!req.is_object()) throw InputError("request: expected a JSON object");
  return req;
}

void RefuseUnknownFields(const json& req, std::span<const std::string_view> expected) {
  for (const auto& [key, value] : req.items())
    if (std::find(expected.begin(), expected.end(), key) == expected.end())
      throw InputError(fmt::format("{}: unknown field (expected one of {})",
                                   detail::ShownInMessage(key), fmt::join(expected, ", ")));
}

std::optional<double> NumberField(const json& req, const char* key) {
  const json* v = Find(req, key);
  if (!v) return std::nullopt;
  if (v->is_string() && NonFiniteText(v->get_ref<const std::string&>()))
    NotFinite(key, v->get<std::string>());
  if (!v->is_number()) throw InputError(fmt::format("{}: expected a number", key));
  return v->get<double>();
}

std::optional<double> QuantityField(const json& req, const char* key, Quantity q) {
  const json* v = Find(req, key);
  if (!v) return std::nullopt;
  if (v->is_number()) return v->get<double>();
  if (!v->is_string())
    throw InputError(fmt::format("{}: expected a number or a string with a unit", key));
  const std::string& text = v->get_ref<const std::string&>();
  if (NonFiniteText(text)) NotFinite(key, text);
  return ParseQuantity(text, q, key);
}

std::optional<double> NumberInUnitField(const json& req, const char* key, std::string_view unit) {
  const json* v = Find(req, key);
  if (!v || !v->is_string()) return NumberField(req, key);
  const std::string& text = v->get_ref<const std::string&>();
  if (NonFiniteText(text)) NotFinite(key, text);
  return ParseNumber(text, key, unit);
}

std::optional<std::string> StringField(const json& req, const char* key) {
  const json* v = Find(req, key);
  if (!v) return std::nullopt;
  if (!v->is_string()) throw InputError(fmt::format("{}: expected a string", key));
  return v->get<std::string>();
}

std::optional<bool> BoolField(const json& req, const char* key) {
  const json* v = Find(req, key);
  if (!v) return std::nullopt;
  if (!v->is_boolean()) throw InputError(fmt::format("{}: expected true or false", key));
  return v->get<bool>();
}

ModelKind RequireModel(const std::optional<std::string>& name) {
  if (!name) throw InputError("model: required (pmla or human)");
  if (const auto k = ParseModelKind(*name)) return *k;
  throw InputError(fmt::format("model: unknown model '{}' (expected pmla or human)",
                               detail::ShownInMessage(*name)));
}

Contact ContactField(const std::string& name) {
  if (const auto c = ParseContact(name)) return *c;
  throw InputError(
      fmt::format("contact: unknown contact law '{}' (expected bilateral or unilateral)",
                  detail::ShownInMessage(name)));
}

ContactLaw ContactLawField(const std::string& name) {
  if (const auto l = ParseContactLaw(name)) return *l;
  throw InputError(
      fmt::format("contact_law: unknown contact law '{}' (expected kelvin-voigt or hunt-crossley)",
                  detail::ShownInMessage(name)));
}

SimData& SharedSimData() {
  static SimData ws;
  return ws;
}

namespace {

MotionKind MotionField(const std::string& name) {
  if (std::find(kMotions.begin(), kMotions.end(), name) == kMotions.end())
    throw InputError(fmt::format("motion: unknown motion '{}' (expected {})",
                                 detail::ShownInMessage(name), fmt::join(kMotions, ", ")));
  return *ParseMotionKind(name);
}

AfterStop AfterField(const std::string& name) {
  if (const auto a = ParseAfterStop(name)) return *a;
  throw InputError(
      fmt::format("after: unknown '{}' (expected hold or retract)", detail::ShownInMessage(name)));
}

std::vector<std::pair<std::string, double>> ParamFields(const json& req) {
  std::vector<std::pair<std::string, double>> out;
  const json* p = Find(req, "params");
  if (!p) return out;
  if (!p->is_object()) throw InputError("params: expected an object {NAME: value}");
  for (const auto& [name, value] : p->items()) {
    if (value.is_string() && NonFiniteText(value.get_ref<const std::string&>()))
      throw InputError(fmt::format("params.{}: must be a finite number (got {})",
                                   detail::ShownInMessage(name), value.get<std::string>()));
    if (!value.is_number())
      throw InputError(fmt::format("params.{}: expected a number", detail::ShownInMessage(name)));
    out.emplace_back(name, value.get<double>());
  }
  return out;
}

}  // namespace

RequestSpec ParseRequestSpec(const json& req, std::span<const std::string_view> fields) {
  RefuseUnknownFields(req, fields);
  RequestSpec r;
  if (const auto model = StringField(req, "model")) r.model = RequireModel(model);
  MotionSpec& m = r.scenario.motion;
  if (const auto motion = StringField(req, "motion")) m.kind = MotionField(*motion);
  if (const auto contact = StringField(req, "contact")) r.scenario.contact = ContactField(*contact);
  if (const auto after = StringField(req, "after")) m.after = AfterField(*after);
  m.depth = QuantityField(req, "depth", Quantity::kLength);
  m.decel = QuantityField(req, "decel", Quantity::kAcceleration);
  m.speed = QuantityField(req, "speed", Quantity::kSpeed);
  m.detect_force = QuantityField(req, "detect_force", Quantity::kForce);
  m.latency = QuantityField(req, "latency", Quantity::kTime);
  m.brake = QuantityField(req, "brake", Quantity::kAcceleration);
  m.retract_speed = QuantityField(req, "retract_speed", Quantity::kSpeed);
  // The robot's body (docs/model.md §11): absent or null, a prescribed motion.
  m.robot_mass = QuantityField(req, "robot_mass", Quantity::kMass);
  m.drive_force = QuantityField(req, "drive_force", Quantity::kForce);
  if (const auto law = StringField(req, "contact_law")) r.contact_law = ContactLawField(*law);
  r.scenario.t_end = QuantityField(req, "t_end", Quantity::kTime);
  r.dt = NumberField(req, "dt").value_or(r.dt);
  r.rtol = NumberField(req, "rtol").value_or(r.rtol);
  r.params = ParamFields(req);
  return r;
}

Request BuildRequest(const RequestSpec& spec) {
  Request out;
  if (!spec.model) throw InputError("model: required (pmla or human)");
  const ModelKind kind = *spec.model;
  out.scenario = Resolve(spec.scenario);
  out.dt = spec.dt;
  if (!(std::isfinite(out.dt) && out.dt > 0))
    throw InputError(fmt::format("dt: must be a finite number > 0 s (got {})", out.dt));
  if (out.scenario.t_end / out.dt > kMaxSamples)
    throw InputError(fmt::format("dt: {} s gives too many samples over t_end {} s (at most {:g})",
                                 out.dt, out.scenario.t_end, kMaxSamples));
  out.rtol = spec.rtol;
  SimOptions o;
  o.rtol = out.rtol;
  if (std::string why = ValidateTolerances(o, kMinMeetableRtol); !why.empty())
    throw InputError(why.rfind("rtol ", 0) == 0 ? "rtol: " + why.substr(5) : why);
  out.params = ModelParams(kind, spec.contact_law.value_or(ContactLaw::kKelvinVoigt));
  for (const auto& [name, value] : spec.params) ApplyParam(out.params, name, value, "params");
  return out;
}

ModelParams LoadParams(ModelKind kind, const json& req) {
  ModelParams p(kind);
  for (const auto& [name, value] : ParamFields(req)) ApplyParam(p, name, value, "params");
  return p;
}

}  // namespace hrimpact::wasm
