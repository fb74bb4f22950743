// Parsing quantities with unit suffixes ("20mm", "500ms", "300mm/s", "0.3g", "6kN/m").
//
// One table of units (Units()) serves every flag, `--set` value and parameter/campaign
// file field: a number without a suffix is in the quantity's own unit (SI, except where
// a flag says otherwise, e.g. --area in cm^2); a suffix must be a unit of the same
// quantity and is converted. docs/units.md lists the table.
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace hrimpact {

/// Physical quantities that take unit suffixes.
enum class Quantity {
  kLength,        ///< [m]
  kTime,          ///< [s]
  kSpeed,         ///< [m/s]
  kAcceleration,  ///< [m/s^2]
  kForce,         ///< [N]
  kStiffness,     ///< [N/m]
  kAngle,         ///< [rad]
  kArea,          ///< [m^2]
  kMass,          ///< [kg]
  kFrequency,     ///< [Hz]
};

/// One accepted unit: `symbol` means `to_si` times the quantity's SI unit.
struct UnitInfo {
  Quantity quantity;
  std::string_view symbol;  ///< as written after the number ("mm/s", "g", "deg")
  double to_si;             ///< value in SI units of 1 `symbol`
};

/// Every accepted unit (the SI unit of each quantity first).
std::span<const UnitInfo> Units();
/// Name of a quantity ("length", "time", ...).
std::string_view QuantityName(Quantity q);
/// The unit called `symbol` (exact spelling), or nullopt. Symbols are unique within a
/// quantity; `quantity` picks among quantities sharing one ("g": gram vs standard gravity).
std::optional<UnitInfo> FindUnit(std::string_view symbol,
                                 std::optional<Quantity> quantity = std::nullopt);

/// Parses a quantity `q` and returns it in SI units: a number, optionally followed by a
/// unit of `q` ("500ms", "0.3g", "6N/mm"). Throws InputError naming `what` (a flag or
/// FILE:LINE:COL: field) for empty text, NaN/inf, out-of-range numbers, a unit of another
/// quantity or an unknown one; the message lists the accepted units.
double ParseQuantity(std::string_view text, Quantity q, std::string_view what);

/// Parses a length: a number in metres, or with a suffix mm, cm, m. Throws InputError
/// (message: "<what>: '<text>' is not a length (expected e.g. 20mm, 2cm, 0.02m, 0.02)").
/// Rejects NaN, inf and empty text. `what` names the flag or field in the message.
double ParseLength(std::string_view text, std::string_view what);

/// Parses a finite number expressed in `unit` (a bare number is in `unit`). When `unit`
/// is one of Units() (e.g. "m/s^2", "cm^2", "N/m", "rad"), any unit of the same quantity
/// is accepted and converted ("0.3g" for "m/s^2" gives 2.942); otherwise only `unit`
/// itself may follow the number. Throws InputError naming `what`.
double ParseNumber(std::string_view text, std::string_view what, std::string_view unit = "");

}  // namespace hrimpact
