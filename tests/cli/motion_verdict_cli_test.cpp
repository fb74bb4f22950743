// The motion flags on assess and limit (docs/motions.md, docs/safety.md): the verdict of a
// reactive or profile motion, the reactive speed limit, profile column mapping/scaling.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace hrimpact {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CliResult;
using testing::RunCli;

const std::string kReaction =
    "--model pmla --motion reactive --detect-force 50N --latency 10ms --brake 3";
const std::string kRegion = "--region lower-arm --area 0.2";

json Parse(const CliResult& r) {
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code == 0 ? json::parse(r.out) : json::object();
}

// assess --motion reactive judges the motion simulate --motion reactive runs, over the
// settled window by default.
TEST(MotionAssess, ReactiveVerdictOfTheSimulatedMotion) {
  const json a = Parse(RunCli("assess " + kReaction + " --speed 0.7 " + kRegion + " --json"));
  const json s = Parse(RunCli("simulate " + kReaction + " --speed 0.7 --metrics-json"));
  ASSERT_TRUE(a.contains("peak_force") && s.contains("peak_force"));
  EXPECT_EQ(a["peak_force"], s["peak_force"]);
  EXPECT_EQ(a["t_end"], s["t_end"]);
  EXPECT_EQ(a["final_force"], s["final_force"]);
  EXPECT_EQ(a["speed"], 0.7);
  EXPECT_EQ(a["verdict"], "PASS");  // detected early, braked before the limit
  // The text output names the motion and its detection.
  const CliResult t = RunCli("assess " + kReaction + " --speed 0.7 " + kRegion);
  EXPECT_NE(t.out.find("reactive: v = 0.7 m/s, F_det = 50 N"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("detected at"), std::string::npos) << t.out;
  // Flags of another motion are refused, naming the flag.
  const CliResult bad = RunCli("assess " + kReaction + " --speed 0.7 --decel 3 " + kRegion);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--decel: not used by --motion reactive"), std::string::npos) << bad.err;
  EXPECT_TRUE(bad.out.empty());
}

// limit --motion reactive: every slower speed of the range passes, the printed (rounded
// down) limit passes, a hair faster fails, in the CLI too.
TEST(MotionLimit, ReactiveSpeedPassesAndAHairFasterFails) {
  const std::string human =
      "--model human --motion reactive --detect-force 50N --latency 10ms --brake 5";
  const json l = Parse(RunCli("limit " + human + " " + kRegion + " --json"));
  ASSERT_EQ(l.value("searched", ""), "speed");
  EXPECT_EQ(l["motion"], "reactive");
  EXPECT_EQ(l["bound"], "fail");
  const double v = l["speed"];
  EXPECT_GT(v, l["min_speed"].get<double>());
  EXPECT_LT(v, l["max_speed"].get<double>());
  for (double f : {0.4, 0.7, 1.0, 1.002}) {
    const json a = Parse(RunCli("assess " + human + " --speed " + fmt::format("{}", v * f) + " " +
                                kRegion + " --json"));
    EXPECT_EQ(a["verdict"], f <= 1.0 ? "PASS" : "FAIL") << "speed " << v * f;
  }
  // The text prints the limit rounded down: that number passes.
  const CliResult t = RunCli("limit " + human + " " + kRegion);
  EXPECT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("the largest contact speed whose full verdict"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("a hair beyond"), std::string::npos) << t.out;
  const std::string key = fmt::format("from {:.4g} to ", l["min_speed"].get<double>());
  const std::size_t at = t.out.find(key);
  ASSERT_NE(at, std::string::npos) << t.out;
  const double printed = std::stod(t.out.substr(at + key.size()));
  EXPECT_LE(printed, v);
  EXPECT_GT(printed, v - 1e-4);
  const json p = Parse(RunCli("assess " + human + " --speed " + fmt::format("{}", printed) + " " +
                              kRegion + " --json"));
  EXPECT_EQ(p["verdict"], "PASS");
}

// The PMLA swings away from a 50 N threshold at slow speeds: never detected, it presses on
// (0.3 m/s: INVALID). No speed can be signed off, and --fail-exit says so.
TEST(MotionLimit, NoSpeedPassesWhenSlowerOnesAreNeverDetected) {
  const CliResult t = RunCli(
      "limit --model pmla --region lower-arm --motion reactive --detect-force 50 --latency 10ms "
      "--brake 5 --fail-exit");
  EXPECT_EQ(t.code, 1) << t.out << t.err;
  EXPECT_NE(t.out.find("no contact speed in [0.1, 0.55] m/s passes"), std::string::npos) << t.out;
  const json a = Parse(RunCli(
      "assess --model pmla --region lower-arm --motion reactive --speed 0.3 --detect-force 50 "
      "--latency 10ms --brake 5 --json"));
  EXPECT_EQ(a["verdict"], "INVALID");
}

TEST(MotionLimit, RefusalsAreExitTwoWithoutOutput) {
  const fs::path dir = testing::TempDir("motion_limit");
  testing::WriteText(dir / "p.csv", "t,s\n0,0\n0.05,0.01\n0.1,0.015\n");
  for (const auto& [args, says] : std::initializer_list<std::pair<std::string, std::string>>{
           {"--motion profile --profile " + (dir / "p.csv").string(), "nothing to search"},
           {"--motion reactive --detect-force 50 --brake 3 --max-depth 20mm", "--max-depth"},
           {"--motion reactive --detect-force 50 --brake 3 --max-speed 0", "--max-speed"},
           {"--motion reactive --detect-force 50 --brake 3 --max-speed 20", "--max-speed"},
           {"--motion reactive --brake 3", "--detect-force: required"},
           {"--motion decel", "--decel is required"},
           {"--decel 3 --latency 10ms", "--latency: not used by --motion decel"}}) {
    const CliResult r = RunCli("limit --model pmla " + kRegion + " " + args + " --json");
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
  fs::remove_all(dir);
}

// A profile in ms and mm mapped and scaled onto t, s gives the same motion as the file in
// SI: the same verdict and peak force.
TEST(MotionProfile, MappedAndScaledColumnsEqualTheSiFile) {
  const fs::path dir = testing::TempDir("motion_profile");
  testing::WriteText(dir / "si.csv", "t,s\n0,0\n0.04,0.008\n0.08,0.012\n0.12,0.0135\n");
  testing::WriteText(dir / "mm.csv", "time_ms,pos_mm,other\n0,0,1\n40,8,2\n80,12,3\n120,13.5,4\n");
  const std::string base = "assess --model pmla --motion profile " + kRegion + " --json ";
  const json si = Parse(RunCli(base + "--profile " + (dir / "si.csv").string()));
  for (const std::string scale : {"t=ms,s=mm", "t=1e-3,s=0.001"}) {
    const json mm = Parse(RunCli(base + "--profile " + (dir / "mm.csv").string() +
                                 " --profile-columns t=time_ms,s=pos_mm --profile-scale " + scale));
    ASSERT_TRUE(mm.contains("peak_force")) << scale;
    EXPECT_NEAR(mm["peak_force"].get<double>(), si["peak_force"].get<double>(),
                1e-9 * si["peak_force"].get<double>())
        << scale;
    EXPECT_EQ(mm["verdict"], si["verdict"]) << scale;
  }
  // Bad mappings: the flag or FILE:LINE:COL and the reason, exit 2, no output.
  const std::string mm = " --profile " + (dir / "mm.csv").string();
  for (const auto& [args, says] : std::initializer_list<std::pair<std::string, std::string>>{
           {mm + " --profile-columns t=time_ms,s=nope", "mm.csv:1:"},
           {mm + " --profile-columns t=time_ms", "mm.csv:1:"},
           {mm + " --profile-columns x=time_ms", "--profile-columns: unknown channel 'x'"},
           {mm + " --profile-columns t=time_ms,t=pos_mm", "given twice"},
           {mm + " --profile-columns t", "is not CHANNEL=VALUE"},
           {mm + " --profile-columns t=time_ms,s=pos_mm --profile-scale t=kg",
            "--profile-scale t: 'kg' is neither a number nor a unit of time"},
           {mm + " --profile-columns t=time_ms,s=pos_mm --profile-scale s=0", "nonzero"},
           {" --profile " + (dir / "si.csv").string() + " --profile-scale t=-1",
            "si.csv:3:1: times must be strictly increasing"}}) {
    const CliResult r = RunCli("assess --model pmla --motion profile " + kRegion + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
  // Mapping flags belong to the profile motion.
  const CliResult r = RunCli("simulate --model pmla --depth 20mm --decel 3 --profile-scale t=ms");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--profile-scale: not used by --motion decel"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

// --profile-scale v without a v column is named by its flag; a profile beyond the longest
// window by its knot's FILE:LINE:COL. Exit 2, nothing on stdout.
TEST(MotionProfile, SpeedScaleWithoutColumnAndOverlongProfileAreRefused) {
  const fs::path dir = testing::TempDir("motion_profile_refused");
  testing::WriteText(dir / "ts.csv", "t,s\n0,0\n0.04,0.008\n0.08,0.012\n");
  testing::WriteText(dir / "long.csv", "t,s\n0,0\n0.04,0.008\n150,0.012\n");
  const std::string base = "assess --model pmla --motion profile " + kRegion + " --profile ";
  for (const auto& [args, says] : std::initializer_list<std::pair<std::string, std::string>>{
           {(dir / "ts.csv").string() + " --profile-scale v=2",
            "ts.csv: --profile-scale v: the profile has no v column"},
           {(dir / "long.csv").string(),
            "long.csv:4:1: t = 150 s is beyond the longest profile"}}) {
    const CliResult r = RunCli(base + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
  fs::remove_all(dir);
}

// A profile log cut off while the robot still moves gives no verdict; the complete log of
// the same braking motion does.
TEST(MotionProfile, CutOffLogIsTruncated) {
  const fs::path dir = testing::TempDir("motion_cutoff");
  const double v0 = 0.5, a = 3.0, ts = v0 / a;
  std::string full = "t,s\n", cut = "t,s\n";
  for (int i = 0; i <= 40; ++i) {
    const double t = ts * i / 40, tc = 0.1 * ts * i / 40;
    full += fmt::format("{},{}\n", t, v0 * t - 0.5 * a * t * t);
    cut += fmt::format("{},{}\n", tc, v0 * tc - 0.5 * a * tc * tc);
  }
  testing::WriteText(dir / "full.csv", full);
  testing::WriteText(dir / "cut.csv", cut);
  const std::string base = "assess --model pmla --motion profile --region lower-arm --profile ";
  EXPECT_EQ(Parse(RunCli(base + (dir / "full.csv").string() + " --json"))["verdict"], "PASS");
  const json c = Parse(RunCli(base + (dir / "cut.csv").string() + " --json"));
  EXPECT_EQ(c["verdict"], "INVALID");
  EXPECT_NE(c["reasons"][0].get<std::string>().find("still moves at its last knot"),
            std::string::npos)
      << c.dump();
  // Knots 1e-301 s apart: no robot moves so; refused at the file's line, never judged.
  testing::WriteText(dir / "tiny.csv", "t,s\n0,0\n1e-301,0.01\n2e-301,0.02\n");
  const CliResult t = RunCli(base + (dir / "tiny.csv").string());
  EXPECT_EQ(t.code, 2);
  EXPECT_NE(t.err.find("tiny.csv:3:1: knot spacing"), std::string::npos) << t.err;
  EXPECT_TRUE(t.out.empty());
  fs::remove_all(dir);
}

// The energy of a reactive motion is that of its own run: detected at once and braking
// at a, it is the decel motion of the same speed and deceleration, and so is its energy.
TEST(MotionEnergy, ReactiveEnergyIsTheWorkOfItsOwnMotion) {
  const json d = Parse(
      RunCli("assess --model pmla --speed 0.3 --decel 3 --region lower-arm --area 0.2 --json"));
  const json r = Parse(
      RunCli("assess --model pmla --motion reactive --speed 0.3 --detect-force 0.01 --brake 3 "
             "--region lower-arm --area 0.2 --json"));
  const double ed = d["energy"]["transferred"], er = r["energy"]["transferred"];
  EXPECT_GT(ed, 0);
  EXPECT_NEAR(er, ed, 1e-4 * ed);
  EXPECT_NEAR(r["energy"]["density"].get<double>(), er / 0.2, 1e-12);
}

// sweep's reactive rows have assess's window: the same peak force and the same verdict.
TEST(MotionSweep, ReactiveRowsAgreeWithAssess) {
  const CliResult s = RunCli(
      "sweep --model human --motion reactive --speed 0.2:0.5:0.15 --detect-force 50 --latency "
      "10ms --brake 5 --region lower-arm --area 0.2");
  ASSERT_EQ(s.code, 0) << s.err;
  std::istringstream in(s.out);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  for (std::istringstream h(line); std::getline(h, line, ',');) head.push_back(line);
  auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  };
  int rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    for (std::istringstream r(line); std::getline(r, line, ',');) f.push_back(line);
    ASSERT_EQ(f.size(), head.size());
    const std::string v = f[col("speed")];
    const json a = Parse(
        RunCli("assess --model human --motion reactive --speed " + v +
               " --detect-force 50 --latency 10ms --brake 5 --region lower-arm --area 0.2 --json"));
    EXPECT_NEAR(std::stod(f[col("peak_force")]), a["peak_force"].get<double>(),
                1e-6 * a["peak_force"].get<double>())
        << v;
    const std::string verdict = a["verdict"];
    EXPECT_EQ(f[col("iso_pass")], verdict == "PASS" ? "1" : verdict == "FAIL" ? "0" : "nan") << v;
    EXPECT_EQ(f[col("valid")], verdict == "INVALID" ? "0" : "1") << v;
    ++rows;
  }
  EXPECT_EQ(rows, 3);
}

// The domain is said beside the verdict, and --fail-exit signs no extrapolated PASS.
TEST(MotionDomain, OutsideTheDomainIsSaidAtTheVerdict) {
  const std::string cmd = "assess --model pmla --depth 40mm --decel 3 --region lower-arm";
  const CliResult r = RunCli(cmd);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("verdict: PASS (governing: transient force, margin"), std::string::npos);
  EXPECT_NE(r.out.find("-- outside the validated domain"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("outside the validated domain: stop depth 40 mm exceeds"), std::string::npos)
      << r.out;
  EXPECT_EQ(RunCli(cmd + " --fail-exit").code, 1);
  EXPECT_EQ(RunCli(cmd + " --fail-exit --allow-extrapolation").code, 0);
  EXPECT_EQ(
      RunCli("assess --model pmla --depth 20mm --decel 3 --region lower-arm --fail-exit").code, 0);
}

}  // namespace
}  // namespace hrimpact
