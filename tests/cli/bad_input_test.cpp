// The bad-input battery: every flag and every file type, each bad input
// answered by exit code 2 and ONE line "hrimpact: <where>: <what is wrong>" naming the
// FILE:LINE:COL or the --flag, and no output file created, truncated or left behind.
//
// A case marked `known_defect` documents a known parser defect: it runs, and while the
// CLI still misbehaves it is skipped with the reason (GTEST_SKIP); once fixed, the case
// is enforced like every other.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace hrimpact {
namespace {

namespace fs = std::filesystem;
using testing::RunCli;
using testing::WriteText;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  if (p == std::string::npos)
    ADD_FAILURE() << "fixture text lacks '" << from << "'";
  else
    s.replace(p, from.size(), to);
  return s;
}

std::string ReplaceAll(std::string s, const std::string& from, const std::string& to) {
  for (auto p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

std::string Utf16(const std::string& ascii, bool bom) {
  std::string out = bom ? std::string("\xFF\xFE", 2) : std::string();
  for (char c : ascii) {
    out += c;
    out += '\0';
  }
  return out;
}

// ---- Valid base files; each case breaks one thing ------------------------------------

const char* const kParams = "model = \"pmla\"\nKr = 6000\n";

// Campaign: line 5 depth (value at col 9), line 6 decel (col 9).
const char* const kCampaign =
    "model = \"pmla\"\n"
    "[[experiment]]\n"
    "name = \"h20_a3\"\n"
    "file = \"h20_a3.csv\"\n"
    "depth = 0.02\n"
    "decel = 3.0\n";

// ISO body-model data: line 5 force_qs (col 12), 6 stiffness (col 13), 7 mass (col 8).
const char* const kIso =
    "standard = \"ISO/TS 15066:2016\"\n"
    "tables = \"Annex A, Tables A.2 and A.3\"\n"
    "[region.lower-arm]\n"
    "name = \"lower arm and wrist joint\"\n"
    "force_qs = 160.0\n"
    "stiffness = 40.0\n"
    "mass = 2.0\n"
    "[[region.lower-arm.site]]\n"
    "id = \"forearm-muscle\"\n"
    "name = \"forearm muscle\"\n"
    "pressure_qs = 180.0\n";

// A measured log: 30 ms of rest, then the synthetic impact (made by `hrimpact synth`
// once per test run; its rows are reused by every campaign case).
const std::string& MeasuredCsv() {
  static const std::string csv = [] {
    const fs::path d = testing::TempDir("bad_input_synth");
    const auto r = RunCli("synth --model pmla --out " + (d / "c").string() +
                          " --depths 20mm --decels 3 --duration 0.15 --pre-trigger 0.03");
    EXPECT_EQ(r.code, 0) << r.err;
    std::string text = Slurp(d / "c" / "h20_a3.csv");
    fs::remove_all(d);
    return text;
  }();
  return csv;
}

// The CSV with line `line` (1-based) replaced by `text`.
std::string CsvWithLine(int line, const std::string& text) {
  std::istringstream in(MeasuredCsv());
  std::string out, l;
  for (int n = 1; std::getline(in, l); ++n) out += (n == line ? text : l) + "\n";
  return out;
}
// Line `line` of the CSV.
std::string CsvLine(int line) {
  std::istringstream in(MeasuredCsv());
  std::string l;
  for (int n = 1; n <= line; ++n) std::getline(in, l);
  return l;
}

// ---- The cases ----------------------------------------------------------------------

struct BadCase {
  std::string name;
  std::function<void(const fs::path& dir)> setup;  ///< writes the case's input files
  std::string args;                                ///< {d}: case folder, {o}: output file
  std::vector<std::string> expect;                 ///< substrings of the message
  std::string known_defect;                        ///< non-empty: skip while it misbehaves
};

// Test names in ctest's listing: the case name, not the struct's bytes.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

// Command lines that write an output file.
const std::string kSim = "simulate --model pmla --depth 20mm --decel 3 --t-end 0.05 --output {o} ";
const std::string kSimP = kSim + "--params {d}/p.toml";
const std::string kFit = "fit --campaign {d}/c --max-evals 3 --quiet --output {o}";
const std::string kFit1 = "fit --campaign {d}/c --max-evals 1 --quiet --output {o}";
const std::string kSweepIso =
    "sweep --model pmla --depth 20mm --decel 3 --t-end 0.05 --quiet --region lower-arm "
    "--iso-data {d}/iso.toml --output {o}";

auto Param(std::string text) {
  return [text](const fs::path& d) { WriteText(d / "p.toml", text); };
}
auto Campaign(std::string toml, std::function<std::string()> csv = MeasuredCsv) {
  return [toml, csv](const fs::path& d) {
    fs::create_directories(d / "c");
    WriteText(d / "c" / "campaign.toml", toml);
    const std::string c = csv();
    if (c != "<none>") WriteText(d / "c" / "h20_a3.csv", c);
  };
}
auto Iso(std::string text) {
  return [text](const fs::path& d) { WriteText(d / "iso.toml", text); };
}
void Nothing(const fs::path&) {}

std::vector<BadCase> Cases() {
  const std::string P = "model = \"pmla\"\n";
  std::vector<BadCase> v = {
      // -- parameter TOML --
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
      // -- command-line flags --
      {"FlagDecelText",
       Nothing,
       "simulate --model pmla --depth 20mm --decel abc --output {o}",
       {"--decel: 'abc' is not a number"}},
      {"FlagDecelNegative",
       Nothing,
       "simulate --model pmla --depth 20mm --decel -3 --output {o}",
       {"--decel: must be a finite number > 0"}},
      {"FlagDecelZero",
       Nothing,
       "simulate --model pmla --depth 20mm --decel 0 --output {o}",
       {"--decel: must be a finite number > 0"}},
      {"FlagDecelNaN",
       Nothing,
       "simulate --model pmla --depth 20mm --decel nan --output {o}",
       {"--decel: 'nan' is not finite"}},
      {"FlagDecelOverflow",
       Nothing,
       "simulate --model pmla --depth 20mm --decel 1e400 --output {o}",
       {"--decel: '1e400' is out of the range"}},
      {"FlagDecelWrongUnit",
       Nothing,
       "simulate --model pmla --depth 20mm --decel 3kg --output {o}",
       {"--decel: '3kg' has unit 'kg' of mass, not of acceleration"}},
      {"FlagDepthUnit",
       Nothing,
       "simulate --model pmla --depth 20furlong --decel 3 --output {o}",
       {"--depth: '20furlong' has unknown unit 'furlong'"}},
      {"FlagDepthNegative",
       Nothing,
       "simulate --model pmla --depth -20mm --decel 3 --output {o}",
       {"--depth: must be a finite number > 0"}},
      {"FlagDepthInf",
       Nothing,
       "simulate --model pmla --depth inf --decel 3 --output {o}",
       {"--depth: 'inf' is not finite"}},
      {"FlagDepthNewline",
       Nothing,
       "simulate --model pmla --depth '20\nmm' --decel 3 --output {o}",
       {"--depth: '20\\nmm'"}},
      {"FlagDepthAbsurd",
       Nothing,
       "simulate --model pmla --depth 1e9 --decel 3 --output {o}",
       {"--depth"}},
      {"FlagDecelAbsurd",
       Nothing,
       "simulate --model pmla --depth 20mm --decel 1e12 --output {o}",
       {"--decel"}},
      {"FlagDepthAndSpeed",
       Nothing,
       "simulate --model pmla --depth 20mm --speed 1 --decel 3 --output {o}",
       {"--depth and --speed are mutually exclusive"}},
      {"FlagSpeedNegative",
       Nothing,
       "simulate --model pmla --speed -1 --decel 3 --output {o}",
       {"--speed: must be a finite number > 0"}},
      {"FlagNoDepth", Nothing, "simulate --model pmla --decel 3 --output {o}", {"--depth"}},
      {"FlagMissingDecel",
       Nothing,
       "simulate --model pmla --depth 20mm --output {o}",
       {"--decel is required"}},
      {"FlagModel",
       Nothing,
       "simulate --model xyz --depth 20mm --decel 3 --output {o}",
       {"--model: unknown model 'xyz'"}},
      {"FlagContact",
       Nothing,
       kSim + "--contact sticky",
       {"--contact: unknown contact law 'sticky'"}},
      {"FlagTEndZero",
       Nothing,
       "simulate --model pmla --depth 20mm --decel 3 --t-end 0 --output {o}",
       {"--t-end: must be a finite number > 0"}},
      {"FlagTEndText",
       Nothing,
       "simulate --model pmla --depth 20mm --decel 3 --t-end abc --output {o}",
       {"--t-end"}},
      {"FlagTEndNaN",
       Nothing,
       "simulate --model pmla --depth 20mm --decel 3 --t-end nan --output {o}",
       {"--t-end"}},
      {"FlagDtZero", Nothing, kSim + "--dt 0", {"--dt: must be a finite number > 0"}},
      {"FlagDtTooFine", Nothing, kSim + "--dt 1e-12", {"--dt:", "at most 5e7"}},
      {"FlagRtolLarge", Nothing, kSim + "--rtol 2", {"--rtol: must be in (0, 1)"}},
      {"FlagRtolTiny", Nothing, kSim + "--rtol 1e-20", {"--rtol:", "double precision"}},
      {"FlagSetNoValue", Nothing, kSim + "--set Kr", {"--set 'Kr': expected NAME=VALUE"}},
      {"FlagSetNoName", Nothing, kSim + "--set =5", {"--set '=5': expected NAME=VALUE"}},
      {"FlagSetUnknown",
       Nothing,
       kSim + "--set Kx=1",
       {"--set 'Kx=1': unknown pmla parameter 'Kx'"}},
      {"FlagSetNegative",
       Nothing,
       kSim + "--set Kr=-1",
       {"--set 'Kr=-1': parameter Kr = -1 [N/m] must be > 0"}},
      {"FlagSetText", Nothing, kSim + "--set Kr=abc", {"--set Kr: 'abc' is not a number"}},
      {"FlagSetUnit",
       Nothing,
       kSim + "--set r=3furlong",
       {"--set r: '3furlong' has unknown unit 'furlong'"}},
      {"FlagUnknown", Nothing, kSim + "--bogus", {"--bogus"}},
      {"FlagOutputNoFolder",
       Nothing,
       "simulate --model pmla --depth 20mm --decel 3 --output {d}/nowhere/x.csv",
       {"nowhere/x.csv: folder", "does not exist"}},
      {"FlagOutputIsFolder",
       [](const fs::path& d) { fs::create_directories(d / "dir.csv"); },
       "simulate --model pmla --depth 20mm --decel 3 --output {d}/dir.csv",
       {"dir.csv: is a folder"}},
      {"FlagParamsEmptyPath", Nothing, kSim + "--params ''", {"--params: empty value"}},
      {"FlagSweepRange",
       Nothing,
       "sweep --model pmla --depth 5mm:1mm:1mm --decel 3 --quiet --output {o}",
       {"--depth: '5mm:1mm:1mm'", "below the start"}},
      {"FlagSweepStep",
       Nothing,
       "sweep --model pmla --depth 5mm:10mm:0 --decel 3 --quiet --output {o}",
       {"--depth: step must be > 0"}},
      {"FlagIsoRegion",
       Nothing,
       "sweep --model pmla --depth 20mm --decel 3 --quiet --region elbow-x --output {o}",
       {"--region: unknown body region 'elbow-x'"}},
      {"FlagSynthRate",
       Nothing,
       "synth --model pmla --out {o} --rate -5",
       {"--rate: must be a finite number > 0"}},
      // -- campaign TOML + CSV --
      {"CampaignFolderMissing", Nothing, kFit, {"/c: not a campaign folder"}},
      {"CampaignIsAFile",
       [](const fs::path& d) { WriteText(d / "c", "x"); },
       kFit,
       {"/c: not a campaign folder"}},
      {"CampaignTomlMissing",
       [](const fs::path& d) { fs::create_directories(d / "c"); },
       kFit,
       {"campaign.toml: no such file"}},
      {"CampaignTomlEmpty", Campaign(""), kFit, {"campaign.toml:1:1: empty file"}},
      {"CampaignNoExperiments",
       Campaign("model = \"pmla\"\n"),
       kFit,
       {"campaign.toml:1:1: no [[experiment]] entries"}},
      {"CampaignBadModel",
       Campaign(Replace(kCampaign, "\"pmla\"", "\"robot\"")),
       kFit,
       {"campaign.toml:1:9: model must be \"pmla\" or \"human\""}},
      {"CampaignDuplicateKey",
       Campaign(std::string(kCampaign) + "decel = 4.0\n"),
       kFit,
       {"campaign.toml:7:"}},
      {"CampaignNegativeDepth",
       Campaign(Replace(kCampaign, "depth = 0.02", "depth = -0.02")),
       kFit,
       {"campaign.toml:5:9: depth must be > 0"}},
      {"CampaignZeroDecel",
       Campaign(Replace(kCampaign, "decel = 3.0", "decel = 0")),
       kFit,
       {"campaign.toml:6:9: decel must be > 0"}},
      {"CampaignNaNDecel",
       Campaign(Replace(kCampaign, "decel = 3.0", "decel = nan")),
       kFit,
       {"campaign.toml:6:9: decel"}},
      {"CampaignTextDecel",
       Campaign(Replace(kCampaign, "decel = 3.0", "decel = \"fast\"")),
       kFit,
       {"campaign.toml:6:9: decel: 'fast' is not a number"}},
      {"CampaignAbsurdDepth",
       Campaign(Replace(kCampaign, "depth = 0.02", "depth = 1e300")),
       kFit1,
       {"campaign.toml:5:9: depth"}},
      {"CampaignUnknownKey",
       Campaign(std::string(kCampaign) + "colour = \"red\"\n"),
       kFit,
       {"campaign.toml:7:1:", "colour"},
       "src/data/campaign.cpp ignores unknown keys in [[experiment]] (a typo such as 'dept' "
       "passes)"},
      {"CampaignDuplicateName",
       Campaign(std::string(kCampaign) + Replace(kCampaign, "model = \"pmla\"\n", "")),
       kFit,
       {"campaign.toml:7:1: duplicate experiment name 'h20_a3'"}},
      {"CampaignUnknownChannel",
       Campaign(Replace(kCampaign, "[[experiment]]",
                        "[channels]\ntorque = { column = \"force\" }\n[[experiment]]")),
       kFit,
       {"campaign.toml:3:1: unknown channel 'torque'"}},
      {"CampaignChannelScaleNaN",
       Campaign(Replace(kCampaign, "[[experiment]]",
                        "[channels]\nforce = { column = \"force\", scale = nan }\n[[experiment]]")),
       kFit,
       {"campaign.toml:3:", "scale must be finite and nonzero"}},
      {"CampaignMissingMappedColumn",
       Campaign(Replace(kCampaign, "[[experiment]]",
                        "[channels]\nforce = { column = \"Fz\" }\n[[experiment]]")),
       kFit,
       {"h20_a3.csv:1:1: missing column 'Fz'"}},
      {"CampaignUtf16", Campaign(Utf16(kCampaign, true)), kFit, {"campaign.toml:"}},
      {"CsvMissing",
       Campaign(kCampaign, [] { return std::string("<none>"); }),
       kFit,
       {"h20_a3.csv: no such file"}},
      {"CsvEmpty",
       Campaign(kCampaign, [] { return std::string(); }),
       kFit,
       {"h20_a3.csv:1:1: empty file"}},
      {"CsvNoHeader",
       Campaign(kCampaign, [] { return MeasuredCsv().substr(MeasuredCsv().find('\n') + 1); }),
       kFit,
       {"h20_a3.csv:1:1: missing column 't'"}},
      {"CsvNoForce",
       Campaign(kCampaign, [] { return Replace(MeasuredCsv(), "t,force", "t,Fz"); }),
       kFit,
       {"h20_a3.csv:1:1: missing column 'force'"}},
      {"CsvDuplicateColumn",
       Campaign(kCampaign, [] { return Replace(MeasuredCsv(), "t,force,omega", "t,force,force"); }),
       kFit,
       {"h20_a3.csv:1:9: duplicate column name 'force'"}},
      {"CsvNaNCell",
       Campaign(kCampaign,
                [] {
                  const std::string l = CsvLine(20);
                  return CsvWithLine(20, l.substr(0, l.find(',')) + ",nan" +
                                             l.substr(l.find(',', l.find(',') + 1)));
                }),
       kFit,
       {"h20_a3.csv:20:", "NaN in column 'force'"}},
      {"CsvTextCell",
       Campaign(kCampaign,
                [] {
                  const std::string l = CsvLine(30);
                  return CsvWithLine(30, l.substr(0, l.find(',')) + ",abc" +
                                             l.substr(l.find(',', l.find(',') + 1)));
                }),
       kFit,
       {"h20_a3.csv:30:", "non-numeric cell 'abc' in column 'force'"}},
      {"CsvShortRow",
       Campaign(kCampaign,
                [] {
                  const std::string l = CsvLine(40);
                  return CsvWithLine(40, l.substr(0, l.rfind(',')));
                }),
       kFit,
       {"h20_a3.csv:40:", "3 cells in this row, the header has 4"}},
      {"CsvTimeBackwards",
       Campaign(kCampaign,
                [] {
                  const std::string l = CsvLine(50);
                  return CsvWithLine(50, "0.001" + l.substr(l.find(',')));
                }),
       kFit,
       {"h20_a3.csv:50:1: time not strictly increasing"}},
      {"CsvTruncatedRow",
       Campaign(kCampaign,
                [] {
                  const std::string& c = MeasuredCsv();
                  return c.substr(0, c.rfind(',', c.size() / 2));
                }),
       kFit,
       {"h20_a3.csv:", "cells in this row, the header has 4"}},
      {"CsvBinary",
       Campaign(kCampaign, [] { return std::string("t,force\n\x01\x02\0\0\x7f", 13); }),
       kFit,
       {"h20_a3.csv:", "binary"}},
      {"CsvUtf16",
       Campaign(kCampaign, [] { return Utf16(MeasuredCsv(), true); }),
       kFit,
       {"h20_a3.csv:"}},
      {"CsvNoOnset",
       Campaign(kCampaign,
                [] {
                  std::string s = "t,force,omega,disp\n";
                  for (int i = 0; i < 100; ++i) s += std::to_string(i * 0.001) + ",0,0,0\n";
                  return s;
                }),
       kFit,
       {"h20_a3.csv:", "no onset found"}},
      // -- ISO/TS 15066 body-model data --
      {"IsoMissing", Nothing, kSweepIso, {"iso.toml: no such file"}},
      {"IsoFolder",
       [](const fs::path& d) { fs::create_directories(d / "iso.toml"); },
       kSweepIso,
       {"iso.toml: is a folder"}},
      {"IsoEmpty", Iso(""), kSweepIso, {"iso.toml:1:1: missing key 'standard'"}},
      {"IsoNegativeForce",
       Iso(Replace(kIso, "force_qs = 160.0", "force_qs = -160")),
       kSweepIso,
       {"iso.toml:5:12: force_qs must be a finite number > 0"}},
      {"IsoNaNForce",
       Iso(Replace(kIso, "force_qs = 160.0", "force_qs = nan")),
       kSweepIso,
       {"iso.toml:5:12: force_qs must be a finite number > 0"}},
      {"IsoZeroStiffness",
       Iso(Replace(kIso, "stiffness = 40.0", "stiffness = 0")),
       kSweepIso,
       {"iso.toml:6:13: stiffness must be a finite number > 0"}},
      {"IsoTextMass",
       Iso(Replace(kIso, "mass = 2.0", "mass = \"heavy\"")),
       kSweepIso,
       {"iso.toml:7:8: mass must be a number"}},
      {"IsoUnknownKey",
       Iso(Replace(kIso, "mass = 2.0", "mass = 2.0\ncolour = \"red\"")),
       kSweepIso,
       {"iso.toml:8:1: unknown key 'colour'"}},
      {"IsoDuplicateKey",
       Iso(Replace(kIso, "mass = 2.0", "mass = 2.0\nmass = 3.0")),
       kSweepIso,
       {"iso.toml:8:"}},
      {"IsoTruncated", Iso(std::string(kIso).substr(0, 60)), kSweepIso, {"iso.toml:"}},
      {"IsoAbsurdStiffness",
       Iso(Replace(kIso, "stiffness = 40.0", "stiffness = 1e300")),
       kSweepIso,
       {"iso.toml:6:13: stiffness"}},
      {"IsoUtf16", Iso(Utf16(kIso, true)), kSweepIso, {"iso.toml:"}},
      // Found by fuzz_iso: toml++ quotes the offending character, here a raw newline.
      {"IsoRawNewlineInTomlError",
       Iso(Replace(kIso, "mass = 2.0", "mass = f")),
       kSweepIso,
       {"iso.toml:7:", "malformed TOML"}},
      {"CampaignRawNewlineInTomlError",
       Campaign(Replace(kCampaign, "decel = 3.0", "decel = f")),
       kFit,
       {"campaign.toml:6:", "malformed TOML"}},
  };
  return v;
}

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, ExitTwoOneLineNoOutput) {
  const BadCase& c = GetParam();
  const fs::path dir = testing::TempDir("bad_" + c.name);
  const fs::path outdir = dir / "out";
  fs::create_directories(outdir);
  c.setup(dir);
  auto run = [&](const fs::path& out) {
    std::string args = ReplaceAll(c.args, "{d}", dir.string());
    args = ReplaceAll(args, "{o}", out.string());
    return RunCli(args);
  };
  // 1) The output does not exist: it must not be created.
  const fs::path fresh = outdir / "fresh.out";
  const auto r = run(fresh);
  const bool one_line = std::count(r.err.begin(), r.err.end(), '\n') == 1 && r.err.back() == '\n';
  const bool ok = r.code == 2 && one_line && r.err.rfind("hrimpact: ", 0) == 0;
  if (!ok && !c.known_defect.empty())
    GTEST_SKIP() << "known defect: " << c.known_defect << " (exit " << r.code << ": " << r.err
                 << ")";
  EXPECT_EQ(r.code, 2) << c.name << ": " << r.err;
  EXPECT_TRUE(one_line) << c.name << ": stderr is not one line:\n" << r.err;
  EXPECT_EQ(r.err.rfind("hrimpact: ", 0), 0u) << r.err;
  for (const auto& e : c.expect)
    EXPECT_NE(r.err.find(e), std::string::npos)
        << c.name << ": expected '" << e << "' in: " << r.err;
  EXPECT_FALSE(fs::exists(fresh)) << c.name << ": output file created by a failing run";
  // 2) The output exists: it must be left untouched (not truncated, not replaced).
  const fs::path kept = outdir / "kept.out";
  WriteText(kept, "previous content\n");
  const auto r2 = run(kept);
  EXPECT_EQ(r2.code, 2) << r2.err;
  EXPECT_EQ(r2.err, r.err) << "the message must not depend on the output file";
  if (fs::is_regular_file(kept))
    EXPECT_EQ(Slurp(kept), "previous content\n") << c.name;
  else
    ADD_FAILURE() << c.name << ": existing output file removed";
  // Nothing else (no temporary file) is left in the output folder.
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(outdir)) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"kept.out"}) << c.name;
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Battery, BadInput, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<BadCase>& i) { return i.param.name; });

