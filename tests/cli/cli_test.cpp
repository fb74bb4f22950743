// The CLI contract of `hrimpact params` and `hrimpact simulate` (issue: core).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "hrimpact/data/params_io.hpp"

namespace hrimpact {
namespace {

using testing::RunCli;
using testing::TempDir;
using testing::WriteText;

TEST(CliParams, PrintsAFileThatReadsBack) {
  for (const char* model : {"pmla", "human"}) {
    const auto r = RunCli(std::string("params --model ") + model);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("# [N/m]"), std::string::npos);
    const ParamFile f = ParseParamText(r.out, "stdout");
    EXPECT_EQ(f.params.Validate(), "");
    EXPECT_EQ(std::string(ModelName(f.params.kind())), model);
  }
}

TEST(CliSimulate, MetricsJsonHasTheContractKeys) {
  const auto r = RunCli("simulate --model pmla --depth 20mm --decel 3 --metrics-json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k :
       {"model", "depth", "decel", "v_init", "t_imp", "peak_force", "t_peak_force", "peak_vel",
        "max_disp", "final_force", "final_disp", "switches", "steps", "rhs_evals"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j["peak_force"].get<double>(), 35.656, 0.02);
  EXPECT_DOUBLE_EQ(j["depth"].get<double>(), 0.02);
}

TEST(CliSimulate, DepthUnitsAreEquivalent) {
  std::string first;
  for (const char* d : {"20mm", "2cm", "0.02m", "0.02"}) {
    const auto r =
        RunCli(std::string("simulate --model human --decel 3 --metrics-json --depth ") + d);
    ASSERT_EQ(r.code, 0) << r.err;
    const double f = nlohmann::json::parse(r.out)["peak_force"].get<double>();
    if (first.empty()) first = std::to_string(f);
    EXPECT_EQ(std::to_string(f), first) << d;
  }
}

TEST(CliSimulate, CsvColumnsAndRows) {
  const auto dir = TempDir("csv");
  const auto path = (dir / "out.csv").string();
  auto r =
      RunCli("simulate --model pmla --depth 10mm --decel 2 --t-end 0.2 --dt 0.01 --output " + path);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,s,force,x,phi,omega,disp,vel,mode");
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 21);  // t = 0, 0.01, ..., 0.2
  r = RunCli("simulate --model human --depth 10mm --decel 2 --t-end 0.1 --output -");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')),
            "t,s,force,x,phi1,omega1,phi2,omega2,disp,vel,mode1,mode2");
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 102);
}

TEST(CliSimulate, HumanSummaryHasUnits) {
  const auto r = RunCli("simulate --model human --depth 2cm --decel 3");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("peak force"), std::string::npos);
  EXPECT_NE(r.out.find(" N "), std::string::npos);
  EXPECT_NE(r.out.find("mm"), std::string::npos);
}

TEST(CliSimulate, ParamsFileAndSetOverride) {
  const auto dir = TempDir("params");
  WriteText(dir / "p.toml", "model = \"pmla\"\nKr = 8000\n");
  const auto a = RunCli("simulate --model pmla --depth 20mm --decel 3 --metrics-json --params " +
                        (dir / "p.toml").string());
  const auto b =
      RunCli("simulate --model pmla --depth 20mm --decel 3 --metrics-json --set Kr=8000");
  const auto c = RunCli("simulate --model pmla --depth 20mm --decel 3 --metrics-json --params " +
                        (dir / "p.toml").string() + " --set Kr=5000");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(nlohmann::json::parse(a.out)["peak_force"], nlohmann::json::parse(b.out)["peak_force"]);
  EXPECT_NEAR(nlohmann::json::parse(c.out)["peak_force"].get<double>(), 35.656, 0.02);
}

