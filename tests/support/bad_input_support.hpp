// The bad-input battery's shared parts: the valid base files each case breaks once, the
// case type, and the check every case runs (tests/cli/bad_input_*_test.cpp hold the cases
// by input kind).
//
// A case marked `known_defect` documents a known parser defect: it runs, and while the
// CLI still misbehaves it is skipped with the reason (GTEST_SKIP); once fixed, the case
// is enforced like every other.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace hrimpact::badinput {

namespace fs = std::filesystem;
using hrimpact::testing::RunCli;
using hrimpact::testing::Slurp;
using hrimpact::testing::WriteText;

inline std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  if (p == std::string::npos)
    ADD_FAILURE() << "fixture text lacks '" << from << "'";
  else
    s.replace(p, from.size(), to);
  return s;
}

inline std::string ReplaceAll(std::string s, const std::string& from, const std::string& to) {
  for (auto p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

inline std::string Utf16(const std::string& ascii, bool bom) {
  std::string out = bom ? std::string("\xFF\xFE", 2) : std::string();
  for (char c : ascii) {
    out += c;
    out += '\0';
  }
  return out;
}

// ---- Valid base files; each case breaks one thing ------------------------------------

inline const char* const kParams = "model = \"pmla\"\nKr = 6000\n";

// Campaign: line 5 depth (value at col 9), line 6 decel (col 9).
inline const char* const kCampaign =
    "model = \"pmla\"\n"
    "[[experiment]]\n"
    "name = \"h20_a3\"\n"
    "file = \"h20_a3.csv\"\n"
    "depth = 0.02\n"
    "decel = 3.0\n";

// ISO body-model data: line 5 force_qs (col 12), 6 stiffness (col 13), 7 mass (col 8).
inline const char* const kIso =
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
inline const std::string& MeasuredCsv() {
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
inline std::string CsvWithLine(int line, const std::string& text) {
  std::istringstream in(MeasuredCsv());
  std::string out, l;
  for (int n = 1; std::getline(in, l); ++n) out += (n == line ? text : l) + "\n";
  return out;
}
// Line `line` of the CSV.
inline std::string CsvLine(int line) {
  std::istringstream in(MeasuredCsv());
  std::string l;
  for (int n = 1; n <= line; ++n) std::getline(in, l);
  return l;
}
// The CSV with the second cell (the force) of line `line` replaced by `cell`.
inline std::string CsvWithForceCell(int line, const std::string& cell) {
  const std::string l = CsvLine(line);
  const auto a = l.find(','), b = l.find(',', a + 1);
  return CsvWithLine(line, l.substr(0, a + 1) + cell + l.substr(b));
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
inline void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

// Command lines that write an output file.
inline const std::string kSim =
    "simulate --model pmla --depth 20mm --decel 3 --t-end 0.05 --output {o} ";
inline const std::string kSimP = kSim + "--params {d}/p.toml";
inline const std::string kFit = "fit --campaign {d}/c --max-evals 3 --quiet --output {o}";
inline const std::string kFit1 = "fit --campaign {d}/c --max-evals 1 --quiet --output {o}";
const std::string kSweepIso =
    "sweep --model pmla --depth 20mm --decel 3 --t-end 0.05 --quiet --region lower-arm "
    "--iso-data {d}/iso.toml --output {o}";

inline auto Param(std::string text) {
  return [text](const fs::path& d) { WriteText(d / "p.toml", text); };
}
inline auto Campaign(std::string toml, std::function<std::string()> csv = MeasuredCsv) {
  return [toml, csv](const fs::path& d) {
    fs::create_directories(d / "c");
    WriteText(d / "c" / "campaign.toml", toml);
    const std::string c = csv();
    if (c != "<none>") WriteText(d / "c" / "h20_a3.csv", c);
  };
}
inline auto Iso(std::string text) {
  return [text](const fs::path& d) { WriteText(d / "iso.toml", text); };
}
inline void Nothing(const fs::path&) {}

// The cases of several tables, in order.
inline std::vector<BadCase> Joined(std::initializer_list<std::vector<BadCase>> tables) {
  std::vector<BadCase> v;
  for (const auto& t : tables) v.insert(v.end(), t.begin(), t.end());
  return v;
}

// The cases, by input kind (each defined in its tests/cli/bad_input_<kind>_test.cpp).
std::vector<BadCase> ParamCases();
std::vector<BadCase> FlagCases();
std::vector<BadCase> CampaignCases();
std::vector<BadCase> IsoCases();

class BadInput : public ::testing::TestWithParam<BadCase> {};

// Test names in the listing: the case's name.
inline std::string CaseName(const ::testing::TestParamInfo<BadCase>& i) { return i.param.name; }

}  // namespace hrimpact::badinput
