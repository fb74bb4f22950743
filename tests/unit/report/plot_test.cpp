// Figures (src/report/plot.cpp): line charts, heat maps and bar charts rendered by gnuplot
// to SVG, PNG and their data; a missing gnuplot and an invalid figure are refused.
#include "hrimpact/report/plot.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "hrimpact/util/error.hpp"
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

// A figure called `name` and the fresh folder it is rendered into (removed afterwards).
struct Canvas {
  explicit Canvas(const std::string& name) : dir(TempDir("report_plot_" + name)), cleanup{dir} {
    fig.name = name;
    fig.title = name + ", a = 3 m/s^2";
  }
  template <class Body>
  plot::Rendered Render(Body body, const plot::RenderOptions& options = {}) {
    fig.body = std::move(body);
    return plot::Render(fig, dir.string(), options);
  }
  fs::path dir;
  CleanUp cleanup;
  plot::Figure fig;
};

// A chart with its axis labels.
template <class Chart>
Chart Axes(const char* x, const char* y) {
  Chart c;
  c.xlabel = x;
  c.ylabel = y;
  return c;
}

TEST(ReportPlot, LineChartSvgPngAndSeriesCount) {
  Canvas cv("lines");
  plot::LineChart c = Axes<plot::LineChart>("time [ms]", "force [N]");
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
  const plot::Rendered r = cv.Render(c);
  EXPECT_EQ(r.series, 5);
  ASSERT_TRUE(fs::exists(r.svg));
  ASSERT_TRUE(fs::exists(r.png));
  EXPECT_GT(fs::file_size(r.png), 1000u);
  const std::string svg = Slurp(r.svg);
  EXPECT_EQ(r.svg_text, svg);  // the text to inline is the file's
  EXPECT_EQ(plot::CountSvgSeries(svg), 5);
  EXPECT_EQ(DataBlocks(Slurp(r.data)), 5);
  EXPECT_NE(svg.find("force [N]"), std::string::npos);  // axis label with its unit
  EXPECT_EQ(Slurp(r.png).substr(1, 3), "PNG");
  // Dashed series: gnuplot's SVG marks them with a dash array.
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  // No temporary files left behind.
  for (const auto& e : fs::directory_iterator(cv.dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(ReportPlot, HeatMapDrawsAContourOnlyInRange) {
  Canvas cv("heat");
  plot::HeatMap h = Axes<plot::HeatMap>("x [mm]", "y [m/s^2]");
  h.zlabel = "peak force [N]";
  for (int i = 0; i < 6; ++i) h.x.push_back(5.0 * (i + 1));
  for (int j = 0; j < 5; ++j) h.y.push_back(j + 1.0);
  for (double y : h.y)
    for (double x : h.x) h.z.push_back(x * y);
  h.contours.push_back({.level = 60, .label = "in range"});
  h.contours.push_back({.level = 320, .label = "out of range"});
  const plot::Rendered r = cv.Render(h);
  ASSERT_EQ(r.contours_drawn.size(), 1u);
  EXPECT_EQ(r.contours_drawn[0], 60);
  ASSERT_EQ(r.contours_out_of_range.size(), 1u);
  EXPECT_EQ(r.series, 4);  // image, iso-lines, their labels, the one limit in range
  EXPECT_EQ(plot::CountSvgSeries(Slurp(r.svg)), 4);
}

TEST(ReportPlot, BarChartSeriesAreGroups) {
  Canvas cv("bars");
  plot::BarChart b = Axes<plot::BarChart>("experiment", "error [%]");
  b.categories = {"h5_a1", "h10_a1", "h20_a3"};
  plot::BarGroup train, held;
  train.label = "training";
  held.label = "held-out";
  train.values = {NAN, 0.5, NAN};
  held.values = {-1.0, NAN, 2.0};
  b.groups = {train, held};
  b.reference_lines = {3, -3};
  const plot::Rendered r = cv.Render(b);
  EXPECT_EQ(r.series, 2);
  const std::string svg = Slurp(r.svg);
  EXPECT_EQ(plot::CountSvgSeries(svg), 2);
  EXPECT_NE(svg.find("h10_a1"), std::string::npos);  // underscores kept literally
}

TEST(ReportPlot, MissingGnuplotIsAClearError) {
  Canvas cv("missing");
  plot::LineChart c;
  c.series.push_back({.label = "a", .x = {0, 1}, .y = {0, 1}});
  plot::RenderOptions o;
  o.gnuplot = (cv.dir / "no-such-gnuplot").string();
  try {
    cv.Render(c, o);
    FAIL() << "expected PlotError";
  } catch (const plot::PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot not found"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gnuplot-nox"), std::string::npos) << e.what();
  }
  EXPECT_THROW(plot::FindGnuplot(o), plot::PlotError);
}

TEST(ReportPlot, InvalidFiguresAreInputErrors) {
  Canvas cv("invalid");
  cv.fig.name = "bad name";
  plot::LineChart c;
  c.series.push_back({.label = "a", .x = {0, 1}, .y = {0, 1}});
  EXPECT_THROW(cv.Render(c), InputError);
  cv.fig.name = "ok";
  c.series[0].y = {0};
  EXPECT_THROW(cv.Render(c), InputError);
}

}  // namespace
}  // namespace hrimpact
