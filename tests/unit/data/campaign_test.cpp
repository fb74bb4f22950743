// Campaign files: mapping, errors (FILE:LINE:COL), onset alignment.
#include "hrimpact/data/campaign.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "campaign_logs.hpp"
#include "hrimpact/data/synth.hpp"
#include "hrimpact/util/error.hpp"
#include "test_files.hpp"

namespace hrimpact {
namespace {

using testing::ErrorOfLoad;
using testing::LogCsv;
using testing::TempDir;
using testing::WriteText;

TEST(CampaignTest, ChannelMappingScaleSignAndAlignment) {
  const auto d = TempDir("campaign_map");
  WriteText(d / "e1.csv", LogCsv(0.001, true));
  WriteText(d / "campaign.toml", R"(model = "pmla"
[channels]
t = { column = "time_ms", scale = 0.001 }
force = "Fz"
disp = { column = "marker3_z", scale = 0.001, sign = -1 }
[[experiment]]
name = "e1"
file = "e1.csv"
depth = "20mm"
decel = 3
channels = { omega = { column = "gyro", scale = 0.0174532925 } }
)");
  const Campaign c = LoadCampaign(d.string());
  ASSERT_EQ(c.experiments.size(), 1u);
  const Experiment& e = c.experiments[0];
  EXPECT_DOUBLE_EQ(e.robot.depth, 0.02);
  EXPECT_TRUE(e.Has(Channel::kOmega));
  EXPECT_FALSE(e.Has(Channel::kVel));
  EXPECT_NEAR(e.dt, 1e-3, 1e-9);
  // Onset: the last sample before the rise (clock 0.210 s), now t = 0.
  EXPECT_NEAR(e.clock_onset, 0.210, 1e-9);
  EXPECT_DOUBLE_EQ(e.t[e.onset], 0.0);
  // disp mapped mm-up -> m-down, baseline (1.0 m marker offset) removed.
  const std::size_t k = e.onset + 50;  // tau = 49.5 ms
  EXPECT_NEAR(e.Get(Channel::kDisp)[k], 0.5 * 0.0495, 1e-6);
  EXPECT_NEAR(e.Get(Channel::kOmega)[k], 0.0495, 1e-4);
}

TEST(CampaignTest, ErrorsNameFileLineColumn) {
  const auto d = TempDir("campaign_err");
  auto write_toml = [&](const std::string& extra) {
    WriteText(d / "campaign.toml",
              "model = \"pmla\"\n[[experiment]]\nname = \"e1\"\nfile = \"e1.csv\"\n"
              "depth = 0.02\ndecel = 3\n" +
                  extra);
  };
  write_toml("");
  const std::pair<const char*, const char*> csv_cases[] = {
      {"t,force\n0,0\n0.001,0\n0.002,x1\n", "e1.csv:4:7: non-numeric cell 'x1' in column 'force'"},
      {"t,force\n0,0\n0.001,0\n0.001,1\n", "e1.csv:4:1: time not strictly increasing"},
      {"t,force\n0,0\n0.001,0\n0.002,0\n0.003,0\n", "e1.csv:1:3: no onset found"},
      {"t,Fz\n0,0\n0.001,0\n0.002,0\n", "e1.csv:1:1: missing column 'force'"},
      {"", "e1.csv:1:1: empty file"}};
  std::string e;
  for (const auto& [csv, says] : csv_cases) {
    WriteText(d / "e1.csv", csv);
    e = ErrorOfLoad(d.string());
    EXPECT_NE(e.find(says), std::string::npos) << e;
  }
  write_toml("colour = 3\n");
  e = ErrorOfLoad(d.string());
  EXPECT_NE(e.find("campaign.toml:7:1: unknown experiment key 'colour'"), std::string::npos) << e;
  WriteText(d / "campaign.toml", "model = \"pmla\"\n[[experiment]\n");
  e = ErrorOfLoad(d.string());
  EXPECT_NE(e.find("campaign.toml:2:"), std::string::npos) << e;
}

// A misspelt table or key would be ignored (kN read as N): each is an error naming its place.
TEST(CampaignTest, UnknownKeysAndTablesAreErrors) {
  const auto d = TempDir("campaign_typo");
  WriteText(d / "e1.csv", LogCsv());
  const std::string exp = "[[experiment]]\nname = \"e1\"\ndepth = 0.02\ndecel = 3\n";
  auto err = [&](const std::string& toml) {
    WriteText(d / "campaign.toml", toml);
    return ErrorOfLoad(d.string());
  };
  std::string e =
      err("model = \"pmla\"\n[chanels]\nforce = { column = \"Fz\", scale = 1000 }\n" + exp);
  EXPECT_NE(e.find("campaign.toml:2:2: unknown table 'chanels'"), std::string::npos) << e;
  e = err("model = \"pmla\"\nsynthetc = true\n" + exp);
  EXPECT_NE(e.find("campaign.toml:2:1: unknown key 'synthetc'"), std::string::npos) << e;
  e = err("model = \"pmla\"\n" + exp + "chanels = { force = \"Fz\" }\n");
  EXPECT_NE(e.find("campaign.toml:6:1: unknown experiment key 'chanels'"), std::string::npos) << e;
  // A note is one value; free-form tables go in meta.
  e = err("model = \"pmla\"\n" + exp + "note = { by = \"me\" }\n");
  EXPECT_NE(e.find("campaign.toml:6:8: note must be a single value (free-form data go in meta"),
            std::string::npos)
      << e;
  e =
      err("model = \"pmla\"\n[channels]\nforce = \"Fz\"\nt = { column = \"time_ms\", scale = 0.001 "
          "}\n" +
          exp + "note = \"second trial\"\ntrial = 2\n");
  EXPECT_EQ(e, "");
  // Free-form data in [meta] and an experiment's meta stay allowed.
  e =
      err("model = \"pmla\"\n[meta]\nrig = { site = \"lab\" }\n[channels]\nforce = \"Fz\"\n"
          "t = { column = \"time_ms\", scale = 0.001 }\n" +
          exp + "meta = { n = 1 }\n");
  EXPECT_EQ(e, "");
}

// Random pre-trigger offsets (any sub-sample phase): the detected onset is within one
// sample of the true contact, for both models, with noise.
TEST(CampaignTest, AlignmentRecoversContactWithinOneSample) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> pre(0.005, 0.2);
  for (int trial = 0; trial < 6; ++trial) {
    SynthOptions o;
    o.params = ModelParams(trial % 2 ? ModelKind::kHuman : ModelKind::kPmla);
    o.depths = {trial % 2 ? 0.01 : 0.005};
    o.decels = {1, 5};
    o.pre_trigger = pre(rng);
    o.duration = 0.15;
    o.seed = rng();
    const auto d = TempDir("align" + std::to_string(trial));
    ASSERT_TRUE(WriteSynthCampaign(d.string(), o).ok());
    const Campaign c = LoadCampaign(d.string());
    const auto exps = Synthesize(o).experiments;
    ASSERT_EQ(c.experiments.size(), exps.size());
    for (std::size_t i = 0; i < exps.size(); ++i) {
      const Experiment& e = c.experiments[i];
      EXPECT_LE(std::abs(e.clock_onset - exps[i].contact_time), e.dt * (1 + 1e-9))
          << e.name << " pre-trigger " << o.pre_trigger;
      EXPECT_DOUBLE_EQ(e.t[e.onset], 0.0);
    }
  }
}

TEST(CampaignTest, ZeroPhaseLowPassKeepsSlowSignalsAndRemovesFastOnes) {
  const double fs = 1000;
  std::vector<double> slow(1000), fast(1000);
  for (int i = 0; i < 1000; ++i) {
    slow[i] = std::sin(2 * M_PI * 5 * i / fs);
    fast[i] = std::sin(2 * M_PI * 200 * i / fs);
  }
  const auto ys = LowPassZeroPhase(slow, fs, 50), yf = LowPassZeroPhase(fast, fs, 50);
  double es = 0, ef = 0;
  for (int i = 100; i < 900; ++i) {
    es = std::max(es, std::abs(ys[i] - slow[i]));  // no phase lag
    ef = std::max(ef, std::abs(yf[i]));
  }
  EXPECT_LT(es, 0.01);
  EXPECT_LT(ef, 0.01);
}

}  // namespace
}  // namespace hrimpact
