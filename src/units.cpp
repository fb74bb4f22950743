// Quantities with unit suffixes.
#include "hrimpact/units.hpp"

#include <charconv>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "hrimpact/error.hpp"

namespace hrimpact {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Parses the leading number of `s`; returns the rest in `rest`. False if no number.
bool LeadingNumber(std::string_view s, double& v, std::string_view& rest) {
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (*b == '+') ++b;  // from_chars rejects a leading '+'
  auto [ptr, ec] = std::from_chars(b, e, v);
  if (ec != std::errc()) return false;
  rest = Trim(std::string_view(ptr, static_cast<std::size_t>(e - ptr)));
  return true;
}

}  // namespace

double ParseLength(std::string_view text, std::string_view what) {
  const std::string_view s = Trim(text);
  double v = 0;
  std::string_view unit;
  auto fail = [&](std::string_view why) -> double {
    throw InputError(fmt::format("{}: '{}' {} (expected a length like 20mm, 2cm, 0.02m, 0.02)",
                                 what, text, why));
  };
  if (!LeadingNumber(s, v, unit)) return fail("is not a length");
  double scale = 1.0;
  if (unit.empty() || unit == "m") scale = 1.0;
  else if (unit == "mm") scale = 1e-3;
  else if (unit == "cm") scale = 1e-2;
  else return fail(fmt::format("has unknown unit '{}'", unit));
  if (!std::isfinite(v)) return fail("is not finite");
  return v * scale;
}

double ParseNumber(std::string_view text, std::string_view what, std::string_view unit) {
  const std::string_view s = Trim(text);
  double v = 0;
  std::string_view rest;
  if (!LeadingNumber(s, v, rest) || (!rest.empty() && rest != unit))
    throw InputError(fmt::format("{}: '{}' is not a number{}", what, text,
                                 unit.empty() ? "" : fmt::format(" (in {})", unit)));
  if (!std::isfinite(v)) throw InputError(fmt::format("{}: '{}' is not finite", what, text));
  return v;
}

}  // namespace hrimpact
