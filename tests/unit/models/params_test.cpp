// Parameter tables, parameter files (TOML) and unit parsing.
#include "hrimpact/core/params.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hrimpact/core/error.hpp"
#include "hrimpact/core/units.hpp"
#include "hrimpact/data/params_io.hpp"

namespace hrimpact {
namespace {

std::string ErrorOf(auto&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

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

TEST(ParamFile, RoundTrip) {
  for (ModelKind k : {ModelKind::kPmla, ModelKind::kHuman}) {
    ModelParams p(k);
    p.Set("Kr", 1234.5678901234567);
    const std::string text = FormatParamFile(p, {{"Kr", {100.0, 1e5}}}, "a header\nline two");
    const ParamFile f = ParseParamText(text, "mem.toml");
    EXPECT_EQ(f.params.kind(), k);
    for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(f.params.Get(i), p.Get(i));
    ASSERT_EQ(f.bounds.count("Kr"), 1u);
    EXPECT_EQ(f.bounds.at("Kr").second, 1e5);
  }
}

TEST(ParamFile, PartialFileKeepsDefaultsAndAcceptsUnits) {
  const ParamFile f = ParseParamText("model = \"pmla\"\nr = \"15cm\"\nKr = 6000\n", "p.toml");
  EXPECT_DOUBLE_EQ(f.params.Get("r"), 0.15);
  EXPECT_DOUBLE_EQ(f.params.Get("Kr"), 6000.0);
  EXPECT_DOUBLE_EQ(f.params.Get("J"), 0.040);
}

TEST(ParamFile, ErrorsNameFileLineColumn) {
  struct Case {
    const char* text;
    const char* expect;
  };
  for (const Case& c : {
           Case{"model = \"pmla\"\nKx = 3\n", "p.toml:2:1: unknown pmla parameter 'Kx'"},
           Case{"model = \"pmla\"\nKr = \n", "p.toml:2:"},
           Case{"model = \"pmla\"\nKr = -5\n", "p.toml:2:6: parameter Kr = -5"},
           Case{"model = \"pmla\"\nKr = \"abc\"\n", "p.toml:2:6: Kr"},
           Case{"model = \"pmla\"\nKr = true\n", "must be a number"},
           Case{"model = \"pmla\"\nKr = 5\nKr = 6\n", "p.toml:3:"},
           Case{"model = \"robot\"\n", "p.toml:1:9: model must be"},
           Case{"Kr = 5\n", "missing key 'model'"},
           Case{"model = \"pmla\"\nKr = nan\n", "not finite"},
           Case{"model = \"pmla\"\n[bounds]\nKr = [5, 1]\n", "p.toml:3:6: bounds.Kr"},
           Case{"model = \"pmla\"\n[bounds]\nZZ = [5, 10]\n", "unknown parameter 'ZZ' in [bounds]"},
       }) {
    const std::string e = ErrorOf([&] { ParseParamText(c.text, "p.toml"); });
    EXPECT_NE(e.find(c.expect), std::string::npos) << "text: " << c.text << "\nerror: " << e;
  }
  const std::string e =
      ErrorOf([] { ParseParamText("model = \"human\"\n", "p.toml", ModelKind::kPmla); });
  EXPECT_NE(e.find("'human' but 'pmla'"), std::string::npos) << e;
  EXPECT_NE(ErrorOf([] { LoadParamFile("/nonexistent/x.toml"); }).find("no such file"),
            std::string::npos);
}

TEST(ApplySetting, OverridesAndErrors) {
  ModelParams p(ModelKind::kPmla);
  ApplySetting(p, "Kr=7000", "--set");
  ApplySetting(p, "r=12cm", "--set");
  EXPECT_DOUBLE_EQ(p.Get("Kr"), 7000.0);
  EXPECT_DOUBLE_EQ(p.Get("r"), 0.12);
  EXPECT_NE(ErrorOf([&] { ApplySetting(p, "Kx=1", "--set"); }).find("--set 'Kx=1': unknown"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ApplySetting(p, "Kr", "--set"); }).find("NAME=VALUE"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { ApplySetting(p, "Kr=-1", "--set"); }).find("must be > 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ApplySetting(p, "Kr=abc", "--set"); }).find("not a number"),
            std::string::npos);
  EXPECT_DOUBLE_EQ(p.Get("Kr"), 7000.0);  // failed settings leave the value untouched
}

}  // namespace
}  // namespace hrimpact
