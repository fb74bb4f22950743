// hrimpact fit: the parameter file it writes, its text and JSON, exit 3 when the model cannot be
// evaluated.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/estimation/validate.hpp"

namespace hrimpact {
namespace {

TEST(FitTest, CliFminsearchWritesParamsThatSimulateReads) {
  const auto d = testing::TempDir("fit_cli");
  ASSERT_EQ(testing::RunCli("synth --model human --depths 20mm --decels 3 --set Kr=8000 --out " +
                            d.string())
                .code,
            0);
  const auto out = d / "fit.toml";
  const auto r = testing::RunCli("fit --json --method fminsearch --criterion paper --campaign " +
                                 d.string() + " --output " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "fminsearch");
  EXPECT_LE(j["evaluations"].get<long>(), 200 * 6 + 8);
  EXPECT_GT(j["iterations"].get<long>(), 0);
  const auto s =
      testing::RunCli("simulate --model human --depth 20mm --decel 3 --params " + out.string());
  EXPECT_EQ(s.code, 0) << s.err;
  const ParamFile pf = LoadParamFile(out.string(), ModelKind::kHuman);
  EXPECT_NEAR(pf.params.Get("Kr"), j["parameters"][0]["value"].get<double>(), 1e-6 * 8000);
  EXPECT_EQ(ReadTrainList(out.string()), std::vector<std::string>{"h20_a3"});
  const auto bad = testing::RunCli("fit --weights 1,2 --campaign " + d.string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--weights"), std::string::npos);
}

// The text says whether the optimizer converged and why it stopped; sbplx counts its
// iterations; the CLI prints the library's identifiability summary.
TEST(FitTest, CliTextSaysTerminationAndCountsNloptIterations) {
  const auto d = testing::TempDir("fit_term");
  ASSERT_EQ(
      testing::RunCli("synth --model human --depths 20mm --decels 3 --out " + d.string()).code, 0);
  const auto r =
      testing::RunCli("fit --quiet --method fminsearch --max-evals 20 --campaign " + d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("NOT CONVERGED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("maximum number of"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("identifiable (determined by the data"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("95 % interval"), std::string::npos) << r.out;
  const auto s =
      testing::RunCli("fit --quiet --json --method sbplx --max-evals 80 --campaign " + d.string());
  ASSERT_EQ(s.code, 0) << s.err;
  const auto j = nlohmann::json::parse(s.out);
  EXPECT_GT(j["iterations"].get<long>(), 0);
  EXPECT_LE(j["iterations"].get<long>(), j["evaluations"].get<long>());
  EXPECT_FALSE(j["identifiability"]["summary"].empty());
}

// A start at which every simulation fails: the failures are counted, nothing is written,
// exit 3.
TEST(FitTest, FitThatCannotEvaluateTheModelExitsThree) {
  const auto d = testing::TempDir("fit_allfail");
  ASSERT_EQ(testing::RunCli("synth --model pmla --depths 20mm --decels 3 --out " + d.string()).code,
            0);
  testing::WriteText(d / "start.toml", "model = \"pmla\"\nJ = 1e-12\n");
  const auto out = d / "fit.toml";
  const auto r =
      testing::RunCli("fit --quiet --method fminsearch --max-evals 30 --campaign " + d.string() +
                      " --start " + (d / "start.toml").string() + " --output " + out.string());
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("could not evaluate the model"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("simulations failed"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// A start that cannot be simulated stops the fit at once (the default method and budget
// would otherwise try thousands of failing candidates): exit 3, one line naming the
// experiment, the status and the start values, and the flag of the start values.
TEST(FitTest, StartThatCannotBeSimulatedStopsAtOnce) {
  const auto d = testing::TempDir("fit_start_fails");
  ASSERT_EQ(testing::RunCli("synth --model pmla --depths 20mm --decels 3 --out " + d.string()).code,
            0);
  testing::WriteText(d / "start.toml", "model = \"pmla\"\nJ = 1e-12\n");
  const auto t0 = std::chrono::steady_clock::now();
  const auto r =
      testing::RunCli("fit --campaign " + d.string() + " --start " + (d / "start.toml").string() +
                      " --output " + (d / "fit.toml").string());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(r.err.rfind("hrimpact: the fit could not evaluate the model at its start values: "
                        "experiment h20_a3: ",
                        0),
            0u)
      << r.err;
  EXPECT_NE(r.err.find("J = 1e-12 kg m^2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(--start)"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_LT(seconds, 60) << "the fit ran on: " << r.err;
  EXPECT_FALSE(std::filesystem::exists(d / "fit.toml"));
}

}  // namespace
}  // namespace hrimpact
