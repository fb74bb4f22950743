// The bad-input battery's shared parts: the valid base files each case breaks once, the
// case type, and the battery as read from its case files (tests/cli/bad_input/*.toml,
// read by tests/cli/bad_input_cases.cpp; the check every case runs is in
// tests/cli/bad_input_test.cpp).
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
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace hrimpact::badinput {

namespace fs = std::filesystem;
using hrimpact::testing::RunCli;
using hrimpact::testing::Slurp;
using hrimpact::testing::WriteText;

inline std::string ReplaceAll(std::string s, const std::string& from, const std::string& to) {
  for (auto p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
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

// ---- The cases ----------------------------------------------------------------------

struct BadCase {
  std::string name;
  std::function<void(const fs::path& dir)> setup;  ///< writes the case's input files
  std::string args;                                ///< {d}: case folder, {o}: output file
  std::vector<std::string> expect;                 ///< substrings of the message
  std::string known_defect;                        ///< non-empty: skip while it misbehaves
  std::string error;  ///< non-empty: the case file's entry is malformed (the case fails)
};

// Test names in ctest's listing: the case name, not the struct's bytes.
inline void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

// One case file of tests/cli/bad_input/ as read.
struct CaseFile {
  std::string path;     ///< repository-relative, for messages
  std::string base;     ///< the kind of input its cases break ("" for flags only)
  std::string command;  ///< the command of its cases that name none
  int headers = 0;      ///< "[[case]]" lines in its text
  int cases = 0;        ///< cases read from it
};

// The battery as read from tests/cli/bad_input/*.toml (bad_input_cases.cpp): its cases,
// its files, and what could not be read (a missing folder, a file that is not TOML).
struct Battery {
  std::vector<BadCase> cases;
  std::vector<CaseFile> files;
  std::vector<std::string> errors;
};
const Battery& TheBattery();
// The battery of the case files in `dir`, named `label/FILE` in its messages.
Battery ReadBattery(const fs::path& dir, const std::string& label);

// `args` with {d} the case's folder and {o} the output file.
inline std::string Expanded(const std::string& args, const fs::path& dir, const fs::path& out) {
  return ReplaceAll(ReplaceAll(args, "{d}", dir.string()), "{o}", out.string());
}

// Writes the valid base of an input kind ("params", "campaign", "csv", "iso") in `dir`:
// what a case file's cases break, accepted by its command.
void WriteBase(const std::string& kind, const fs::path& dir);

class BadInput : public ::testing::TestWithParam<BadCase> {};

// Test names in the listing: the case's name.
inline std::string CaseName(const ::testing::TestParamInfo<BadCase>& i) { return i.param.name; }

}  // namespace hrimpact::badinput