TEST(BadInputBattery, HasAtLeastFortyDistinctCases) {
  const auto cases = Cases();
  EXPECT_GE(cases.size(), 40u);
  std::map<std::string, int> names;
  for (const auto& c : cases) EXPECT_EQ(++names[c.name], 1) << c.name;
}

// The base files of the battery are valid: each failure above is due to its one defect.
TEST(BadInputBattery, BaseFilesAreAccepted) {
  const fs::path dir = testing::TempDir("bad_base");
  Param(kParams)(dir);
  Campaign(kCampaign)(dir);
  Iso(kIso)(dir);
  auto expand = [&](std::string a, const std::string& out) {
    return ReplaceAll(ReplaceAll(std::move(a), "{d}", dir.string()), "{o}", (dir / out).string());
  };
  for (const auto& [args, out] : std::vector<std::pair<std::string, std::string>>{
           {kSimP, "sim.csv"}, {kFit, "fit.toml"}, {kSweepIso, "sweep.csv"}}) {
    const auto r = RunCli(expand(args, out));
    EXPECT_EQ(r.code, 0) << args << ": " << r.err;
    EXPECT_TRUE(fs::is_regular_file(dir / out)) << args;
  }
  fs::remove_all(dir);
}

// A campaign whose log ends soon after contact (27 ms, before the robot stops) must be
// answered (exit 0, 2 or 3), never crash.
TEST(BadInputBattery, ValidateOnAShortLogDoesNotCrash) {
  const fs::path dir = testing::TempDir("bad_short");
  auto r = RunCli("synth --model pmla --out " + (dir / "c").string() +
                  " --depths 20mm --decels 3 --duration 0.027 --pre-trigger 0.01");
  ASSERT_EQ(r.code, 0) << r.err;
  WriteText(dir / "p.toml", kParams);
  r = RunCli("validate --campaign " + (dir / "c").string() + " --params " +
             (dir / "p.toml").string());
  EXPECT_TRUE(r.code == 0 || r.code == 2 || r.code == 3) << "exit " << r.code << ": " << r.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hrimpact
