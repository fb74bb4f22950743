// The bad-input battery, parameter files: each case one defect of a parameter TOML.
#include <gtest/gtest.h>

#include "bad_input_support.hpp"

namespace hrimpact::badinput {
namespace {

std::vector<BadCase> ParamCases1() {
  const std::string P = "model = \"pmla\"\n";
  return {
      {"ParamUnknownKey",
       Param(P + "Kx = 3\n"),
       kSimP,
       {"p.toml:2:1: unknown pmla parameter 'Kx'"}},
      {"ParamOtherModelsKey",
       Param(P + "m1 = 3\n"),
       kSimP,
       {"p.toml:2:1:", "it is a human parameter"}},
      {"ParamDuplicateKey",
       Param(P + "Kr = 1\nKr = 2\n"),
       kSimP,
       {"p.toml:3:", "duplicate key 'Kr'"}},
      {"ParamBoolean",
       Param(P + "Kr = true\n"),
       kSimP,
       {"p.toml:2:6: Kr must be a number", "boolean"}},
      {"ParamText", Param(P + "Kr = \"abc\"\n"), kSimP, {"p.toml:2:6: Kr: 'abc' is not a number"}},
      {"ParamDate", Param(P + "Kr = 1979-05-27\n"), kSimP, {"p.toml:2:6: Kr must be a number"}},
      {"ParamArray",
       Param(P + "Kr = [1, 2]\n"),
       kSimP,
       {"p.toml:2:6: Kr must be a number", "array"}},
      {"ParamTable",
       Param(P + "[Kr]\nx = 1\n"),
       kSimP,
       {"p.toml:2:1: Kr must be a number", "table"}},
      {"ParamNaN",
       Param(P + "Kr = nan\n"),
       kSimP,
       {"p.toml:2:6: parameter Kr = nan is not finite"}},
      {"ParamInf",
       Param(P + "Kr = -inf\n"),
       kSimP,
       {"p.toml:2:6: parameter Kr = -inf is not finite"}},
      {"ParamNaNText", Param(P + "br = \"nan\"\n"), kSimP, {"p.toml:2:6: br: 'nan' is not finite"}},
      {"ParamNegative",
       Param(P + "Kr = -5\n"),
       kSimP,
       {"p.toml:2:6: parameter Kr = -5 [N/m] must be > 0"}},
      {"ParamZero",
       Param(P + "J = 0\n"),
       kSimP,
       {"p.toml:2:5: parameter J = 0 [kg m^2] must be > 0"}},
      {"ParamNegativeWhereZeroOk",
       Param(P + "Kstat = -0.1\n"),
       kSimP,
       {"p.toml:2:9: parameter Kstat", ">= 0"}},
      {"ParamAbsurd", Param(P + "Kr = 1e300\n"), kSimP, {"p.toml:2:6:", "absurdly large"}},
      {"ParamHugeInteger", Param(P + "Kr = 99999999999999999999\n"), kSimP, {"p.toml:2:"}},
      {"ParamLengthUnit",
       Param(P + "r = \"16 furlongs\"\n"),
       kSimP,
       {"p.toml:2:5: r:", "unknown unit 'furlongs'"}},
      {"ParamEmptyFile", Param(""), kSimP, {"p.toml:1:1: empty parameter file"}},
      {"ParamOnlyComments",
       Param("# nothing here\n\n"),
       kSimP,
       {"p.toml:1:1: empty parameter file"}},
      {"ParamTruncated", Param(P + "Kr = [1, "), kSimP, {"p.toml:2:", "truncated"}},
      {"ParamTruncatedString", Param(P + "r = \"16c"), kSimP, {"p.toml:2:"}},
      {"ParamBinary",
       Param(std::string("\x7f"
                         "ELF\x02\x01\x01\0\0\0garbage",
                         17)),
       kSimP,
       {"p.toml:1:8: NUL byte", "binary"}},
      {"ParamUtf16Bom", Param(Utf16(kParams, true)), kSimP, {"p.toml:1:1: file is UTF-16 encoded"}},
      {"ParamUtf16NoBom", Param(Utf16(kParams, false)), kSimP, {"p.toml:1:2: NUL byte", "UTF-16"}},
      {"ParamLatin1",
       Param(P + "# caf\xe9\nKr = 6000\n"),
       kSimP,
       {"p.toml:2:6: invalid UTF-8 byte 0xE9"}},
      {"ParamControlChar", Param(P + "Kr = 5\x01\n"), kSimP, {"p.toml:2:"}},
      {"ParamNewlineInKey",
       Param(P + "\"K\\nr\" = 5\n"),
       kSimP,
       {"p.toml:2:1: unknown pmla parameter 'K\\nr'"}},
      {"ParamHugeFile",
       [](const fs::path& d) {
         WriteText(d / "p.toml", "model = \"pmla\"\n" + std::string(3u << 20, '#') + "\n");
       },
       kSimP,
       {"p.toml:", "too large"}},
      {"ParamMissingFile", Nothing, kSimP, {"p.toml: no such file"}},
      {"ParamFolder",
       [](const fs::path& d) { fs::create_directories(d / "p.toml"); },
       kSimP,
       {"p.toml: is a folder"}},
      {"ParamDevZero", Nothing, kSim + "--params /dev/zero", {"/dev/zero:", "not a regular file"}},
      {"ParamWrongModel",
       Param("model = \"human\"\n"),
       kSimP,
       {"p.toml:1:9: file is for model 'human' but 'pmla' was asked for"}},
  };
}

std::vector<BadCase> ParamCases2() {
  const std::string P = "model = \"pmla\"\n";
  return {
      {"ParamBadModel",
       Param("model = \"robot\"\n"),
       kSimP,
       {"p.toml:1:9: model must be \"pmla\" or \"human\""}},
      {"ParamModelNotString", Param("model = 5\n"), kSimP, {"p.toml:1:9: model must be"}},
      {"ParamBoundsReversed",
       Param(P + "[bounds]\nKr = [5, 1]\n"),
       kSimP,
       {"p.toml:3:6: bounds.Kr"}},
      {"ParamBoundsUnknown",
       Param(P + "[bounds]\nZZ = [5, 10]\n"),
       kSimP,
       {"p.toml:3:1: unknown parameter 'ZZ' in [bounds]"}},
      {"ParamBoundsShape",
       Param(P + "[bounds]\nKr = 5\n"),
       kSimP,
       {"p.toml:3:6: bounds.Kr must be [lower, upper]"}},
      {"ParamBoundsNaN", Param(P + "[bounds]\nKr = [nan, 5]\n"), kSimP, {"p.toml:3:6: bounds.Kr"}},
      {"ParamBoundsNotTable",
       Param(P + "bounds = 3\n"),
       kSimP,
       {"p.toml:2:10: 'bounds' must be a table"}},
      {"ParamHumanGeometry",
       Param("model = \"human\"\nr = 0.3\n"),
       "simulate --model human --depth 20mm --decel 3 --output {o} --params {d}/p.toml",
       {"p.toml:2:5: parameter r = 0.3 m must not exceed the lower arm length"}},
  };
}

}  // namespace

std::vector<BadCase> ParamCases() { return Joined({ParamCases1(), ParamCases2()}); }

INSTANTIATE_TEST_SUITE_P(Battery, BadInput, ::testing::ValuesIn(ParamCases()), CaseName);

}  // namespace hrimpact::badinput
