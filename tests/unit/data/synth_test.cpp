// Synthetic campaigns: determinism, grid, marking.
#include "hrimpact/data/synth.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_support.hpp"
#include "hrimpact/data/campaign.hpp"

namespace hrimpact {
namespace {

std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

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

TEST(SynthTest, PaperGridAndNames) {
  SynthOptions o;
  o.params = ModelParams(ModelKind::kPmla);
  o.duration = 0.05;
  const auto e = Synthesize(o);
  ASSERT_EQ(e.size(), 30u);
  EXPECT_EQ(e.front().name, "h5_a1");
  EXPECT_EQ(e.back().name, "h30_a5");
  EXPECT_EQ(e[13].name, "h15_a4");
  o.params = ModelParams(ModelKind::kHuman);
  EXPECT_EQ(Synthesize(o).size(), 15u);
}

TEST(SynthTest, NoiseFreeDataMatchTheModel) {
  SynthOptions o;
  o.params = ModelParams(ModelKind::kPmla);
  o.depths = {0.02};
  o.decels = {3};
  o.noise_force = o.noise_vel = o.noise_disp = 0;
  const auto d = testing::TempDir("synth_clean");
  WriteSynthCampaign(d.string(), o);
  const Campaign c = LoadCampaign(d.string());
  ASSERT_EQ(c.experiments.size(), 1u);
  EXPECT_TRUE(c.synthetic);
  const auto& f = c.experiments[0].Get(Channel::kForce);
  const double peak = *std::max_element(f.begin(), f.end());
  EXPECT_NEAR(peak, 35.656, 0.05);  // docs/model.md §8 (sampled at 1 kHz: within 0.15 %)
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

}  // namespace
}  // namespace hrimpact
