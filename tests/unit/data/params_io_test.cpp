// Parameter files (src/data/params_io.cpp): the written file reads back bit for bit,
// a partial file keeps the defaults, every bad field is refused as FILE:LINE:COL, and
// NAME=VALUE settings.
#include "hrimpact/data/params_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hrimpact/core/error.hpp"
#include "input_errors.hpp"
#include "test_files.hpp"

namespace hrimpact {
namespace {

using testing::ErrorOf;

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

// Every parameter at a value with no short decimal form survives the text round trip.
TEST(ParamFile, EveryParameterRoundTripsBitForBit) {
  for (ModelKind k : {ModelKind::kPmla, ModelKind::kHuman}) {
    ModelParams p(k);
    for (std::size_t i = 0; i < p.size(); ++i) p.Set(i, p.Get(i) * (1.0 + 1.0 / 3.0) + 1e-7);
    const ParamFile f = ParseParamText(FormatParamFile(p), "mem.toml", k);
    for (std::size_t i = 0; i < p.size(); ++i)
      EXPECT_EQ(f.params.Get(i), p.Get(i)) << p.Info()[i].name;
    EXPECT_TRUE(f.bounds.empty());
  }
}

// A Hunt–Crossley set (docs/model.md §12) names its law and its parameters with units;
// a Kelvin–Voigt key in such a file, or a bad law, is refused at its place.
TEST(ParamFile, HuntCrossleySetRoundTrips) {
  for (ModelKind k : {ModelKind::kPmla, ModelKind::kHuman}) {
    ModelParams p(k, ContactLaw::kHuntCrossley);
    p.Set("lambda", 0.123456789);
    const std::string text = FormatParamFile(p);
    EXPECT_NE(text.find("contact_law = \"hunt-crossley\"\n"), std::string::npos) << text;
    EXPECT_NE(text.find("# [N/m^n]"), std::string::npos) << text;
    EXPECT_NE(text.find("# [s/m]"), std::string::npos) << text;
    const ParamFile f = ParseParamText(text, "mem.toml", k);
    EXPECT_EQ(f.params.contact_law(), ContactLaw::kHuntCrossley);
    for (std::size_t i = 0; i < p.size(); ++i)
      EXPECT_EQ(f.params.Get(i), p.Get(i)) << p.Info()[i].name;
  }
  EXPECT_EQ(FormatParamFile(ModelParams(ModelKind::kPmla)).find("contact_law"), std::string::npos)
      << "a Kelvin-Voigt file is as before";
  const std::string e1 = ErrorOf([] {
    ParseParamText("model = \"pmla\"\ncontact_law = \"hunt-crossley\"\nKr = 5000\n", "p.toml");
  });
  EXPECT_EQ(e1.rfind("p.toml:3:1: parameter 'Kr' belongs to the kelvin-voigt contact law", 0), 0u)
      << e1;
  const std::string e2 =
      ErrorOf([] { ParseParamText("model = \"pmla\"\ncontact_law = \"hertz\"\n", "p.toml"); });
  EXPECT_EQ(e2.rfind("p.toml:2:15: contact_law must be", 0), 0u) << e2;
  const std::string e3 = ErrorOf([] {
    ParseParamText("model = \"pmla\"\ncontact_law = \"hunt-crossley\"\nn = 0.5\n", "p.toml");
  });
  EXPECT_EQ(e3.rfind("p.toml:3:5: parameter n = 0.5", 0), 0u) << e3;
}

// From a file on disk: the message names that file, the line and the column of the value.
TEST(ParamFile, BadFieldOnDiskNamesFileLineColumn) {
  const auto d = testing::TempDir("params_io_bad");
  const std::string path = (d / "p.toml").string();
  testing::WriteText(d / "p.toml", "model = \"pmla\"\nJ = 0.04\nbr =   -3\n");
  const std::string e = ErrorOf([&] { LoadParamFile(path); });
  EXPECT_EQ(e.rfind(path + ":3:8: ", 0), 0u) << e;
  EXPECT_NE(e.find("br"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  testing::WriteText(d / "p.toml", "model = \"pmla\"\nJ = 0.05\n");
  EXPECT_EQ(LoadParamFile(path).params.Get("J"), 0.05);
}

}  // namespace
}  // namespace hrimpact

namespace hrimpact {
namespace {

// A typed override (a binding's {name: value}): applied when the parameters stay valid,
// refused naming the field otherwise, the parameters left as they were.
TEST(ApplyParam, SetsCheckedValuesAndNamesTheField) {
  ModelParams p(ModelKind::kPmla);
  ApplyParam(p, "Kr", 6000, "params");
  EXPECT_EQ(p.Get("Kr"), 6000);
  const auto refusal = [&](std::string_view name, double v) -> std::string {
    try {
      ApplyParam(p, name, v, "params");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(refusal("Kx", 1).rfind("params: unknown pmla parameter 'Kx' (expected one of ", 0), 0u);
  EXPECT_EQ(refusal("K\x1br", 1).rfind("params: unknown pmla parameter 'K\\x1br'", 0), 0u);
  EXPECT_EQ(refusal("Kr", -5).rfind("params: ", 0), 0u);
  EXPECT_NE(refusal("Kr", -5).find("Kr"), std::string::npos);
  EXPECT_NE(refusal("Kr", std::nan("")), "");
  EXPECT_EQ(p.Get("Kr"), 6000);  // unchanged by the refusals
  EXPECT_EQ(ParseParamValue(ModelParams(ModelKind::kHuman), "r", "12cm", "params"), 0.12);
}

}  // namespace
}  // namespace hrimpact
