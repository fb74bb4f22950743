// The HTML report: every figure exists, is non-empty and plots the expected number of
// series; report.html embeds and links every figure (the campaigns: report_fixture.hpp).
#include "hrimpact/report/report.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "hrimpact/core/simulate.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/estimation/fit.hpp"
#include "hrimpact/report/plot.hpp"
#include "hrimpact/sweep/sweep.hpp"
#include "hrimpact/util/error.hpp"
#include "report_fixture.hpp"

namespace hrimpact {
namespace {

namespace fs = std::filesystem;
using testing::CleanUp;
using testing::Count;
using testing::Fixture;
using testing::MakeFixture;
using testing::Slurp;
using testing::TempDir;
using testing::WriteText;

double MaxPeak(const ModelParams& p, double h_max, double a_max) {
  SimData ws;
  Scenario sc;
  sc.robot.depth = h_max;
  sc.robot.decel = a_max;
  return Simulate(p, sc, {}, ws).metrics.peak_force;
}

TEST(ReportBuild, EveryFigureExistsWithItsSeriesAndIsEmbedded) {
  const Fixture fx = MakeFixture("report_build");
  CleanUp cleanup{fx.root};
  report::ReportInput in;
  // A fit's identifiability summary is shown as `fit` prints it, from the typed summary.
  FitSummary fit;
  fit.method = "robust";
  fit.train = {"h20_a3"};
  fit.estimates = {{"br", "N s/m", 20, 1000, 0.001, 1000, true}};
  Identifiability& id = fit.identifiability;
  id.names = {"br"};
  id.value = {1000};
  id.unit = {"N s/m"};
  id.at_bound = {true};
  id.sensitivity = {1};
  id.singular_values = {1};
  id.correlation = {{1}};
  id.std_error = id.ci_low = id.ci_high = {std::nan("")};
  in.sections.push_back({.campaign_dir = fx.pmla.string(),
                         .params_file = fx.pmla_params.string(),
                         .fit = fit,
                         .train = {"h20_a3"}});
  in.sections.push_back({.campaign_dir = fx.human.string(),
                         .params_file = fx.human_params.string(),
                         .train = {"h20_a3"}});
  in.out_dir = (fx.root / "out").string();
  in.commands = {"hrimpact fit --campaign X"};
  const report::ReportOutput out = report::BuildReport(in);

  // 2 sections x (3 paper figures + validation bars) + 1 heat map per model.
  ASSERT_EQ(out.figures.size(), 10u);
  std::set<std::string> ids;
  const std::string html = Slurp(out.html);
  for (const report::FigureOut& f : out.figures) {
    SCOPED_TRACE(f.id);
    ids.insert(f.id);
    ASSERT_TRUE(fs::exists(f.svg));
    ASSERT_TRUE(fs::exists(f.png));
    EXPECT_GT(fs::file_size(f.svg), 2000u);
    EXPECT_GT(fs::file_size(f.png), 2000u);
    const std::string svg = Slurp(f.svg);
    const int series = plot::CountSvgSeries(svg);
    int expected = 0;
    if (f.id.find("validation") != std::string::npos) {
      expected = 2;  // training and held-out bars
    } else if (f.id.find("heatmap") != std::string::npos) {
      // image + iso-lines + their labels, + the ISO/TS 15066 contour (320 N) only if reached.
      const bool pmla_map = f.caption.find("PMLA") != std::string::npos;
      const ModelParams p =
          LoadParamFile((pmla_map ? fx.pmla_params : fx.human_params).string()).params;
      const bool reached = MaxPeak(p, 0.030, 5.0) > 320;
      expected = (reached ? 4 : 3) + 1;  // + the validated-domain box
      EXPECT_EQ(f.caption.find("not reached") != std::string::npos, !reached) << f.caption;
    } else {
      expected = 6;  // 3 depths x (measured solid, model dashed)
      const std::string dat = Slurp(fs::path(f.svg).replace_extension(".dat"));
      EXPECT_EQ(Count(dat, "# series "), 6);  // data blocks: one per series
      EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
    }
    EXPECT_EQ(series, expected);
    EXPECT_EQ(f.series, expected);
    // Embedded (inline SVG in its <figure>) and linked relatively.
    const std::string tag = "<figure id=\"fig-" + f.id + "\"";
    const auto at = html.find(tag);
    ASSERT_NE(at, std::string::npos);
    const auto end = html.find("</figure>", at);
    const std::string block = html.substr(at, end - at);
    EXPECT_NE(block.find("<svg"), std::string::npos);
    EXPECT_EQ(Count(block, "id=\"" + f.id + "-gnuplot_plot_") > 0, true);
    EXPECT_NE(block.find("href=\"figures/" + f.id + ".svg\""), std::string::npos);
    EXPECT_NE(block.find("href=\"figures/" + f.id + ".png\""), std::string::npos);
  }
  // The paper's figures of both models are there.
  for (const char* id : {"s1_pmla_force", "s1_pmla_omega", "s1_pmla_disp", "s1_pmla_validation",
                         "s2_human_force", "s2_human_vel", "s2_human_disp", "s2_human_validation"})
    EXPECT_TRUE(ids.count(id)) << id;
  EXPECT_EQ(Count(html, "<svg"), 10);
  // Self-contained: no external resources.
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org"));  // only SVG namespaces
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_NE(html.find("hrimpact fit --campaign X"), std::string::npos);
  EXPECT_NE(html.find("  AT BOUND (the optimum lies on the bound: not determined within the "
                      "bounds): br\n"),
            std::string::npos);
  for (const std::string& line : IdentifiabilitySummary(id))
    EXPECT_NE(html.find(report::HtmlEscape(line)), std::string::npos) << line;
  EXPECT_NE(html.find("At a fit bound: <b>br</b>"), std::string::npos);
  // Validation: the training experiment is marked, the others held out.
  ASSERT_EQ(out.sections.size(), 2u);
  int train = 0;
  for (const report::ValidationRow& r : out.sections[0].rows) train += r.train;
  EXPECT_EQ(train, 1);
  EXPECT_EQ(out.sections[0].rows.size(), 9u);
}

// A sweep comes in as a typed SweepResult: drawn as its heat map with its title; one
// that is not a grid of at least 2 x 2 is refused by its field.
TEST(ReportBuild, SweepHeatMapFromTypedResult) {
  const Fixture fx = MakeFixture("report_sweep");
  CleanUp cleanup{fx.root};
  report::ReportInput in;
  in.sections.push_back({.campaign_dir = fx.pmla.string(),
                         .params_file = fx.pmla_params.string(),
                         .figures = false,
                         .validation_chart = false});
  in.out_dir = (fx.root / "out").string();
  in.render.png = false;
  const std::vector<double> depth{0.005, 0.010, 0.005, 0.010}, decel{1, 1, 2, 2},
      peak{40, 60, 80, 400};
  in.sweeps.push_back({.sweep = SweepResultFromPoints(depth, decel, peak), .title = "my sweep"});
  const report::ReportOutput out = report::BuildReport(in);
  ASSERT_EQ(out.figures.size(), 1u);
  EXPECT_EQ(out.figures[0].id, "heatmap1");
  EXPECT_NE(out.figures[0].caption.find("my sweep"), std::string::npos);
  EXPECT_NE(out.figures[0].caption.find("red line"), std::string::npos);  // 400 N > 320 N
  const std::string html = Slurp(out.html);
  EXPECT_EQ(Count(html, "<svg"), 1);
  EXPECT_NE(html.find("id=\"heatmap1-gnuplot_plot_"), std::string::npos);

  in.sweeps = {
      {.sweep = SweepResultFromPoints(std::vector<double>{0.005, 0.01}, std::vector<double>{1, 1},
                                      std::vector<double>{40, 60})}};
  in.out_dir = (fx.root / "out2").string();
  try {
    report::BuildReport(in);
    ADD_FAILURE() << "a 2 x 1 sweep was drawn";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sweeps[0]: a heat map needs at least 2 depths"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(fx.root / "out2"));
}

}  // namespace
}  // namespace hrimpact
