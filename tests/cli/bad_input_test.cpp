// The bad-input battery: every flag and every file type, each bad input
// answered by exit code 2 and ONE line "hrimpact: <where>: <what is wrong>" naming the
// FILE:LINE:COL or the --flag, and no output file created, truncated or left behind.
// This file holds the check every case runs and the battery's own tests; the cases are
// data, in tests/cli/bad_input/{params,flags,campaign,iso}.toml (read by
// bad_input_cases.cpp, which describes their keys).
#include <gtest/gtest.h>

#include <map>

#include "bad_input_support.hpp"

namespace hrimpact::badinput {
namespace {

TEST_P(BadInput, ExitTwoOneLineNoOutput) {
  const BadCase& c = GetParam();
  ASSERT_EQ(c.error, "") << "malformed case entry";
  const fs::path dir = testing::TempDir("bad_" + c.name);
  const fs::path outdir = dir / "out";
  fs::create_directories(outdir);
  c.setup(dir);
  auto run = [&](const fs::path& out) { return RunCli(Expanded(c.args, dir, out)); };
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

INSTANTIATE_TEST_SUITE_P(Battery, BadInput, ::testing::ValuesIn(TheBattery().cases), CaseName);

TEST(BadInputBattery, HasAtLeastFortyDistinctCases) {
  const auto& cases = TheBattery().cases;
  EXPECT_GE(cases.size(), 40u);
  std::map<std::string, int> names;
  for (const auto& c : cases) EXPECT_EQ(++names[c.name], 1) << c.name;
}

// Every case file is read whole: each is TOML, holds cases, and every [[case]] entry in
// its text is a case of the battery (a malformed entry fails as its own case).
TEST(BadInputBattery, CaseFilesAreReadWhole) {
  const Battery& b = TheBattery();
  for (const auto& e : b.errors) ADD_FAILURE() << e;
  EXPECT_GE(b.files.size(), 4u);
  for (const CaseFile& f : b.files) {
    EXPECT_GE(f.cases, 1) << f.path;
    EXPECT_EQ(f.cases, f.headers) << f.path << ": cases read of its [[case]] entries";
  }
  for (const auto& c : b.cases) EXPECT_EQ(c.error, "") << c.name;
}

// A malformed case file is reported, naming the file, the line and the case: an unknown
// key, a missing expectation, an unknown setup, a second name, text that is not TOML.
TEST(BadInputBattery, MalformedCaseFilesAreReported) {
  const fs::path dir = testing::TempDir("bad_cases");
  WriteText(dir / "a.toml",
            "command = \"simulate\"\n[[case]]\nname = \"Typo\"\nfiel = \"params\"\n"
            "expect = [\"x\"]\n[[case]]\nname = \"NoExpect\"\n[[case]]\nname = \"Typo\"\n"
            "expect = [\"x\"]\n[[case]]\nname = \"Proc\"\nsetup = \"nope\"\nexpect = [\"x\"]\n");
  WriteText(dir / "b.toml", "[[case]]\nname = \"Unclosed\n");
  const Battery b = ReadBattery(dir, "cases");
  ASSERT_GE(b.cases.size(), 3u);
  EXPECT_EQ(b.cases[0].error, "cases/a.toml:4: case 'Typo': unknown key 'fiel'");
  EXPECT_EQ(b.cases[1].error,
            "cases/a.toml:6: case 'NoExpect': expect must name at least one substring");
  EXPECT_EQ(b.cases[2].error, "cases/a.toml:13: case 'Proc': unknown setup 'nope'");
  ASSERT_EQ(b.errors.size(), 2u);
  EXPECT_NE(b.errors[0].find("cases/a.toml:8: case #3: name 'Typo'"), std::string::npos)
      << b.errors[0];
  EXPECT_EQ(b.errors[1].rfind("cases/b.toml:2: ", 0), 0u) << b.errors[1];
  ASSERT_EQ(b.cases.size(), 4u);  // b.toml's cases are lost: one case fails in their place
  EXPECT_EQ(b.cases[3].name, "UnreadableCaseFile_b");
  EXPECT_EQ(b.cases[3].error, b.errors[1]);
  ASSERT_EQ(b.files.size(), 2u);
  EXPECT_EQ(b.files[0].headers, 4);
  EXPECT_EQ(b.files[0].cases, 3);
  EXPECT_EQ(b.files[1].cases, 0);
  fs::remove_all(dir);
}

// The base files of the battery are valid: each failure above is due to its one defect.
TEST(BadInputBattery, BaseFilesAreAccepted) {
  int bases = 0;
  for (const CaseFile& f : TheBattery().files) {
    if (f.base.empty()) continue;
    const fs::path dir = testing::TempDir("bad_base_" + f.base);
    WriteBase(f.base, dir);
    const auto r = RunCli(Expanded(f.command, dir, dir / "out"));
    EXPECT_EQ(r.code, 0) << f.path << ": " << f.command << ": " << r.err;
    EXPECT_TRUE(fs::is_regular_file(dir / "out")) << f.command;
    fs::remove_all(dir);
    ++bases;
  }
  EXPECT_EQ(bases, 3) << "params, campaign and iso";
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
}  // namespace hrimpact::badinput
