// hrimpact report: builds a report, refuses bad flags naming them, exit 5 without gnuplot,
// reads fit --json and sweep files into the typed studies.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.hpp"
#include "hrimpact/report/report.hpp"
#include "report_fixture.hpp"

namespace hrimpact {
namespace {

namespace fs = std::filesystem;
using testing::RunCli;

TEST(ReportCli, BuildsAndReportsErrors) {
  const testing::Fixture fx = testing::MakeFixture("report_cli");
  testing::CleanUp cleanup{fx.root};
  const std::string out = (fx.root / "out").string();
  auto r =
      RunCli(fmt::format("report --campaign {} --params {} --out {} --no-png "
                         "--link \"3D viewer=../viewer/index.html\"",
                         fx.pmla.string(), fx.pmla_params.string(), out));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(fs::path(out) / "report.html"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "figures" / "s1_pmla_force.svg"));
  EXPECT_FALSE(fs::exists(fs::path(out) / "figures" / "s1_pmla_force.png"));
  const std::string html = testing::Slurp(fs::path(out) / "report.html");
  EXPECT_NE(html.find("hrimpact report --campaign"), std::string::npos);  // its own command
  EXPECT_NE(html.find("<a href=\"../viewer/index.html\">3D viewer</a></nav>"), std::string::npos);

  // A link without TEXT=HREF is refused, naming the flag.
  r = RunCli(fmt::format("report --campaign {} --params {} --out {} --link viewer",
                         fx.pmla.string(), fx.pmla_params.string(), out + "3"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--link: expected TEXT=HREF"), std::string::npos) << r.err;

  // Missing gnuplot: exit 5, one line naming the fix.
  r = RunCli(fmt::format("report --campaign {} --params {} --out {} --gnuplot /nonexistent/gp",
                         fx.pmla.string(), fx.pmla_params.string(), out + "2"));
  EXPECT_EQ(r.code, 5);
  EXPECT_NE(r.err.find("hrimpact: gnuplot not found"), std::string::npos) << r.err;
  EXPECT_EQ(testing::Count(r.err, "\n"), 1) << r.err;

  // Per-section options must be given once per campaign.
  r = RunCli(fmt::format("report --campaign {} --campaign {} --params {} --out {}",
                         fx.pmla.string(), fx.human.string(), fx.pmla_params.string(), out));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--params"), std::string::npos) << r.err;
  // An unknown training experiment is named.
  r = RunCli(fmt::format("report --campaign {} --params {} --train h99_a9 --out {}",
                         fx.pmla.string(), fx.pmla_params.string(), out));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("h99_a9"), std::string::npos) << r.err;
}

// A relative --out that cannot be resolved (the current folder was removed) is the
// output's fault: exit 2 naming --out and why, not a numerical failure.
TEST(ReportCli, OutInARemovedCurrentFolderIsBadInput) {
  const testing::Fixture fx = testing::MakeFixture("report_gone_cwd");
  testing::CleanUp cleanup{fx.root};
  const fs::path gone = fx.root / "gone";
  fs::create_directories(gone);
  const auto r = testing::RunShell(fmt::format(
      "cd {} && rmdir {} && {} report --campaign {} --params {} --no-png --out rep", gone.string(),
      gone.string(), HRIMPACT_CLI, fx.pmla.string(), fx.pmla_params.string()));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("hrimpact: --out rep: cannot make an absolute path (", 0), 0u) << r.err;
  EXPECT_EQ(testing::Count(r.err, "\n"), 1) << r.err;
}

// --motion on report: a "Robot motion" table judging that motion with the section's
// parameters, and the flags in the reproduce command; a bad motion flag is exit 2.
TEST(ReportCli, JudgesTheRobotMotionWithEachSection) {
  const testing::Fixture fx = testing::MakeFixture("report_motion");
  testing::CleanUp cleanup{fx.root};
  const std::string out = (fx.root / "out").string();
  auto r = RunCli(
      fmt::format("report --campaign {} --params {} --out {} --no-png --figures no --area 0.2 "
                  "--motion reactive --speed 0.7 --detect-force 50N --latency 10ms --brake 3",
                  fx.pmla.string(), fx.pmla_params.string(), out));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = testing::Slurp(fs::path(out) / "report.html");
  EXPECT_NE(html.find("<h2 id=motion>Robot motion</h2>"), std::string::npos);
  EXPECT_NE(html.find("reactive: v = 0.7 m/s, F_det = 50 N"), std::string::npos);
  const std::string table = html.substr(html.find("<h2 id=motion>"));
  EXPECT_TRUE(table.find("<b>PASS</b>") != std::string::npos ||
              table.find("<b>FAIL</b>") != std::string::npos ||
              table.find("<b>INVALID</b>") != std::string::npos);
  EXPECT_NE(html.find("--motion reactive --speed 0.7 --detect-force 50N"), std::string::npos);
  r = RunCli(fmt::format("report --campaign {} --params {} --out {} --latency 10ms",
                         fx.pmla.string(), fx.pmla_params.string(), out + "2"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--latency: not used by --motion decel"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out + "2"));
}

// `report --fit FILE` reads the `fit --json` file into a typed summary: the report shows
// the same identifiability summary lines as the fit printed; a field of the wrong type
// is refused by the file and the field, before anything is written.
TEST(ReportCli, FitJsonRoundTripsThroughTheTypedSummary) {
  const testing::Fixture fx = testing::MakeFixture("report_fit");
  testing::CleanUp cleanup{fx.root};
  const fs::path fit = fx.root / "fit.json";
  auto r = RunCli(fmt::format(
      "fit --campaign {} --train h20_a3 --fit Kr,br --method fminsearch --max-evals 40 --quiet "
      "--json",
      fx.pmla.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  testing::WriteText(fit, r.out);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["termination"], "no_convergence");
  EXPECT_EQ(j["converged"], false);
  const std::string out = (fx.root / "out").string();
  r = RunCli(fmt::format("report --campaign {} --params {} --fit {} --out {} --no-png --figures no",
                         fx.pmla.string(), fx.pmla_params.string(), fit.string(), out));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string html = testing::Slurp(fs::path(out) / "report.html");
  ASSERT_FALSE(j["identifiability"]["summary"].empty());
  for (const auto& line : j["identifiability"]["summary"])
    EXPECT_NE(html.find(report::HtmlEscape(line.get<std::string>()) + "\n"), std::string::npos)
        << line;
  EXPECT_NE(html.find("<th class=l>method</th><td class=l>fminsearch</td>"), std::string::npos);
  EXPECT_NE(html.find(fmt::format("<td>{} / {}</td>", j["iterations"].get<long>(),
                                  j["simulations"].get<long>())),
            std::string::npos);

  testing::WriteText(fit, R"({"method": "robust", "iterations": "many"})");
  r = RunCli(fmt::format("report --campaign {} --params {} --fit {} --out {} --no-png",
                         fx.pmla.string(), fx.pmla_params.string(), fit.string(), out + "2"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(fit.string() + ": iterations: expected an integer"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out + "2"));

  // A sweep that is not a depth x decel grid of 2 x 2 is refused naming its file.
  const fs::path sweep = fx.root / "one.csv";
  ASSERT_EQ(RunCli(fmt::format("sweep --model pmla --depth 5mm --decel 1:2:1 --output {}",
                               sweep.string()))
                .code,
            0);
  r = RunCli(fmt::format("report --campaign {} --params {} --sweep {} --out {} --no-png",
                         fx.pmla.string(), fx.pmla_params.string(), sweep.string(), out + "3"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(sweep.string() + ": a heat map needs at least 2 depths"), std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace hrimpact
