// A page's request (the JSON of window.hrimpact.simulate/assess/sessionStart, or the
// binary request of binary.hpp) as typed values: the library's ScenarioSpec, resolved by
// its Resolve() (the default window, every check of the motion), and the parameters set
// through ApplyParam. A field the call does not take, a value of the wrong type or a
// non-finite number is refused naming the field; nothing falls back to a default.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hrimpact/core/params.hpp"
#include "hrimpact/core/request.hpp"
#include "hrimpact/core/simulate.hpp"
#include "hrimpact/core/units.hpp"

namespace hrimpact::wasm {

/// The sample columns samples() returns, in order.
inline constexpr std::array<std::string_view, 11> kSampleColumns = {
    "t", "s", "sdot", "force", "x", "disp", "vel", "phi1", "omega1", "phi2", "omega2"};

/// The motions a request may name.
/// (profile is not among them: its knots come from a file; drive mode records one.)
inline constexpr std::array<std::string_view, 2> kMotions = {"decel", "reactive"};

/// The fields of each call, in the order of docs/viewer.md.
inline constexpr std::string_view kSimulateFields[] = {
    "model",        "contact",     "motion", "depth", "decel",         "speed",
    "detect_force", "latency",     "brake",  "after", "retract_speed", "robot_mass",
    "drive_force",  "contact_law", "t_end",  "dt",    "rtol",          "params"};
inline constexpr std::string_view kAssessFields[] = {"model",         "contact",
                                                     "motion",        "depth",
                                                     "decel",         "speed",
                                                     "detect_force",  "latency",
                                                     "brake",         "after",
                                                     "retract_speed", "robot_mass",
                                                     "drive_force",   "contact_law",
                                                     "t_end",         "dt",
                                                     "rtol",          "params",
                                                     "region",        "site",
                                                     "area",          "allow_other_region",
                                                     "energy"};
inline constexpr std::string_view kSessionFields[] = {"model", "params", "contact", "haptic_scale",
                                                      "force_max"};

/// A simulation request as typed values.
struct RequestSpec {
  std::optional<ModelKind> model;  ///< required
  ScenarioSpec scenario;
  /// Parameter overrides (name, value in its unit), applied in this order (a JSON
  /// object's: sorted by name).
  std::vector<std::pair<std::string, double>> params;
  double dt = 1e-3;    ///< sample spacing [s]
  double rtol = 1e-8;  ///< relative tolerance (as simulate --rtol)
  /// "contact_law": the tissue law of the parameters (absent: Kelvin–Voigt).
  std::optional<ContactLaw> contact_law;
};

struct Request {
  ModelParams params;
  Scenario scenario;
  double dt = 1e-3;
  double rtol = 1e-8;
};

/// The spec resolved (Resolve: the motion's checks and its settled window when t_end is
/// not given), the parameters applied, dt and rtol checked. Throws InputError naming
/// the field.
Request BuildRequest(const RequestSpec& spec);

/// A request's JSON text as an object, else InputError.
nlohmann::json ParseObject(const std::string& json_text);

/// Refuses a field not among `expected` ("aera: unknown field (expected one of ...)").
void RefuseUnknownFields(const nlohmann::json& req, std::span<const std::string_view> expected);

/// A number field (absent or null: nullopt). A string is refused, the texts a
/// non-finite number is sent as ("NaN", "Infinity", "-Infinity") as not finite.
std::optional<double> NumberField(const nlohmann::json& req, const char* key);
/// A quantity: a number in SI or a string with a unit of `q` ("20mm", "10ms").
std::optional<double> QuantityField(const nlohmann::json& req, const char* key, Quantity q);
/// A number in `unit`, or a string with a unit of its quantity ("150mm^2" for "cm^2").
std::optional<double> NumberInUnitField(const nlohmann::json& req, const char* key,
                                        std::string_view unit);
/// A string field.
std::optional<std::string> StringField(const nlohmann::json& req, const char* key);
/// A true/false field.
std::optional<bool> BoolField(const nlohmann::json& req, const char* key);

/// The simulate request's fields of `req` (the motion, window, sampling and parameters),
/// after RefuseUnknownFields(req, fields). Throws InputError naming the field.
RequestSpec ParseRequestSpec(const nlohmann::json& req, std::span<const std::string_view> fields);

/// "model": "pmla" / "human" (required), else InputError.
ModelKind RequireModel(const std::optional<std::string>& name);
/// "contact": bilateral / unilateral, else InputError.
Contact ContactField(const std::string& name);

/// "contact_law": kelvin-voigt / hunt-crossley, else InputError.
ContactLaw ContactLawField(const std::string& name);

/// The model's defaults overridden by the request's params {NAME: number}.
ModelParams LoadParams(ModelKind kind, const nlohmann::json& req);

/// One SimData for the page (single-threaded), so repeated calls do not allocate.
SimData& SharedSimData();

}  // namespace hrimpact::wasm
