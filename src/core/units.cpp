// Quantities with unit suffixes: one table of units for every flag and file field.
#include "hrimpact/core/units.hpp"

#include <fmt/format.h>

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <string>

#include "hrimpact/util/error.hpp"
#include "util/from_chars.hpp"
#include "util/message_text.hpp"
#include "util/name_table.hpp"

namespace hrimpact {
namespace {

using Q = Quantity;

// The SI unit of each quantity comes first among its units.
constexpr std::array<UnitInfo, 32> kUnits{{
    {Q::kLength, "m", 1.0},
    {Q::kLength, "cm", 1e-2},
    {Q::kLength, "mm", 1e-3},
    {Q::kTime, "s", 1.0},
    {Q::kTime, "ms", 1e-3},
    {Q::kTime, "us", 1e-6},
    {Q::kSpeed, "m/s", 1.0},
    {Q::kSpeed, "cm/s", 1e-2},
    {Q::kSpeed, "mm/s", 1e-3},
    {Q::kSpeed, "km/h", 1.0 / 3.6},
    {Q::kAcceleration, "m/s^2", 1.0},
    {Q::kAcceleration, "cm/s^2", 1e-2},
    {Q::kAcceleration, "mm/s^2", 1e-3},
    {Q::kAcceleration, "g", 9.80665},  // standard gravity
    {Q::kForce, "N", 1.0},
    {Q::kForce, "kN", 1e3},
    {Q::kStiffness, "N/m", 1.0},
    {Q::kStiffness, "kN/m", 1e3},
    {Q::kStiffness, "N/cm", 1e2},
    {Q::kStiffness, "N/mm", 1e3},
    {Q::kAngle, "rad", 1.0},
    {Q::kAngle, "deg", std::numbers::pi / 180},
    {Q::kArea, "m^2", 1.0},
    {Q::kArea, "cm^2", 1e-4},
    {Q::kArea, "mm^2", 1e-6},
    {Q::kArea, "cm2", 1e-4},  // as ISO/TS 15066's tables write it
    {Q::kArea, "mm2", 1e-6},
    {Q::kMass, "kg", 1.0},
    {Q::kMass, "g", 1e-3},
    {Q::kFrequency, "Hz", 1.0},
    {Q::kFrequency, "kHz", 1e3},
    {Q::kTime, "min", 60.0},
}};

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// The text as it may appear in a one-line message (bytes >= 0x80 escaped too).
std::string Shown(std::string_view s) { return detail::ShownInMessage(s); }

enum class NumberResult { kOk, kNone, kOutOfRange };

// Parses the leading number of `s`; returns the rest in `rest`.
NumberResult LeadingNumber(std::string_view s, double& v, std::string_view& rest) {
  if (s.empty()) return NumberResult::kNone;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (*b == '+') {  // from_chars rejects a leading '+'
    ++b;
    if (b != e && (*b == '+' || *b == '-')) return NumberResult::kNone;  // "+-1", "++1"
  }
  auto [ptr, ec] = detail::FromChars(b, e, v);
  if (ec == std::errc::result_out_of_range) return NumberResult::kOutOfRange;
  if (ec != std::errc()) return NumberResult::kNone;
  rest = Trim(std::string_view(ptr, static_cast<std::size_t>(e - ptr)));
  return NumberResult::kOk;
}

// "m/s, cm/s, mm/s, km/h": the units of `q`.
std::string UnitList(Quantity q) {
  std::string s;
  for (const UnitInfo& u : kUnits)
    if (u.quantity == q) s += (s.empty() ? "" : ", ") + std::string(u.symbol);
  return s;
}

// The quantity's own example for messages ("a length like 20mm, 2cm, 0.02m, 0.02").
std::string Expected(Quantity q, double bare_unit_to_si) {
  if (q == Q::kLength && bare_unit_to_si == 1.0) return "a length like 20mm, 2cm, 0.02m, 0.02";
  return fmt::format("{}: a number, or one with a unit {}", QuantityName(q), UnitList(q));
}

// Parses `text` as quantity `q`; a bare number is in the unit worth `bare_to_si` SI, and
// so is the result.
double ParseIn(std::string_view text, Quantity q, double bare_to_si, std::string_view what) {
  const std::string_view s = Trim(text);
  double v = 0;
  std::string_view unit;
  auto fail = [&](std::string_view why) -> double {
    throw InputError(
        fmt::format("{}: '{}' {} (expected {})", what, Shown(text), why, Expected(q, bare_to_si)));
  };
  if (s.empty()) return fail("is empty");
  switch (LeadingNumber(s, v, unit)) {
    case NumberResult::kNone:
      return fail(q == Q::kLength ? "is not a length" : "is not a number");
    case NumberResult::kOutOfRange:
      return fail("is out of the range of a double");
    case NumberResult::kOk:
      break;
  }
  double scale = 1.0;  // from the text's unit to the bare one
  if (!unit.empty()) {
    const auto u = FindUnit(unit, q);
    if (!u) {
      const auto other = FindUnit(unit);
      return fail(other ? fmt::format("has unit '{}' of {}, not of {}", Shown(unit),
                                      QuantityName(other->quantity), QuantityName(q))
                        : fmt::format("has unknown unit '{}'", Shown(unit)));
    }
    if (u->to_si != bare_to_si) scale = u->to_si / bare_to_si;
  }
  if (!std::isfinite(v)) return fail("is not finite");
  const double out = v * scale;
  if (!std::isfinite(out)) return fail("is out of the range of a double");
  return out;
}

}  // namespace

std::span<const UnitInfo> Units() { return kUnits; }

namespace {
constexpr auto kQuantityNames =
    util::MakeNameTable<Q::kFrequency>("length", "time", "speed", "acceleration", "force",
                                       "stiffness", "angle", "area", "mass", "frequency");
}  // namespace

std::string_view QuantityName(Quantity q) { return kQuantityNames.Name(q, "quantity"); }

std::optional<UnitInfo> FindUnit(std::string_view symbol, std::optional<Quantity> quantity) {
  for (const UnitInfo& u : kUnits)
    if (u.symbol == symbol && (!quantity || u.quantity == *quantity)) return u;
  return std::nullopt;
}

double ParseQuantity(std::string_view text, Quantity q, std::string_view what) {
  return ParseIn(text, q, 1.0, what);
}

double ParseLength(std::string_view text, std::string_view what) {
  return ParseIn(text, Q::kLength, 1.0, what);
}

double ParseNumber(std::string_view text, std::string_view what, std::string_view unit) {
  if (const auto u = unit.empty() ? std::nullopt : FindUnit(unit))
    return ParseIn(text, u->quantity, u->to_si, what);
  const std::string_view s = Trim(text);
  double v = 0;
  std::string_view rest;
  const std::string expected =
      unit.empty() ? std::string(" (expected a number)")
                   : fmt::format(" (expected a number, optionally followed by {})", unit);
  if (s.empty()) throw InputError(fmt::format("{}: is empty{}", what, expected));
  switch (LeadingNumber(s, v, rest)) {
    case NumberResult::kNone:
      throw InputError(fmt::format("{}: '{}' is not a number{}", what, Shown(text), expected));
    case NumberResult::kOutOfRange:
      throw InputError(
          fmt::format("{}: '{}' is out of the range of a double{}", what, Shown(text), expected));
    case NumberResult::kOk:
      break;
  }
  if (!rest.empty() && rest != unit)
    throw InputError(fmt::format("{}: '{}' has {} '{}'{}", what, Shown(text),
                                 unit.empty() ? "trailing text" : "unknown unit", Shown(rest),
                                 expected));
  if (!std::isfinite(v))
    throw InputError(fmt::format("{}: '{}' is not finite{}", what, Shown(text), expected));
  return v;
}

}  // namespace hrimpact
