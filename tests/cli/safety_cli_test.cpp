// The safety commands through the CLI: iso speed, assess, limit, --speed, errors (exit 2).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "hrimpact/core/simulate.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct CliRun {
  int code = -1;
  std::string out, err;
};

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path TempDir() {
  static const fs::path d = [] {
    fs::path p = fs::temp_directory_path() / ("hrimpact_safety_cli_" + std::to_string(::getpid()));
    fs::create_directories(p);
    return p;
  }();
  return d;
}

CliRun Cli(const std::string& args, const std::string& env = "") {
  static int n = 0;
  const fs::path out = TempDir() / ("out" + std::to_string(++n));
  const fs::path err = TempDir() / ("err" + std::to_string(n));
  const std::string cmd = (env.empty() ? "" : "env " + env + " ") + "'" + HRIMPACT_CLI + "' " +
                          args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int st = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.out = Slurp(out);
  r.err = Slurp(err);
  return r;
}

json Json(const CliRun& r) {
  EXPECT_EQ(r.code, 0) << r.err;
  return json::parse(r.out);
}

int Count(const std::string& s, const std::string& what) {
  int n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(SafetyCli, IsoSpeedCheckValues) {
  const json a = Json(Cli("iso speed --region lower-arm --robot-mass 10 --json"));
  EXPECT_NEAR(a["speed"].get<double>(), 1.339, 5e-4);
  EXPECT_EQ(a["governing"], "force");
  EXPECT_NEAR(a["energy"].get<double>(), 1.28, 1e-9);
  EXPECT_NEAR(a["reduced_mass"].get<double>(), 1 / 0.7, 1e-9);
  const json b = Json(Cli("iso speed --region lower-arm --robot-mass 20kg --json"));
  EXPECT_NEAR(b["speed"].get<double>(), 1.239, 5e-4);
  const json c = Json(Cli("iso speed --region lower-arm --robot-mass 10 --area 0.5 --json"));
  EXPECT_EQ(c["governing"], "pressure");
  EXPECT_NEAR(c["speed"].get<double>(), 180 / std::sqrt(40000 / 0.7), 1e-9);
  EXPECT_EQ(c["site"], "forearm-muscle");
  const CliRun text = Cli("iso speed --region lower-arm --robot-mass 10");
  EXPECT_EQ(text.code, 0);
  EXPECT_NE(text.out.find("1.3387 m/s"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("N/mm"), std::string::npos);
}

TEST(SafetyCli, AssessPrintsVerdictMarginsMassAndEnergy) {
  const CliRun r = Cli("assess --model pmla --depth 20mm --decel 3 --region lower-arm --area 1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("verdict: PASS"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("%"), std::string::npos);
  EXPECT_NE(r.out.find("1.562 kg (J/r^2), ISO 2 kg"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("J/cm^2"), std::string::npos);
  EXPECT_NE(r.out.find("2.52"), std::string::npos);
  EXPECT_TRUE(r.err.empty()) << r.err;  // inside the validated domain: no warning

  const json j =
      Json(Cli("assess --model human --depth 20mm --decel 3 --region lower-arm "
               "--area 0.1 --json"));
  EXPECT_EQ(j["verdict"], "FAIL");  // 50.8 N on 0.1 cm^2 = 508 N/cm^2 > 360
  EXPECT_NEAR(j["peak_force"].get<double>(), 50.800, 0.05);
  EXPECT_EQ(j["governing"], "transient pressure");
  EXPECT_LT(j["margin"].get<double>(), 0);
  EXPECT_NEAR(j["criteria"][0]["margin"].get<double>(), (320 - 50.8) / 320 * 100, 0.05);
  EXPECT_GT(j["energy"]["transferred"].get<double>(), 0);
  EXPECT_NEAR(j["energy"]["density"].get<double>(), j["energy"]["transferred"].get<double>() / 0.1,
              1e-12);
  EXPECT_NEAR(j["effective_mass"]["iso"].get<double>(), 2.0, 0);
  EXPECT_GT(j["effective_mass"]["model"].get<double>(), 1.0);
}

TEST(SafetyCli, SpeedReplacesDepthEverywhere) {
  // --speed V at decel a is the same scenario as --depth V^2/(2a).
  const json d = Json(Cli("simulate --model pmla --depth 0.024 --decel 3 --metrics-json"));
  const json s =
      Json(Cli("simulate --model pmla --speed 0.379473319220205 --decel 3 --metrics-json"));
  EXPECT_NEAR(s["depth"].get<double>(), 0.024, 1e-12);
  EXPECT_NEAR(s["peak_force"].get<double>(), d["peak_force"].get<double>(), 1e-9);
  const json a =
      Json(Cli("assess --model human --speed 0.3 --decel 3 --region upper-arm "
               "--allow-other-region --json"));
  EXPECT_NEAR(a["depth"].get<double>(), 0.09 / 6, 1e-12);
  EXPECT_NEAR(a["speed"].get<double>(), 0.3, 1e-12);
  for (const std::string cmd :
       {"simulate --model pmla --decel 3", "assess --model pmla --decel 3 --region lower-arm"}) {
    const CliRun both = Cli(cmd + " --depth 20mm --speed 0.3");
    EXPECT_EQ(both.code, 2) << cmd;
    EXPECT_NE(both.err.find("hrimpact: --depth and --speed are mutually exclusive"),
              std::string::npos)
        << both.err;
    const CliRun none = Cli(cmd);
    EXPECT_EQ(none.code, 2) << cmd;
    EXPECT_NE(none.err.find("give exactly one of --depth"), std::string::npos) << none.err;
    const CliRun bad = Cli(cmd + " --speed fast");
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.err.find("--speed: 'fast' is not a number"), std::string::npos) << bad.err;
  }
}

TEST(SafetyCli, LimitJsonKeysAndNullWhenNotReached) {
  // The whole default range (the validated 30 mm) passes: the limit is its upper end.
  const json n = Json(Cli("limit --model pmla --decel 3 --region lower-arm --json"));
  EXPECT_EQ(n["depth"].get<double>(), 0.030);
  EXPECT_EQ(n["max_depth"].get<double>(), 0.030);
  EXPECT_EQ(n["force_limit"].get<double>(), 320);
  EXPECT_EQ(n["force_limit_governing"], "force");
  EXPECT_EQ(n["bound"], "range");
  EXPECT_EQ(n["verdict"], "PASS");
  EXPECT_EQ(n["extrapolated"], false);
  EXPECT_LT(n["peak_force"].get<double>(), 320);
  const CliRun t = Cli("limit --model pmla --decel 3 --region lower-arm");
  EXPECT_EQ(t.code, 0);
  EXPECT_NE(t.out.find("every stop depth up to 30.0000 mm (contact speed 0.4242 m/s) passes"),
            std::string::npos)
      << t.out;
  // Beyond the validated domain only when asked, and then the answer says so.
  const CliRun x = Cli("limit --model pmla --decel 3 --region lower-arm --max-depth 50mm");
  EXPECT_NE(x.out.find("extends beyond the validated domain"), std::string::npos) << x.out;

  const json r = Json(Cli("limit --model human --decel 5 --region lower-arm --area 0.2 --json"));
  ASSERT_TRUE(r["depth"].is_number());
  EXPECT_EQ(r["force_limit_governing"], "pressure");
  EXPECT_EQ(r["governing"], "transient pressure");
  EXPECT_EQ(r["bound"], "fail");
  EXPECT_NEAR(r["force_limit"].get<double>(), 72, 1e-9);
  const double h = r["depth"].get<double>();
  EXPECT_NEAR(r["speed"].get<double>(), std::sqrt(2 * 5 * h), 1e-12);
  EXPECT_LE(r["peak_force"].get<double>(), 72);
  // Independent check at the reported depth and 0.5 % above it (the limit is crossed).
  hrimpact::SimData ws;
  hrimpact::Scenario sc;
  sc.robot = {.depth = h * 1.005, .decel = 5};
  hrimpact::SimOptions opt;
  opt.sampling = hrimpact::Sampling::None();
  const hrimpact::ModelParams human(hrimpact::ModelKind::kHuman);
  EXPECT_GT(hrimpact::Simulate(human, sc, opt, ws).metrics.peak_force, 72);
  sc.robot.depth = h;
  EXPECT_LE(hrimpact::Simulate(human, sc, opt, ws).metrics.peak_force, 72);
}

TEST(SafetyCli, DomainWarningOnceOnStderr) {
  const CliRun r = Cli("assess --model pmla --depth 40mm --decel 6 --region lower-arm");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Count(r.err, "warning"), 1) << r.err;
  EXPECT_NE(r.err.find("40 mm exceeds the validated 30 mm"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("6 m/s^2 exceeds"), std::string::npos) << r.err;
  const CliRun s = Cli("simulate --model human --depth 35mm --decel 3");
  EXPECT_EQ(Count(s.err, "warning"), 1) << s.err;
}

TEST(SafetyCli, UnknownRegionSiteAndBadInputsExitTwo) {
  const std::pair<const char*, const char*> cases[] = {
      {"iso speed --region elbow --robot-mass 10",
       "hrimpact: --region: unknown body region 'elbow' (expected one of abdomen, "
       "back-shoulders, chest, face, hand, lower-arm, lower-legs, neck, pelvis, "
       "skull-forehead, thighs-knees, upper-arm"},
      {"assess --model pmla --depth 20mm --decel 3 --region lower-arm --site humerus",
       "hrimpact: --site: unknown specific area 'humerus' of region 'lower-arm'"},
      {"limit --model pmla --decel 3 --region knee", "unknown body region 'knee'"},
      {"iso speed --region lower-arm --robot-mass 10 --contact clamped",
       "--contact: unknown contact type 'clamped'"},
      {"iso speed --region lower-arm --robot-mass -3", "--robot-mass: must be a finite number > 0"},
      {"assess --model pmla --depth 20mm --decel 3 --region lower-arm --area 0",
       "--area: must be a finite number > 0"},
      {"limit --model pmla --decel 3 --region lower-arm --max-depth 2furlongs", "--max-depth"}};
  for (const auto& [args, says] : cases) {
    const CliRun r = Cli(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(says), std::string::npos) << args << "\n" << r.err;
  }
}

TEST(SafetyCli, BadDataFilesExitTwoWithFileLineColumn) {
  const std::string good = Slurp(fs::path(HRIMPACT_DATA_DIR) / "iso15066.toml");
  ASSERT_FALSE(good.empty());
  // Unknown key: where it is.
  std::string bad = good;
  const std::string anchor = "force_qs = 160.0\n";
  const auto at = bad.find(anchor);
  ASSERT_NE(at, std::string::npos);
  int line = 1 + static_cast<int>(std::count(bad.begin(), bad.begin() + at, '\n'));
  bad.replace(at, anchor.size(), "force_qs = 160.0\nforce_limit = 3\n");
  fs::path p = TempDir() / "unknown_key.toml";
  std::ofstream(p) << bad;
  CliRun r = Cli("iso speed --region lower-arm --robot-mass 10 --iso-data '" + p.string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(p.string() + ":" + std::to_string(line + 1) +
                       ":1: unknown key 'force_limit' in [region.lower-arm]"),
            std::string::npos)
      << r.err;
  // Bad value.
  bad = good;
  bad.replace(bad.find("mass = 2.0"), 10, "mass = 0.0");
  p = TempDir() / "bad_value.toml";
  std::ofstream(p) << bad;
  r = Cli("assess --model pmla --depth 20mm --decel 3 --region lower-arm --iso-data '" +
          p.string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("mass must be a finite number > 0 (got 0)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(p.string() + ":"), std::string::npos) << r.err;
  // Malformed, missing.
  p = TempDir() / "malformed.toml";
  std::ofstream(p) << "standard = \"x\"\n[region.a\n";
  r = Cli("limit --model pmla --decel 3 --region lower-arm --iso-data '" + p.string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(p.string() + ":2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("malformed TOML"), std::string::npos) << r.err;
  r = Cli("iso regions --iso-data /nonexistent/iso.toml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("hrimpact: /nonexistent/iso.toml: no such file"), std::string::npos)
      << r.err;
}

TEST(SafetyCli, DataDirEnvironmentVariableSelectsTheFile) {
  const fs::path dir = TempDir() / "data";
  fs::create_directories(dir);
  std::string text = Slurp(fs::path(HRIMPACT_DATA_DIR) / "iso15066.toml");
  text.replace(text.find("force_qs = 160.0"), 16, "force_qs = 100.0");
  std::ofstream(dir / "iso15066.toml") << text;
  const json j = Json(Cli("iso speed --region lower-arm --robot-mass 10 --json",
                          "HRIMPACT_DATA_DIR='" + dir.string() + "'"));
  EXPECT_EQ(j["force_limit"].get<double>(), 200);
  // --iso-data wins over the default.
  const json k = Json(Cli("iso speed --region lower-arm --robot-mass 10 --json --iso-data '" +
                              (fs::path(HRIMPACT_DATA_DIR) / "iso15066.toml").string() + "'",
                          "HRIMPACT_DATA_DIR='" + dir.string() + "'"));
  EXPECT_EQ(k["force_limit"].get<double>(), 320);
}

}  // namespace
