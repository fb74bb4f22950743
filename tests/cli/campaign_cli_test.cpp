// Campaigns through the CLI: plausibility warnings on stderr, bad files exit 2 with one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "campaign_logs.hpp"
#include "cli_support.hpp"
#include "hrimpact/data/campaign.hpp"
#include "hrimpact/data/synth.hpp"

namespace hrimpact {
namespace {

using testing::ErrorOfLoad;
using testing::LogCsv;
using testing::RunCli;
using testing::TempDir;
using testing::WriteText;

// Plausibility of the measured force and sample rate: warnings naming the file.
TEST(CampaignTest, ImplausibleScalesSignsAndRatesWarn) {
  const auto d = TempDir("campaign_plaus");
  WriteText(d / "e1.csv", LogCsv());
  auto warnings = [&](const std::string& channels) {
    WriteText(d / "campaign.toml",
              "model = \"pmla\"\n[channels]\n" + channels +
                  "\n[[experiment]]\nname = \"e1\"\ndepth = 0.02\ndecel = 3\n");
    std::string all;
    for (const auto& w : LoadCampaign(d.string()).warnings) all += w + "\n";
    return all;
  };
  const std::string ms = "t = { column = \"time_ms\", scale = 0.001 }\n";
  EXPECT_EQ(warnings(ms + "force = \"Fz\""), "");
  std::string w = warnings(ms + "force = { column = \"Fz\", scale = 0.001 }");
  EXPECT_NE(w.find("e1.csv:1:9: peak force 0.1558 N is below 1 N"), std::string::npos) << w;
  w = warnings(ms + "force = { column = \"Fz\", scale = 1000 }");
  EXPECT_NE(w.find("peak force 1.558e+05 N is above 5000 N"), std::string::npos) << w;
  // A negated force: no onset on this noise-free log, and the error says why.
  WriteText(d / "campaign.toml", "model = \"pmla\"\n[channels]\n" + ms +
                                     "force = { column = \"Fz\", scale = -1000 }\n"
                                     "[[experiment]]\nname = \"e1\"\ndepth = 0.02\ndecel = 3\n");
  w = ErrorOfLoad(d.string());
  EXPECT_NE(w.find("a sign error in the channel mapping?"), std::string::npos) << w;
  // With sensor noise the onset is found on the noise; the sign error is a warning.
  {
    SynthOptions o;
    o.depths = {0.02};
    o.decels = {3};
    const auto n = TempDir("campaign_sign");
    ASSERT_TRUE(WriteSynthCampaign(n.string(), o).ok());
    std::string toml;
    {
      std::ifstream in(n / "campaign.toml");
      std::stringstream ss;
      ss << in.rdbuf();
      toml = ss.str();
    }
    WriteText(n / "campaign.toml",
              toml.replace(toml.find("[meta]"), 6,
                           "[channels]\nforce = { column = \"force\", sign = -1 }\n[meta]"));
    std::string all;
    for (const auto& x : LoadCampaign(n.string()).warnings) all += x;
    EXPECT_NE(all.find("a sign error in the channel mapping?"), std::string::npos) << all;
  }
  w = warnings("t = { column = \"time_ms\", scale = 0.01 }\nforce = \"Fz\"");
  EXPECT_NE(w.find("e1.csv: sample rate 100 Hz is below 200 Hz"), std::string::npos) << w;
  // The CLI prints them on stderr and goes on.
  WriteText(d / "campaign.toml", "model = \"pmla\"\n[channels]\n" + ms +
                                     "force = { column = \"Fz\", scale = 0.001 }\n"
                                     "[[experiment]]\nname = \"e1\"\ndepth = 0.02\ndecel = 3\n");
  WriteText(d / "p.toml", "model = \"pmla\"\n");
  const auto r =
      RunCli("validate --json --campaign " + d.string() + " --params " + (d / "p.toml").string());
  EXPECT_NE(r.err.find("hrimpact: warning: "), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("is below 1 N"), std::string::npos) << r.out;
}

TEST(CampaignTest, CliExitsTwoWithOneLineMessage) {
  const auto d = TempDir("campaign_cli");
  WriteText(d / "campaign.toml",
            "model = \"pmla\"\n[[experiment]]\nname = \"e1\"\ndepth = 0.02\ndecel = 3\n");
  WriteText(d / "e1.csv", "t,force\n0,0\n0.001,nan\n0.002,1\n");
  for (const std::string cmd : {"fit", "validate --params /dev/null"}) {
    const auto r = RunCli(cmd + " --campaign " + d.string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("hrimpact: "), std::string::npos);
    EXPECT_NE(r.err.find("e1.csv:3:7: NaN in column 'force'"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace
}  // namespace hrimpact
