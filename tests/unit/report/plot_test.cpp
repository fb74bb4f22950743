// Figures (src/report/plot.cpp): line charts, heat maps and bar charts rendered by gnuplot
// to SVG, PNG and their data; a missing gnuplot and an invalid figure are refused.
#include "hrimpact/report/plot.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "hrimpact/core/error.hpp"
#include "test_files.hpp"

namespace hrimpact {
namespace {

namespace fs = std::filesystem;
using testing::CleanUp;
using testing::Count;
using testing::Slurp;
using testing::TempDir;
using testing::WriteText;

// Data blocks of a gnuplot data file (Render writes one "# series" header per block).
int DataBlocks(const std::string& dat) { return Count(dat, "# series "); }

TEST(ReportPlot, LineChartSvgPngAndSeriesCount) {
  const fs::path dir = TempDir("report_plot_lines");
  CleanUp cleanup{dir};
  plot::Figure f;
  f.name = "lines";
  f.title = "test, a = 3 m/s^2";
  plot::LineChart c;
  c.xlabel = "time [ms]";
  c.ylabel = "force [N]";
  for (int k = 0; k < 5; ++k) {
    plot::Series s;
    s.label = fmt::format("series {}", k);
    s.dash = k % 2 ? plot::Dash::kDashed : plot::Dash::kSolid;
    for (int i = 0; i < 50; ++i) {
      s.x.push_back(i);
      s.y.push_back(std::sin(i * 0.1 + k));
    }
    c.series.push_back(s);
  }
  f.body = c;
  const plot::Rendered r = plot::Render(f, dir.string());
  EXPECT_EQ(r.series, 5);
  ASSERT_TRUE(fs::exists(r.svg));
  ASSERT_TRUE(fs::exists(r.png));
  EXPECT_GT(fs::file_size(r.png), 1000u);
  const std::string svg = Slurp(r.svg);
  EXPECT_EQ(plot::CountSvgSeries(svg), 5);
  EXPECT_EQ(DataBlocks(Slurp(r.data)), 5);
  EXPECT_NE(svg.find("force [N]"), std::string::npos);  // axis label with its unit
  EXPECT_EQ(Slurp(r.png).substr(1, 3), "PNG");
  // Dashed series: gnuplot's SVG marks them with a dash array.
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  // No temporary files left behind.
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(ReportPlot, HeatMapDrawsAContourOnlyInRange) {
  const fs::path dir = TempDir("report_plot_heat");
  CleanUp cleanup{dir};
  plot::Figure f;
  f.name = "heat";
  f.title = "z";
  plot::HeatMap h;
  h.xlabel = "x [mm]";
  h.ylabel = "y [m/s^2]";
  h.zlabel = "peak force [N]";
  for (int i = 0; i < 6; ++i) h.x.push_back(5.0 * (i + 1));
  for (int j = 0; j < 5; ++j) h.y.push_back(j + 1.0);
  for (double y : h.y)
    for (double x : h.x) h.z.push_back(x * y);
  h.contours.push_back({.level = 60, .label = "in range"});
  h.contours.push_back({.level = 320, .label = "out of range"});
  f.body = h;
  const plot::Rendered r = plot::Render(f, dir.string());
  ASSERT_EQ(r.contours_drawn.size(), 1u);
  EXPECT_EQ(r.contours_drawn[0], 60);
  ASSERT_EQ(r.contours_out_of_range.size(), 1u);
  EXPECT_EQ(r.series, 4);  // image, iso-lines, their labels, the one limit in range
  EXPECT_EQ(plot::CountSvgSeries(Slurp(r.svg)), 4);
}

TEST(ReportPlot, BarChartSeriesAreGroups) {
  const fs::path dir = TempDir("report_plot_bars");
  CleanUp cleanup{dir};
  plot::Figure f;
  f.name = "bars";
  f.title = "errors";
  plot::BarChart b;
  b.xlabel = "experiment";
  b.ylabel = "error [%]";
  b.categories = {"h5_a1", "h10_a1", "h20_a3"};
  plot::BarGroup train, held;
  train.label = "training";
  held.label = "held-out";
  train.values = {NAN, 0.5, NAN};
  held.values = {-1.0, NAN, 2.0};
  b.groups = {train, held};
  b.reference_lines = {3, -3};
  f.body = b;
  const plot::Rendered r = plot::Render(f, dir.string());
  EXPECT_EQ(r.series, 2);
  const std::string svg = Slurp(r.svg);
  EXPECT_EQ(plot::CountSvgSeries(svg), 2);
  EXPECT_NE(svg.find("h10_a1"), std::string::npos);  // underscores kept literally
}

TEST(ReportPlot, MissingGnuplotIsAClearError) {
  const fs::path dir = TempDir("report_plot_missing");
  CleanUp cleanup{dir};
  plot::Figure f;
  f.name = "x";
  plot::LineChart c;
  c.series.push_back({.label = "a", .x = {0, 1}, .y = {0, 1}});
  f.body = c;
  plot::RenderOptions o;
  o.gnuplot = (dir / "no-such-gnuplot").string();
  try {
    plot::Render(f, dir.string(), o);
    FAIL() << "expected PlotError";
  } catch (const plot::PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot not found"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gnuplot-nox"), std::string::npos) << e.what();
  }
  EXPECT_THROW(plot::FindGnuplot(o), plot::PlotError);
}

TEST(ReportPlot, InvalidFiguresAreInputErrors) {
  const fs::path dir = TempDir("report_plot_invalid");
  CleanUp cleanup{dir};
  plot::Figure f;
  f.name = "bad name";
  plot::LineChart c;
  c.series.push_back({.label = "a", .x = {0, 1}, .y = {0, 1}});
  f.body = c;
  EXPECT_THROW(plot::Render(f, dir.string()), InputError);
  f.name = "ok";
  std::get<plot::LineChart>(f.body).series[0].y = {0};
  EXPECT_THROW(plot::Render(f, dir.string()), InputError);
}

}  // namespace
}  // namespace hrimpact
