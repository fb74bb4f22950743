// Parsing quantities with unit suffixes ("20mm", "2cm", "0.02m", "0.02").
#pragma once

#include <string_view>

namespace hrimpact {

/// Parses a length: a number in metres, or with a suffix mm, cm, m. Throws InputError
/// (message: "<what>: '<text>' is not a length (expected e.g. 20mm, 2cm, 0.02m, 0.02)").
/// Rejects NaN, inf and empty text. `what` names the flag or field in the message.
double ParseLength(std::string_view text, std::string_view what);

/// Parses a plain finite number (optionally with the expected unit suffix `unit`,
/// e.g. "3m/s^2" for unit "m/s^2"). Throws InputError naming `what`.
double ParseNumber(std::string_view text, std::string_view what, std::string_view unit = "");

}  // namespace hrimpact
