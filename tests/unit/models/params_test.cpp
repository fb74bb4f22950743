// Parameter tables and their validation, unit parsing.
#include "hrimpact/core/params.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hrimpact/core/units.hpp"
#include "hrimpact/util/error.hpp"
#include "input_errors.hpp"

namespace hrimpact {
namespace {

using testing::ErrorOf;

TEST(Units, Lengths) {
  EXPECT_DOUBLE_EQ(ParseLength("20mm", "--depth"), 0.020);
  EXPECT_DOUBLE_EQ(ParseLength("2cm", "--depth"), 0.020);
  EXPECT_DOUBLE_EQ(ParseLength("0.02m", "--depth"), 0.020);
  EXPECT_DOUBLE_EQ(ParseLength("0.02", "--depth"), 0.020);
  EXPECT_DOUBLE_EQ(ParseLength(" 5 mm ", "--depth"), 0.005);
  EXPECT_DOUBLE_EQ(ParseLength("1e-2", "--depth"), 0.01);
  for (const char* bad : {"", "mm", "20 furlongs", "nan", "inf", "20mmm", "--3", "0x10"}) {
    const std::string e = ErrorOf([&] { ParseLength(bad, "--depth"); });
    EXPECT_NE(e.find("--depth"), std::string::npos) << bad << ": " << e;
  }
}

TEST(Units, Numbers) {
  EXPECT_DOUBLE_EQ(ParseNumber("3", "--decel", "m/s^2"), 3.0);
  EXPECT_DOUBLE_EQ(ParseNumber("3m/s^2", "--decel", "m/s^2"), 3.0);
  EXPECT_NE(ErrorOf([] { ParseNumber("3kg", "--decel", "m/s^2"); }).find("--decel"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseNumber("nan", "--decel"); }).find("not finite"), std::string::npos);
}

TEST(Params, TablesMatchTheStructs) {
  ModelParams pm(ModelKind::kPmla), hm(ModelKind::kHuman);
  EXPECT_EQ(pm.size(), 10u);
  EXPECT_EQ(hm.size(), 14u);
  EXPECT_EQ(pm.FittedNames().size(), 8u);
  EXPECT_EQ(hm.FittedNames().size(), 6u);
  EXPECT_DOUBLE_EQ(pm.Get("Kr"), 5000.0);
  EXPECT_DOUBLE_EQ(hm.Get("K2"), 0.57373);
  EXPECT_DOUBLE_EQ(hm.Get("phi0"), std::acos(-1.0) / 2);
  // Every name addresses a distinct member.
  for (std::size_t i = 0; i < pm.size(); ++i) {
    ModelParams q = pm;
    q.Set(i, 123.0);
    for (std::size_t j = 0; j < pm.size(); ++j)
      if (j != i) EXPECT_EQ(q.Get(j), pm.Get(j));
    EXPECT_EQ(q.Get(i), 123.0);
  }
  EXPECT_NE(ErrorOf([&] { pm.Get("Kx"); }).find("unknown pmla parameter 'Kx'"), std::string::npos);
}

TEST(Params, Validate) {
  EXPECT_EQ(ModelParams(ModelKind::kPmla).Validate(), "");
  EXPECT_EQ(ModelParams(ModelKind::kHuman).Validate(), "");
  ModelParams p(ModelKind::kPmla);
  p.Set("Kstat", 0.0);
  EXPECT_EQ(p.Validate(), "");  // >= 0 allowed
  p.Set("Kr", 0.0);
  EXPECT_NE(p.Validate().find("Kr"), std::string::npos);
  p = ModelParams(ModelKind::kHuman);
  p.Set("r", 0.5);  // beyond the lower arm
  EXPECT_NE(p.Validate().find("l2"), std::string::npos);
}

}  // namespace
}  // namespace hrimpact
