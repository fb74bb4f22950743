// Unit suffixes for every quantity (one table, docs/units.md) in flags, --set and files.
#include "hrimpact/core/units.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "hrimpact/core/params.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/util/error.hpp"
#include "test_files.hpp"

namespace hrimpact {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(UnitsTable, EveryQuantityParsesItsUnits) {
  EXPECT_DOUBLE_EQ(ParseQuantity("500ms", Quantity::kTime, "--t-end"), 0.5);
  EXPECT_DOUBLE_EQ(ParseQuantity("300mm/s", Quantity::kSpeed, "--speed"), 0.3);
  EXPECT_DOUBLE_EQ(ParseQuantity("300cm/s^2", Quantity::kAcceleration, "--decel"), 3.0);
  EXPECT_DOUBLE_EQ(ParseQuantity("0.3g", Quantity::kAcceleration, "--decel"), 0.3 * 9.80665);
  EXPECT_DOUBLE_EQ(ParseQuantity("100N", Quantity::kForce, "--detect-force"), 100.0);
  EXPECT_DOUBLE_EQ(ParseQuantity("0.1kN", Quantity::kForce, "--detect-force"), 100.0);
  EXPECT_DOUBLE_EQ(ParseQuantity("6kN/m", Quantity::kStiffness, "Kr"), 6000.0);
  EXPECT_DOUBLE_EQ(ParseQuantity("6N/mm", Quantity::kStiffness, "Kr"), 6000.0);
  EXPECT_DOUBLE_EQ(ParseQuantity("90deg", Quantity::kAngle, "phi0"), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(ParseQuantity("50mm^2", Quantity::kArea, "--area"), 50e-6);
  EXPECT_DOUBLE_EQ(ParseQuantity("0.5cm^2", Quantity::kArea, "--area"), 0.5e-4);
  EXPECT_DOUBLE_EQ(ParseQuantity("2", Quantity::kTime, "--t-end"), 2.0);  // bare: SI
  for (const UnitInfo& u : Units()) {
    const auto f = FindUnit(u.symbol, u.quantity);
    ASSERT_TRUE(f) << u.symbol;
    EXPECT_DOUBLE_EQ(ParseQuantity("2" + std::string(u.symbol), u.quantity, "x"), 2 * u.to_si)
        << u.symbol;
  }
}

TEST(UnitsTable, NumbersInANonSiUnitConvertOtherUnitsToIt) {
  // --area is in cm^2: a bare number is cm^2, other area units convert to cm^2.
  EXPECT_DOUBLE_EQ(ParseNumber("1.5", "--area", "cm^2"), 1.5);
  EXPECT_DOUBLE_EQ(ParseNumber("50mm^2", "--area", "cm^2"), 0.5);
  EXPECT_DOUBLE_EQ(ParseNumber("1.5cm2", "--area", "cm^2"), 1.5);
  EXPECT_DOUBLE_EQ(ParseNumber("0.3g", "--decel", "m/s^2"), 0.3 * 9.80665);
  // A unit outside the table: only that unit itself.
  EXPECT_DOUBLE_EQ(ParseNumber("3 s/rad", "Kstri", "s/rad"), 3.0);
}

TEST(UnitsTable, WrongQuantityOrUnknownUnitNamesTheFlag) {
  std::string e = ErrorOf([] { ParseQuantity("3kg", Quantity::kAcceleration, "--decel"); });
  EXPECT_NE(e.find("--decel: '3kg' has unit 'kg' of mass, not of acceleration"), std::string::npos)
      << e;
  EXPECT_NE(e.find("m/s^2, cm/s^2, mm/s^2, g"), std::string::npos) << e;
  e = ErrorOf([] { ParseQuantity("5 parsecs", Quantity::kTime, "--t-end"); });
  EXPECT_NE(e.find("--t-end: '5 parsecs' has unknown unit 'parsecs'"), std::string::npos) << e;
  e = ErrorOf([] { ParseQuantity("1e308kN", Quantity::kForce, "F"); });
  EXPECT_NE(e.find("out of the range"), std::string::npos) << e;
  EXPECT_NE(ErrorOf([] { ParseQuantity("nanms", Quantity::kTime, "t"); }), "(no error)");
}

TEST(UnitsTable, SetAndParameterFilesTakeStiffnessAndAngleUnits) {
  ModelParams p(ModelKind::kHuman);
  ApplySetting(p, "Kr=6N/mm", "--set");
  ApplySetting(p, "phi0=90deg", "--set");
  EXPECT_DOUBLE_EQ(p.Get("Kr"), 6000.0);
  EXPECT_DOUBLE_EQ(p.Get("phi0"), std::numbers::pi / 2);
  const ParamFile f =
      ParseParamText("model = \"pmla\"\nKr = \"6.5kN/m\"\nKcoul = \"0.09kN\"\n", "p.toml");
  EXPECT_DOUBLE_EQ(f.params.Get("Kr"), 6500.0);
  EXPECT_DOUBLE_EQ(f.params.Get("Kcoul"), 90.0);
}

}  // namespace
}  // namespace hrimpact
