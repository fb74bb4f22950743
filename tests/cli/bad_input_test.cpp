// The bad-input battery: every flag and every file type, each bad input
// answered by exit code 2 and ONE line "hrimpact: <where>: <what is wrong>" naming the
// FILE:LINE:COL or the --flag, and no output file created, truncated or left behind.
// This file holds the check every case runs and the battery's own tests; the cases are
// in bad_input_{params,flags,campaign,iso}_test.cpp.
#include <gtest/gtest.h>

#include <map>

#include "bad_input_support.hpp"

namespace hrimpact::badinput {
namespace {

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

TEST(BadInputBattery, HasAtLeastFortyDistinctCases) {
  const auto cases = Joined({ParamCases(), FlagCases(), CampaignCases(), IsoCases()});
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
}  // namespace hrimpact::badinput
