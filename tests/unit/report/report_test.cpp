// Figures and the HTML report: every figure exists, is non-empty and plots the expected
// number of series; report.html embeds and links every figure. The campaign fixture is
// generated here (a few experiments per model, simulated with known parameters).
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

#include "cli_support.hpp"
#include "hrimpact/core/error.hpp"
#include "hrimpact/core/simulate.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/report/plot.hpp"

namespace hrimpact {
namespace {

namespace fs = std::filesystem;
using testing::RunCli;
using testing::TempDir;
using testing::WriteText;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Removes a test's folder when the test passed (kept for inspection when it failed).
struct CleanUp {
  fs::path dir;
  ~CleanUp() {
    if (!::testing::Test::HasFailure()) {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  }
};

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// Data blocks of a gnuplot data file (Render writes one "# series" header per block).
int DataBlocks(const std::string& dat) { return Count(dat, "# series "); }

// A small campaign: the model simulated at depths x decels, logged from 40 ms before
// contact on a clock that starts at 0, with deterministic small noise on the force.
void WriteCampaign(const fs::path& dir, const ModelParams& params,
                   const std::vector<double>& depths_mm, const std::vector<double>& decels,
                   const std::string& subject) {
  fs::create_directories(dir);
  const bool pmla = params.kind() == ModelKind::kPmla;
  std::string toml = fmt::format("model = \"{}\"\nsynthetic = true\n", pmla ? "pmla" : "human");
  Workspace ws;
  for (double h : depths_mm)
    for (double a : decels) {
      const std::string name = fmt::format("h{:g}_a{:g}", h, a);
      Scenario sc;
      sc.robot.depth = h * 1e-3;
      sc.robot.decel = a;
      sc.t_end = 0.45;
      std::vector<double> times;
      for (int i = 0; i <= 450; ++i) times.push_back(i * 1e-3);
      std::vector<Sample> out;
      ASSERT_EQ(SimulateAt(params, sc, {}, ws, times, out).status, SimStatus::kOk);
      std::string csv = pmla ? "t,force,omega,disp\n" : "t,force,vel,disp\n";
      for (int i = -40; i <= 450; ++i) {
        const double t = 0.04 + i * 1e-3;
        const double noise = 0.01 * std::sin(12.9898 * (i + 50));
        if (i < 0) {
          csv += fmt::format("{:.4f},{:.6g},0,0\n", t, noise);
          continue;
        }
        const Sample& s = out[static_cast<std::size_t>(i)];
        csv += fmt::format("{:.4f},{:.9g},{:.9g},{:.9g}\n", t, s.force + noise,
                           pmla ? s.omega1 : s.vel, s.disp);
      }
      WriteText(dir / (name + ".csv"), csv);
      toml += fmt::format(
          "[[experiment]]\nname = \"{}\"\nfile = \"{}.csv\"\ndepth = {}\ndecel = {}\n{}", name,
          name, h * 1e-3, a, subject.empty() ? "" : fmt::format("subject = \"{}\"\n", subject));
    }
  WriteText(dir / "campaign.toml", toml);
}

double MaxPeak(const ModelParams& p, double h_max, double a_max) {
  Workspace ws;
  Scenario sc;
  sc.robot.depth = h_max;
  sc.robot.decel = a_max;
  return Simulate(p, sc, {}, ws).metrics.peak_force;
}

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

// The fixture: 9 PMLA experiments (decels 1, 3, 4 as the paper's Figs. 4-6) and 9 human
// experiments (2, 3, 5 as Figs. 8-10), depths 10/20/30 mm.
struct Fixture {
  fs::path root;
  fs::path pmla, human, pmla_params, human_params;
};

Fixture MakeFixture(const std::string& name) {
  Fixture fx;
  fx.root = TempDir(name);
  fx.pmla = fx.root / "pmla";
  fx.human = fx.root / "human";
  ModelParams pm(ModelKind::kPmla), hu(ModelKind::kHuman);
  pm.Set("Kr", 6000.0);
  hu.Set("Kr", 8000.0);
  WriteCampaign(fx.pmla, pm, {10, 20, 30}, {1, 3, 4}, "");
  WriteCampaign(fx.human, hu, {10, 20, 30}, {2, 3, 5}, "S1");
  // Judge them by slightly different parameters (as a fit would give).
  pm.Set("Kr", 5800.0);
  hu.Set("Kr", 8100.0);
  fx.pmla_params = fx.root / "pmla.toml";
  fx.human_params = fx.root / "human.toml";
  WriteText(fx.pmla_params, FormatParamFile(pm));
  WriteText(fx.human_params, FormatParamFile(hu));
  return fx;
}

TEST(ReportBuild, EveryFigureExistsWithItsSeriesAndIsEmbedded) {
  const Fixture fx = MakeFixture("report_build");
  CleanUp cleanup{fx.root};
  report::ReportInput in;
  // A fit's identifiability summary is shown as `fit` printed it.
  const fs::path fit_json = fx.root / "fit.json";
  WriteText(fit_json, R"({"method": "robust", "train": ["h20_a3"], "identifiability": {"summary": [
      "identifiability (Jacobian of the residuals at the optimum, log space):",
      "  AT BOUND (the optimum lies on the bound: not determined within the bounds): br"]}})");
  in.sections.push_back({.campaign_dir = fx.pmla.string(),
                         .params_file = fx.pmla_params.string(),
                         .fit_json = fit_json.string(),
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
      EXPECT_EQ(DataBlocks(dat), 6);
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
  // Validation: the training experiment is marked, the others held out.
  ASSERT_EQ(out.sections.size(), 2u);
  int train = 0;
  for (const report::ValidationRow& r : out.sections[0].rows) train += r.train;
  EXPECT_EQ(train, 1);
  EXPECT_EQ(out.sections[0].rows.size(), 9u);
}

TEST(ReportCli, BuildsAndReportsErrors) {
  const Fixture fx = MakeFixture("report_cli");
  CleanUp cleanup{fx.root};
  const std::string out = (fx.root / "out").string();
  auto r =
      RunCli(fmt::format("report --campaign {} --params {} --out {} --no-png "
                         "--link \"3D viewer=../viewer/index.html\"",
                         fx.pmla.string(), fx.pmla_params.string(), out));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(fs::path(out) / "report.html"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "figures" / "s1_pmla_force.svg"));
  EXPECT_FALSE(fs::exists(fs::path(out) / "figures" / "s1_pmla_force.png"));
  const std::string html = Slurp(fs::path(out) / "report.html");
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
  EXPECT_EQ(Count(r.err, "\n"), 1) << r.err;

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

}  // namespace
}  // namespace hrimpact
