// A page's request (the JSON of window.hrimpact.simulate/assess) turned into the
// library's types through the command-line tool's own flag parsers, so that a field is
// accepted or refused exactly as the matching flag is.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact::wasm {

/// The sample columns samples() returns, in order.
inline constexpr std::array<std::string_view, 10> kSampleColumns = {
    "t", "s", "force", "x", "disp", "vel", "phi1", "omega1", "phi2", "omega2"};

/// The motions a request may name.
/// (profile is not among them: its knots come from a file; drive mode records one.)
inline constexpr std::array<std::string_view, 2> kMotions = {"decel", "reactive"};

struct Request {
  ModelParams params;
  Scenario scenario;
  double dt = 1e-3;    ///< sample spacing [s]
  double rtol = 1e-8;  ///< relative tolerance (as simulate --rtol)
};

/// A request's fields as the command-line flags would receive them ("" when absent). Both
/// the JSON request and the binary one (binary.hpp) are turned into these texts and go
/// through BuildRequest, so they accept and refuse exactly the same values.
struct RequestFields {
  std::string model, motion = "decel", after = "hold", contact = "bilateral";
  std::string depth, decel, speed, detect_force, latency, brake, retract_speed, t_end;
  double dt = 1e-3;
  double rtol = 1e-8;
  std::vector<std::string> sets;  ///< params as NAME=VALUE, in the order of their names
};

/// The fields checked and turned into the library's types (the window defaults to the
/// motion's settled window, as `simulate` without --t-end). Throws InputError.
Request BuildRequest(const RequestFields& f);

/// A number as the text its flag would receive: the shortest form that reads back to the
/// same double.
std::string NumberText(double v);

/// Parses {model, contact, motion, depth, decel, speed, detect_force, latency, brake, after,
/// retract_speed, t_end, dt, rtol, params: {NAME: value}}. Numbers are SI; the motion's
/// fields may also be strings with units ("20mm", "10ms"). The motion is parsed as
/// `simulate`'s motion flags, so a refused motion field is named by its flag
/// (--detect-force); the others by their field. Throws InputError.
Request ParseRequest(const std::string& json_text);

/// A request's JSON text as an object, else InputError.
nlohmann::json ParseObject(const std::string& json_text);

/// A field as the text its command-line flag would receive ("" when absent); numbers in
/// their shortest form that reads back to the same double.
std::string FieldText(const nlohmann::json& req, const char* key);

/// The model's defaults overridden by the request's params {NAME: value}.
ModelParams LoadParams(ModelKind kind, const nlohmann::json& req);

/// "pmla" / "human", else InputError.
ModelKind RequireModel(const std::string& name);

/// One SimData for the page (single-threaded), so repeated calls do not allocate.
SimData& SharedSimData();

}  // namespace hrimpact::wasm
