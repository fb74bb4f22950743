// The bad-input battery, campaigns: each case one defect of a campaign.toml or its CSV.
#include <gtest/gtest.h>

#include "bad_input_support.hpp"

namespace hrimpact::badinput {
namespace {

std::vector<BadCase> CampaignCases1() {
  return {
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
  };
}

std::vector<BadCase> CampaignCases2() {
  return {
      {"CsvNaNCell",
       Campaign(kCampaign, [] { return CsvWithForceCell(20, "nan"); }),
       kFit,
       {"h20_a3.csv:20:", "NaN in column 'force'"}},
      {"CsvTextCell",
       Campaign(kCampaign, [] { return CsvWithForceCell(30, "abc"); }),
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
      {"CampaignRawNewlineInTomlError",
       Campaign(Replace(kCampaign, "decel = 3.0", "decel = f")),
       kFit,
       {"campaign.toml:6:", "malformed TOML"}},
  };
}

}  // namespace

std::vector<BadCase> CampaignCases() { return Joined({CampaignCases1(), CampaignCases2()}); }

INSTANTIATE_TEST_SUITE_P(Battery, BadInput, ::testing::ValuesIn(CampaignCases()), CaseName);

}  // namespace hrimpact::badinput
