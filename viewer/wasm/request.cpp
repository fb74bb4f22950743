// Request parsing for the page's API (see request.hpp).
#include "request.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "hrimpact/core/error.hpp"
#include "hrimpact/safety/assessment.hpp"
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

// params: {NAME: value} as the tool's --set NAME=VALUE overrides of the defaults (in the
// order of the names: the JSON object's).
std::vector<std::string> ParamSets(const json& req) {
  std::vector<std::string> sets;
  const auto it = req.find("params");
  if (it == req.end() || it->is_null()) return sets;
  if (!it->is_object()) throw InputError("params: expected an object {NAME: value}");
  for (const auto& [name, value] : it->items()) {
    if (!value.is_number()) throw InputError(fmt::format("params.{}: expected a number", name));
    sets.push_back(fmt::format("{}={}", name, NumberText(value.get<double>())));
  }
  return sets;
}

}  // namespace

// A field as the text its command-line flag would receive ("" when absent). Numbers are
// printed in their shortest form that reads back to the same double.
std::string FieldText(const json& req, const char* key) {
  const auto it = req.find(key);
  if (it == req.end() || it->is_null()) return "";
  if (it->is_number()) return NumberText(it->get<double>());
  if (it->is_string()) return it->get<std::string>();
  throw InputError(fmt::format("{}: expected a number or a string with a unit", key));
}

ModelKind RequireModel(const std::string& name) { return cli::ParseModelFlag(name); }

SimData& SharedSimData() {
  static SimData ws;
  return ws;
}

json ParseObject(const std::string& json_text) {
  json req = json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  if (!req.is_object()) throw InputError("request: expected a JSON object");
  return req;
}

std::string NumberText(double v) { return fmt::format("{}", v); }

Request BuildRequest(const RequestFields& f) {
  Request out;
  const ModelKind kind = RequireModel(f.model);
  Scenario& sc = out.scenario;
  // The motion as the tool's motion flags (--motion, --speed, --detect-force, ...), parsed
  // by the same function as `hrimpact simulate`.
  if (std::find(kMotions.begin(), kMotions.end(), f.motion) == kMotions.end())
    throw InputError(fmt::format("motion: unknown motion '{}' (expected {})", f.motion,
                                 fmt::join(kMotions, ", ")));
  cli::MotionArgs a;
  a.motion = f.motion;
  a.speed = f.speed;
  a.detect_force = f.detect_force;
  a.latency = f.latency;
  a.brake = f.brake;
  a.after = f.after;
  a.retract_speed = f.retract_speed;
  sc.robot = cli::ParseMotionFlags(a, f.depth, f.decel);
  sc.contact = cli::ParseContactFlag(f.contact);
  // No t_end: the motion's settled window, as `simulate` without --t-end.
  sc.t_end = f.t_end.empty() ? SettledEndTime(sc.robot) : cli::ParseEndTime(f.t_end, "t_end");
  out.dt = cli::RequirePositive(f.dt, "dt");
  if (sc.t_end / out.dt > 1e6)
    throw InputError(
        fmt::format("dt: {} s gives too many samples over t_end {} s", out.dt, sc.t_end));
  out.rtol = f.rtol;
  if (!(out.rtol >= 1e-13 && out.rtol < 1))
    throw InputError(fmt::format("rtol: must be in [1e-13, 1) (got {})", out.rtol));
  out.params = cli::LoadModelParams(kind, "", f.sets);
  return out;
}

Request ParseRequest(const std::string& json_text) {
  const json req = ParseObject(json_text);
  RequestFields f;
  f.model = StringField(req, "model", "");
  f.motion = StringField(req, "motion", "decel");
  f.speed = FieldText(req, "speed");
  f.detect_force = FieldText(req, "detect_force");
  f.latency = FieldText(req, "latency");
  f.brake = FieldText(req, "brake");
  f.after = StringField(req, "after", "hold");
  f.retract_speed = FieldText(req, "retract_speed");
  f.depth = FieldText(req, "depth");
  f.decel = FieldText(req, "decel");
  f.contact = StringField(req, "contact", "bilateral");
  f.t_end = FieldText(req, "t_end");
  f.dt = NumberField(req, "dt", f.dt);
  f.rtol = NumberField(req, "rtol", f.rtol);
  f.sets = ParamSets(req);
  return BuildRequest(f);
}

ModelParams LoadParams(ModelKind kind, const json& req) {
  return cli::LoadModelParams(kind, "", ParamSets(req));
}

}  // namespace hrimpact::wasm
