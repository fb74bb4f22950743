// hrimpact synth: byte-identical output for one seed, an existing campaign kept unless --force,
// a failed simulation exit 3.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "cli_support.hpp"

namespace hrimpact {
namespace {

using testing::Slurp;

TEST(SynthTest, SameSeedIsByteIdenticalViaCli) {
  const auto a = testing::TempDir("synth_a"), b = testing::TempDir("synth_b"),
             c = testing::TempDir("synth_c");
  const std::string args =
      "synth --model human --set Kr=8000 --ringing 120,0.05,2 --decels 1,3 --seed 7 --out ";
  ASSERT_EQ(testing::RunCli(args + a.string()).code, 0);
  ASSERT_EQ(testing::RunCli(args + b.string()).code, 0);
  ASSERT_EQ(
      testing::RunCli(
          "synth --model human --set Kr=8000 --ringing 120,0.05,2 --decels 1,3 --seed 8 --out " +
          c.string())
          .code,
      0);
  int files = 0;
  for (const auto& f : std::filesystem::directory_iterator(a)) {
    const auto name = f.path().filename();
    EXPECT_EQ(Slurp(f.path()), Slurp(b / name)) << name;
    if (name != "campaign.toml") EXPECT_NE(Slurp(f.path()), Slurp(c / name)) << name;
    ++files;
  }
  EXPECT_EQ(files, 1 + 3 * 2);
  EXPECT_NE(Slurp(a / "campaign.toml").find("synthetic = true"), std::string::npos);
  EXPECT_NE(Slurp(a / "campaign.toml").find("SYNTHETIC"), std::string::npos);
}

// A campaign in --out (perhaps measured) is not replaced without --force.
TEST(SynthTest, OutRefusesAnExistingCampaignUnlessForce) {
  const auto d = testing::TempDir("synth_force");
  const std::string args = "synth --model pmla --depths 20mm --decels 3 --out " + d.string();
  ASSERT_EQ(testing::RunCli(args).code, 0);
  testing::WriteText(d / "campaign.toml", "# measured\n" + Slurp(d / "campaign.toml"));
  const auto r = testing::RunCli(args + " --seed 9");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("holds a campaign already"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(d / "campaign.toml").rfind("# measured", 0), 0u);
  ASSERT_EQ(testing::RunCli(args + " --seed 9 --force").code, 0);
  EXPECT_EQ(Slurp(d / "campaign.toml").find("# measured"), std::string::npos);
}

// Two runs into one folder at the same time, without --force: exactly one writes the
// campaign, the other is refused (the check and the claim of the folder are one step).
TEST(SynthTest, ConcurrentRunsIntoOneFolderOneSucceeds) {
  const auto d = testing::TempDir("synth_race");
  for (int round = 0; round < 3; ++round) {
    const auto out = d / ("camp" + std::to_string(round));
    const std::string synth = std::string(HRIMPACT_CLI) +
                              " synth --model human --decels 1,2,3,4,5 --rate 5000 "
                              "--duration 2 --out " +
                              out.string() + " --seed ";
    const auto r = testing::RunShell(
        "(" + synth + "1 2>" + (d / "e1").string() + "; echo $? >" + (d / "c1").string() + ") & (" +
        synth + "2 2>" + (d / "e2").string() + "; echo $? >" + (d / "c2").string() + ") & wait");
    const std::string c1 = Slurp(d / "c1"), c2 = Slurp(d / "c2");
    EXPECT_EQ(std::min(c1, c2), "0\n") << c1 << c2;
    EXPECT_EQ(std::max(c1, c2), "2\n") << c1 << c2 << Slurp(d / "e1") << Slurp(d / "e2");
    const std::string err = c1 == "2\n" ? Slurp(d / "e1") : Slurp(d / "e2");
    EXPECT_TRUE(err.find("another synth is writing a campaign there") != std::string::npos ||
                err.find("holds a campaign already") != std::string::npos)
        << err;
    EXPECT_TRUE(std::filesystem::exists(out / "campaign.toml"));
  }
  for (const char* f : {"c1", "c2", "e1", "e2"}) std::filesystem::remove(d / f);
  // No lock file is left beside the folders.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(d)) ++entries;
  EXPECT_EQ(entries, 3);
  std::filesystem::remove_all(d);
}

// A simulation that cannot meet its tolerance is a numerical failure (exit 3, one line naming
// the experiment, the cause and the time), not an internal error; no campaign is written.
TEST(SynthTest, FailedSimulationExitsThreeAndWritesNothing) {
  const auto d = testing::TempDir("synth_fail");
  const auto out = d / "camp";
  const auto r = testing::RunCli(
      "synth --model pmla --set Kr=1e11 --depths 20mm --decels 3 --out " + out.string());
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(r.err.rfind("hrimpact: simulation of h20_a3 failed (too_many_steps): ", 0), 0u)
      << r.err;
  EXPECT_NE(r.err.find("at t = "), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_TRUE(std::filesystem::is_empty(d));  // no temporary folder left either
}

// A relative --out in a removed current folder is bad input (exit 2 naming --out), not an
// internal error.
TEST(SynthTest, OutInARemovedCurrentFolderIsBadInput) {
  const auto d = testing::TempDir("synth_gone_cwd");
  const auto gone = d / "gone";
  std::filesystem::create_directories(gone);
  const auto r = testing::RunShell("cd " + gone.string() + " && rmdir " + gone.string() + " && " +
                                   HRIMPACT_CLI + " synth --model pmla --depths 20mm --decels 3 " +
                                   "--out camp");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("hrimpact: --out camp: cannot make an absolute path (", 0), 0u) << r.err;
  EXPECT_TRUE(std::filesystem::is_empty(d));
  std::filesystem::remove_all(d);
}

}  // namespace
}  // namespace hrimpact
