// The binary path of window.hrimpact.simulate: the request as numbers in a buffer of the
// module's memory, the metrics, events and samples read back from it through typed-array
// views, so a simulation in the page costs the simulation, not JSON text (docs/viewer.md,
// "Speed").
//
// The request buffer (doubles; NaN: the field is absent, as a JSON null):
//   kRequestFields in order — model, contact, motion, after as an index into their names
//   (BinaryLayout's "names"), then the numbers — followed by the model's parameters in
//   its own order (NaN: not set). The page writes it, SimulateBinary() reads it.
// The answer: the header (BinaryLayout's "header" address) = {samples pointer, sample count, metric
// values pointer, metric
//   kinds pointer, event numbers pointer, event count, text pointer, text length}; the
//   metric keys are kMetricKeys, each with a kind (MetricKind) and a value; the texts
//   (strings, warnings, event kinds, in key order) each end with '\x1f'.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "hrimpact/core/simulate.hpp"
#include "request.hpp"

namespace hrimpact::wasm {

inline constexpr std::array<std::string_view, 16> kRequestFields = {
    "model",   "contact", "motion",        "after", "depth", "decel", "speed",      "detect_force",
    "latency", "brake",   "retract_speed", "t_end", "dt",    "rtol",  "robot_mass", "drive_force"};

/// The keys of the `simulate --metrics-json` object, in its (sorted) order.
inline constexpr std::array<std::string_view, 38> kMetricKeys = {"after",
                                                                 "brake",
                                                                 "contact",
                                                                 "decel",
                                                                 "depth",
                                                                 "detect_force",
                                                                 "drive_force",
                                                                 "events",
                                                                 "final_disp",
                                                                 "final_force",
                                                                 "knots",
                                                                 "latency",
                                                                 "max_disp",
                                                                 "max_rotation",
                                                                 "model",
                                                                 "motion",
                                                                 "peak_force",
                                                                 "peak_vel",
                                                                 "reached_depth",
                                                                 "retract_speed",
                                                                 "rhs_evals",
                                                                 "robot_mass",
                                                                 "robot_speed_at_peak",
                                                                 "speed",
                                                                 "status",
                                                                 "steps",
                                                                 "stop_depth",
                                                                 "switches",
                                                                 "t_detect",
                                                                 "t_end",
                                                                 "t_imp",
                                                                 "t_max_disp",
                                                                 "t_peak_force",
                                                                 "t_peak_vel",
                                                                 "t_react",
                                                                 "t_stop",
                                                                 "v_init",
                                                                 "warnings"};

/// How a metric's value is given: absent (no such key), a number, null, a string (the next
/// text), warnings (value = count of texts), events (value = count; t and joint in the
/// event numbers, the kinds the next texts).
enum class MetricKind : unsigned char { kAbsent, kNumber, kNull, kText, kWarnings, kEvents };

/// Simulates a request; its samples are kept (SampleData()) until the next run. Throws the
/// library's refusal or numerical failure.
const SimResult& RunRequest(const Request& req);

/// The last run's samples, one column after another (kSampleColumns, SampleCount() each).
const std::vector<double>& SampleData();
std::size_t SampleCount();

/// {request: kRequestFields, names: {model, contact, motion, after}, params: {pmla: [...],
/// human: [...]}, metrics: kMetricKeys, request_buffer: pointer, header: pointer} as JSON.
std::string BinaryLayout();

/// Simulates the request in the request buffer; "" when done (the answer behind the header),
/// else throws the reason (InputError naming the field, as the JSON request would).
std::string SimulateBinary(const std::string& unused);

}  // namespace hrimpact::wasm
