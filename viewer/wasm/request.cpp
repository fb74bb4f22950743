// Request parsing for the page's API (see request.hpp).
#include "request.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "hrimpact/core/error.hpp"
#include "motion_flags.hpp"

namespace hrimpact::wasm {
namespace {

using nlohmann::json;

double NumberField(const json& req, const char* key, double fallback) {
  const auto it = req.find(key);
  if (it == req.end() || it->is_null()) return fallback;
  if (!it->is_number()) throw InputError(fmt::format("{}: expected a number", key));
  return it->get<double>();
}

std::string StringField(const json& req, const char* key, const char* fallback) {
  const auto it = req.find(key);
  if (it == req.end() || it->is_null()) return fallback;
  if (!it->is_string()) throw InputError(fmt::format("{}: expected a string", key));
  return it->get<std::string>();
}

// params: {NAME: value} as the tool's --set NAME=VALUE overrides of the defaults.
std::vector<std::string> ParamSets(const json& req) {
  std::vector<std::string> sets;
  const auto it = req.find("params");
  if (it == req.end() || it->is_null()) return sets;
  if (!it->is_object()) throw InputError("params: expected an object {NAME: value}");
  for (const auto& [name, value] : it->items()) {
    if (!value.is_number()) throw InputError(fmt::format("params.{}: expected a number", name));
    sets.push_back(fmt::format("{}={}", name, value.get<double>()));
  }
  return sets;
}

}  // namespace

// A field as the text its command-line flag would receive ("" when absent). Numbers are
// printed in their shortest form that reads back to the same double.
std::string FieldText(const json& req, const char* key) {
  const auto it = req.find(key);
  if (it == req.end() || it->is_null()) return "";
  if (it->is_number()) return fmt::format("{}", it->get<double>());
  if (it->is_string()) return it->get<std::string>();
  throw InputError(fmt::format("{}: expected a number or a string with a unit", key));
}

ModelKind RequireModel(const std::string& name) { return cli::ParseModelFlag(name); }

Workspace& SharedWorkspace() {
  static Workspace ws;
  return ws;
}

json ParseObject(const std::string& json_text) {
  json req = json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  if (!req.is_object()) throw InputError("request: expected a JSON object");
  return req;
}

// The motion fields as the tool's motion flags (--motion, --speed, --detect-force, ...),
// parsed by the same function as `hrimpact simulate`.
RobotMotion ParseMotion(const json& req) {
  cli::MotionArgs a;
  a.motion = StringField(req, "motion", "decel");
  if (std::find(kMotions.begin(), kMotions.end(), a.motion) == kMotions.end())
    throw InputError(fmt::format("motion: unknown motion '{}' (expected {})", a.motion,
                                 fmt::join(kMotions, ", ")));
  a.speed = FieldText(req, "speed");
  a.detect_force = FieldText(req, "detect_force");
  a.latency = FieldText(req, "latency");
  a.brake = FieldText(req, "brake");
  a.after = StringField(req, "after", "hold");
  a.retract_speed = FieldText(req, "retract_speed");
  return cli::ParseMotionFlags(a, FieldText(req, "depth"), FieldText(req, "decel"));
}

Request ParseRequest(const std::string& json_text) {
  const json req = ParseObject(json_text);
  Request out;
  const ModelKind kind = RequireModel(StringField(req, "model", ""));
  Scenario& sc = out.scenario;
  sc.robot = ParseMotion(req);
  sc.contact = cli::ParseContactFlag(StringField(req, "contact", "bilateral"));
  const std::string t_end = FieldText(req, "t_end");
  sc.t_end = cli::ParseEndTime(t_end.empty() ? "0.5" : t_end, "t_end");
  out.dt = cli::RequirePositive(NumberField(req, "dt", 1e-3), "dt");
  if (sc.t_end / out.dt > 1e6)
    throw InputError(
        fmt::format("dt: {} s gives too many samples over t_end {} s", out.dt, sc.t_end));
  out.rtol = NumberField(req, "rtol", out.rtol);
  if (!(out.rtol >= 1e-13 && out.rtol < 1))
    throw InputError(fmt::format("rtol: must be in [1e-13, 1) (got {})", out.rtol));
  out.params = LoadParams(kind, req);
  return out;
}

ModelParams LoadParams(ModelKind kind, const json& req) {
  return cli::LoadModelParams(kind, "", ParamSets(req));
}

}  // namespace hrimpact::wasm