// Bad input: one line naming the flag or file:line, exit code 2, no output file.
TEST(CliSimulate, BadInputIsExitTwoWithOneLine) {
  const auto dir = TempDir("bad");
  WriteText(dir / "unknown.toml", "model = \"pmla\"\nKx = 3\n");
  WriteText(dir / "broken.toml", "model = \"pmla\"\nKr = = 3\n");
  const std::string out = (dir / "never.csv").string();
  struct Case {
    std::string args, expect;
  };
  const std::string base = "simulate --model pmla --decel 3 --output " + out + " ";
  for (const Case& c : {
           Case{"simulate --model robot --depth 20mm --decel 3", "--model: unknown model 'robot'"},
           Case{base + "--depth 0", "--depth: must be"},
           Case{base + "--depth -5mm", "--depth: must be"},
           Case{base + "--depth nan", "--depth"},
           Case{base + "--depth 20furlong", "unknown unit 'furlong'"},
           Case{"simulate --model pmla --depth 20mm --decel nan", "--decel"},
           Case{"simulate --model pmla --depth 20mm --decel -3", "--decel: must be"},
           Case{base + "--depth 20mm --set Kx=5", "--set 'Kx=5': unknown pmla parameter 'Kx'"},
           Case{base + "--depth 20mm --set Kr=-5", "must be > 0"},
           Case{base + "--depth 20mm --params " + (dir / "unknown.toml").string(),
                "unknown.toml:2:1: unknown pmla parameter 'Kx'"},
           Case{base + "--depth 20mm --params " + (dir / "broken.toml").string(), "broken.toml:2:"},
           Case{base + "--depth 20mm --params " + (dir / "missing.toml").string(), "no such file"},
           Case{base + "--depth 20mm --contact sticky", "--contact: unknown contact law"},
           Case{base + "--depth 20mm --t-end 0", "--t-end: must be"},
           Case{base + "--depth 20mm --dt 0", "--dt: must be"},
           Case{base + "--depth 20mm --rtol 2", "--rtol"},
           Case{base + "--depth 20mm --dt 1e-12", "--dt"},
           Case{"simulate --model pmla --depth 20mm --decel 3 --output /nonexistent/dir/x.csv",
                "/nonexistent/dir/x.csv"},
           Case{"simulate --model pmla --decel 3", "--depth"},
       }) {
    const auto r = RunCli(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\nstderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("hrimpact: ", 0), 0u) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
  // Nothing but the two input files is left in the folder (no temp files).
  int n = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) (void)e, ++n;
  EXPECT_EQ(n, 2);
}

TEST(CliSimulate, FailedRunDoesNotTruncateExistingOutput) {
  const auto dir = TempDir("keep");
  const auto out = dir / "keep.csv";
  WriteText(out, "precious\n");
  const auto r =
      RunCli("simulate --model pmla --depth 20mm --decel 3 --set Kr=-1 --output " + out.string());
  EXPECT_EQ(r.code, 2);
  std::ifstream in(out);
  std::string s;
  std::getline(in, s);
  EXPECT_EQ(s, "precious");
}

// CSV samples and a JSON object cannot share stdout; the JSON carries the warnings.
TEST(CliSimulate, OutputDashWithMetricsJsonIsRefusedAndJsonHasWarnings) {
  const auto r = RunCli("simulate --model pmla --depth 20mm --decel 3 --output - --metrics-json");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("--output - and --metrics-json"), std::string::npos) << r.err;
  const auto ok = RunCli("simulate --model pmla --depth 20mm --decel 3 --metrics-json");
  ASSERT_EQ(ok.code, 0) << ok.err;
  const auto j = nlohmann::json::parse(ok.out);
  ASSERT_TRUE(j.contains("warnings"));
  EXPECT_TRUE(j["warnings"].empty());
  const auto out = RunCli("simulate --model pmla --depth 40mm --decel 3 --metrics-json");
  ASSERT_EQ(out.code, 0) << out.err;
  EXPECT_FALSE(nlohmann::json::parse(out.out)["warnings"].empty()) << out.out;
}

}  // namespace
}  // namespace hrimpact
