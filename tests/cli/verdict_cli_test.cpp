// Verdicts through the CLI: limit on the full verdict, truncated windows, geometry,
// validated domain, other regions, energy, --fail-exit, the whole Table A.2.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace hrimpact {
namespace {

using nlohmann::json;
using testing::RunCli;

json Parse(const testing::CliResult& r) {
  EXPECT_TRUE(r.code == 0 || r.code == 1) << r.err;
  return json::parse(r.out);
}

std::string Fmt(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

TEST(VerdictCli, LimitUsesTheQuasiStaticCheckAsAssessDoes) {
  const json l =
      Parse(RunCli("limit --model pmla --decel 3 --region lower-arm --area 0.03 --json"));
  ASSERT_TRUE(l["depth"].is_number()) << l.dump();
  const double h = l["depth"].get<double>();
  EXPECT_EQ(l["verdict"], "PASS");
  EXPECT_EQ(l["bound"], "fail");
  EXPECT_EQ(l["governing"], "quasi-static pressure");
  EXPECT_LT(h, 2.0e-3);  // below the 2.136 mm of the transient-only search
  const json at = Parse(RunCli("assess --model pmla --depth " + Fmt(h) +
                               " --decel 3 --region lower-arm --area 0.03 --json"));
  EXPECT_EQ(at["verdict"], "PASS") << at.dump();
  const json beyond = Parse(RunCli("assess --model pmla --depth " + Fmt(h * 1.002) +
                                   " --decel 3 --region lower-arm --area 0.03 --json"));
  EXPECT_EQ(beyond["verdict"], "FAIL");
}

TEST(VerdictCli, TruncatedWindowGivesNoVerdict) {
  testing::CliResult r =
      RunCli("assess --model pmla --depth 20mm --decel 3 --region lower-arm --t-end 0.01 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["verdict"], "INVALID");
  EXPECT_EQ(j["pass"], false);
  EXPECT_EQ(j["run"]["truncated"], true);
  ASSERT_FALSE(j["reasons"].empty());
  EXPECT_NE(j["reasons"][0].get<std::string>().find("still moving"), std::string::npos);
  r = RunCli("assess --model pmla --depth 20mm --decel 3 --region lower-arm --t-end 0.01");
  EXPECT_NE(r.out.find("verdict: INVALID"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("verdict: PASS"), std::string::npos);
  // limit in a cut-short window: never "not reached".
  r = RunCli("limit --model pmla --decel 3 --region lower-arm --t-end 0.01 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = json::parse(r.out);
  EXPECT_NE(j["bound"], "range");
  // The default window follows the motion: a 2 s stop is simulated to its end.
  j = Parse(RunCli("simulate --model pmla --depth 20mm --decel 0.01 --metrics-json"));
  EXPECT_GE(j["t_end"].get<double>(), j["t_imp"].get<double>() + 0.5);
  j = Parse(RunCli("assess --model human --depth 20mm --decel 0.01 --region lower-arm --json"));
  EXPECT_EQ(j["run"]["truncated"], false);
  EXPECT_NE(j["verdict"], "INVALID");
}

TEST(VerdictCli, GeometryLeftIsInvalidAndLimitSaysSo) {
  json j = Parse(RunCli("assess --model pmla --speed 1.5 --decel 5 --region lower-arm --json"));
  EXPECT_EQ(j["verdict"], "INVALID");
  EXPECT_EQ(j["run"]["geometry_valid"], false);
  const testing::CliResult r =
      RunCli("limit --model pmla --decel 5 --region lower-arm --max-depth 300mm --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = json::parse(r.out);
  ASSERT_TRUE(j["depth"].is_number());
  EXPECT_LE(j["max_rotation"].get<double>(), M_PI / 2);
  if (j["bound"] == "invalid")
    EXPECT_EQ(j["beyond"]["run"]["geometry_valid"], false);
  else
    EXPECT_EQ(j["beyond"]["verdict"], "FAIL");
}

TEST(VerdictCli, DomainWarningsOnLowerEdgesAndSweepColumn) {
  testing::CliResult r = RunCli("assess --model pmla --depth 1mm --decel 3 --region lower-arm");
  EXPECT_NE(r.err.find("stop depth 1 mm is below the validated 5 mm"), std::string::npos) << r.err;
  r = RunCli("simulate --model human --depth 20mm --decel 0.2");
  EXPECT_NE(r.err.find("deceleration 0.2 m/s^2 is below the validated 1 m/s^2"), std::string::npos)
      << r.err;
  r = RunCli("sweep --model pmla --depth 1mm:11mm:5mm --decel 3 --quiet --threads 1");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream in(r.out);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) head.push_back(line);
  ASSERT_EQ(head.back(), "in_domain");
  std::vector<std::string> col;
  while (std::getline(in, line)) col.push_back(line.substr(line.rfind(',') + 1));
  EXPECT_EQ(col, (std::vector<std::string>{"0", "1", "1"}));  // 1 mm, 6 mm, 11 mm
}

TEST(VerdictCli, OtherRegionIsRefusedUnlessAllowedAndThenSaid) {
  testing::CliResult r = RunCli("assess --model human --depth 20mm --decel 3 --region hand");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("hrimpact: --region: the impact models are of a lower arm"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--allow-other-region"), std::string::npos) << r.err;
  r = RunCli("assess --model human --depth 20mm --decel 3 --region hand --allow-other-region");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("note: the impact models are of a lower arm"), std::string::npos) << r.out;
  r = RunCli("limit --model human --decel 3 --region upper-arm");
  EXPECT_EQ(r.code, 2);
  r = RunCli("sweep --model human --depth 20mm --decel 3 --region hand --quiet");
  EXPECT_EQ(r.code, 2);
  r = RunCli("assess --model human --depth 20mm --decel 3 --region face --allow-other-region");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("transient contact with the face"), std::string::npos) << r.err;
}

TEST(VerdictCli, EnergyUsesTheGoverningLimitAndIsMarkedInformative) {
  json j =
      Parse(RunCli("assess --model human --speed 0.3 --decel 3 --region lower-arm --area 0.2 "
                   "--json"));
  for (const auto& c : j["criteria"])
    if (c["id"] == "energy") EXPECT_NEAR(c["limit"].get<double>(), 72.0 * 72.0 / 80000, 1e-12);
  const testing::CliResult r =
      RunCli("assess --model human --depth 20mm --decel 3 --region lower-arm --area 0.13");
  ASSERT_EQ(r.code, 0) << r.err;
  // Every ABOVE is flagged as informative, never beside an unqualified PASS.
  for (auto p = r.out.find("ABOVE"); p != std::string::npos; p = r.out.find("ABOVE", p + 1))
    EXPECT_EQ(r.out.compare(p, 18, "ABOVE (informative"), 0) << r.out;
  EXPECT_NE(r.out.find("informative"), std::string::npos) << r.out;
}

TEST(VerdictCli, FailExitAndEditionInText) {
  const std::string fail =
      "assess --model human --depth 20mm --decel 3 --region lower-arm --area 0.1";
  EXPECT_EQ(RunCli(fail).code, 0);
  EXPECT_EQ(RunCli(fail + " --fail-exit").code, 1);
  EXPECT_EQ(RunCli(fail + " --fail-exit --json").code, 1);
  const std::string pass = "assess --model pmla --depth 20mm --decel 3 --region lower-arm";
  const testing::CliResult p = RunCli(pass + " --fail-exit");
  EXPECT_EQ(p.code, 0) << p.err;
  EXPECT_NE(p.out.find("ISO/TS 15066:2016 Table A.2"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("ISO 10218-2:2025"), std::string::npos) << p.out;
  EXPECT_EQ(RunCli("assess --model pmla --depth 20mm --decel 3 --region lower-arm --t-end 0.01 "
                   "--fail-exit")
                .code,
            1);  // INVALID
  EXPECT_EQ(RunCli("limit --model human --decel 5 --region lower-arm --area 0.2 --fail-exit").code,
            0);
}

TEST(VerdictCli, IsoSpeedForEveryRegionAndSkullRefused) {
  const json regions = Parse(RunCli("iso regions --json"));
  ASSERT_EQ(regions["regions"].size(), 12u);
  std::size_t sites = 0;
  for (const auto& r : regions["regions"]) {
    sites += r["sites"].size();
    const std::string id = r["id"];
    const testing::CliResult q =
        RunCli("iso speed --region " + id + " --robot-mass 10 --contact quasi-static --json");
    EXPECT_EQ(q.code, 0) << id << q.err;
    const testing::CliResult t = RunCli("iso speed --region " + id + " --robot-mass 10 --json");
    if (r["transient_allowed"] == true) {
      EXPECT_EQ(t.code, 0) << id << t.err;
    } else {
      EXPECT_EQ(t.code, 2) << id;
      EXPECT_NE(t.err.find("transient contact with the"), std::string::npos) << t.err;
      EXPECT_TRUE(r["force_transient"].is_null());
    }
  }
  EXPECT_EQ(sites, 29u);
  const testing::CliResult text = RunCli("iso regions");
  EXPECT_NE(text.out.find("forefinger-pad-non-dominant"), std::string::npos);
  EXPECT_NE(text.out.find("transient contact not permitted"), std::string::npos);
}

}  // namespace
}  // namespace hrimpact
