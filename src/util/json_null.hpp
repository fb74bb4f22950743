// JSON's null for a figure that is missing (std::nullopt) or not a number, in one place
// for every JSON writer (private header).
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

/// std::optional<T> in JSON: its value, or null (nlohmann 3.11 has no std::optional support).
template <class T>
struct nlohmann::adl_serializer<std::optional<T>> {
  static void to_json(json& j, const std::optional<T>& v) { j = v ? json(*v) : json(nullptr); }
  static void from_json(const json& j, std::optional<T>& v) {
    v = j.is_null() ? std::nullopt : std::optional<T>(j.get<T>());
  }
};

namespace hrimpact::util {

/// A figure that may be NaN or infinite (one that does not exist, e.g. a channel the
/// experiment lacks): null in JSON, which has no NaN.
inline nlohmann::json FiniteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace hrimpact::util
