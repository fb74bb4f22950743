// Figures rendered with gnuplot: line charts (measured solid vs model dashed), bar
// charts and heat maps with contours, written as SVG and PNG.
//
// For each figure NAME the module writes, in the output folder:
//   NAME.dat  the plotted data (one gnuplot data block per series, "# series: LABEL")
//   NAME.gp   the gnuplot script (re-runnable by hand: `cd DIR && gnuplot NAME.gp`)
//   NAME.svg  and NAME.png (terminals svg and pngcairo)
// then runs gnuplot on the script. Values are plotted as given: the caller converts to
// the display units named in the axis labels (e.g. "time [ms]", "force [N]").
//
//   hrimpact::plot::Figure fig{.name = "pmla_force", .title = "Impact force, a = 3 m/s^2"};
//   hrimpact::plot::LineChart chart{.xlabel = "time [ms]", .ylabel = "force [N]"};
//   chart.series.push_back({.label = "h = 20 mm measured", .x = t, .y = f});
//   fig.body = chart;
//   hrimpact::plot::Rendered out = hrimpact::plot::Render(fig, "out/figures");
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace hrimpact::plot {

/// gnuplot is missing or failed. The message is one line and says how to fix it.
class PlotError : public std::runtime_error {
 public:
  explicit PlotError(const std::string& message) : std::runtime_error(message) {}
};

/// Line pattern of a series.
enum class Dash { kSolid, kDashed, kDashDot, kDotted };

/// One plotted curve (x and y in display units, same length; NaN values leave gaps).
struct Series {
  std::string label;      ///< legend entry (empty: no legend entry)
  std::vector<double> x;  ///< abscissae
  std::vector<double> y;  ///< ordinates
  Dash dash = Dash::kSolid;
  int color = -1;      ///< index into the colour cycle; -1: the series' position
  double width = 2.0;  ///< line width [gnuplot units]
};

/// Curves over a common pair of axes.
struct LineChart {
  std::string xlabel;  ///< with the unit, e.g. "time since contact [ms]"
  std::string ylabel;  ///< e.g. "impact force [N]"
  std::vector<Series> series;
  std::optional<std::pair<double, double>> xrange;  ///< default: gnuplot autoscale
  std::optional<std::pair<double, double>> yrange;
  std::string key = "top right";  ///< gnuplot `set key` position
};

/// One coloured group of bars of a BarChart (e.g. "training" or "held-out").
struct BarGroup {
  std::string label;  ///< legend entry
  /// One value per category; NaN: this group has no bar at that category.
  std::vector<double> values;
  int color = -1;  ///< colour cycle index; -1: the group's position
};

/// Bars at categories (one bar per category and group with a value; groups that share
/// categories are drawn side by side).
struct BarChart {
  std::string xlabel;
  std::string ylabel;
  std::vector<std::string> categories;  ///< tick labels, in order
  std::vector<BarGroup> groups;
  std::vector<double> reference_lines;  ///< horizontal dashed lines (e.g. +-3 %), not series
  std::string reference_label;          ///< text at the first reference line
};

/// A level line of a HeatMap (drawn only when the level lies within the data's range).
struct ContourLevel {
  double level = 0;   ///< in the z unit
  std::string label;  ///< legend entry, e.g. "ISO/TS 15066 lower arm, transient 320 N"
  std::string color = "#d62728";
  double width = 3.0;
};

/// A rectangle drawn over a HeatMap (e.g. the models' validated domain), in x/y units.
struct Box {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  std::string label;  ///< legend entry
};

/// z over a rectangular grid x × y (z[iy * x.size() + ix]), with level lines.
struct HeatMap {
  std::string xlabel, ylabel, zlabel;
  std::vector<double> x;               ///< grid abscissae, ascending
  std::vector<double> y;               ///< grid ordinates, ascending
  std::vector<double> z;               ///< x.size() * y.size() values
  int isolines = 6;                    ///< thin labelled iso-lines at round levels (0: none)
  std::vector<ContourLevel> contours;  ///< emphasized levels (e.g. a safety limit)
  std::optional<Box> box;              ///< a dotted rectangle with a legend entry
};

/// One figure.
struct Figure {
  std::string name;   ///< file stem: [A-Za-z0-9_-]+
  std::string title;  ///< printed above the plot
  std::variant<LineChart, BarChart, HeatMap> body;
  int width = 860;   ///< [px]
  int height = 520;  ///< [px]
};

/// How figures are rendered.
struct RenderOptions {
  /// gnuplot executable; empty: $HRIMPACT_GNUPLOT if set, else "gnuplot" on PATH.
  std::string gnuplot;
  bool svg = true;
  bool png = true;
};

/// What Render() wrote.
struct Rendered {
  std::string name;
  std::string svg;       ///< path of NAME.svg (empty when not requested)
  std::string svg_text;  ///< its text, to inline in a page (empty when not requested)
  std::string png;       ///< path of NAME.png (empty when not requested)
  std::string data;      ///< path of NAME.dat
  std::string script;    ///< path of NAME.gp
  int series = 0;        ///< number of plotted series (what the SVG's plot groups count)
  /// Contour levels of a HeatMap that were drawn / skipped because the data never
  /// reaches them (the caption should say so).
  std::vector<double> contours_drawn, contours_out_of_range;
};

/// Writes NAME.dat and NAME.gp into `dir` (which must exist) and runs gnuplot to make
/// NAME.svg and NAME.png. Throws PlotError when gnuplot is missing ("gnuplot not found
/// ...: install gnuplot-nox or set HRIMPACT_GNUPLOT") or fails (its first error line),
/// InputError for an invalid figure (bad name, mismatched lengths, empty data).
Rendered Render(const Figure& figure, const std::string& dir, const RenderOptions& options = {});

/// The gnuplot script and data Render() would write, without running anything.
struct Script {
  std::string data;    ///< content of NAME.dat
  std::string script;  ///< content of NAME.gp
  int series = 0;
  std::vector<double> contours_drawn, contours_out_of_range;
  std::vector<std::string> plots;  ///< the elements of the script's `plot` command
};
Script MakeScript(const Figure& figure, const RenderOptions& options = {});

/// The gnuplot executable Render() would use, checked to run (`gnuplot --version`).
/// Throws PlotError when it cannot be run.
std::string FindGnuplot(const RenderOptions& options = {});

/// Number of plotted series in an SVG made by gnuplot (its `gnuplot_plot_N` groups).
int CountSvgSeries(std::string_view svg);

/// `text` as one gnuplot string literal that gnuplot cannot interpret as code, for every
/// label the figures carry (titles, legend entries, tick labels: text from campaign
/// files, file names and flags). Single quotes: gnuplot substitutes nothing inside them
/// (no backquote commands, no @macros, no backslash escapes); `'` is doubled; control
/// characters (a newline would end the command) become spaces and bytes that are not
/// UTF-8 become '?'. `enhanced`: the enhanced-text specials _ @ & ~ \ are escaped so
/// that they print as themselves (^ and {} keep their meaning: "m/s^2").
std::string GnuplotString(std::string_view text, bool enhanced);

/// Round contour levels ("nice" numbers: 1, 2, 2.5, 5 x 10^k) splitting [lo, hi] into
/// about `n` steps; only levels strictly inside (lo, hi).
std::vector<double> NiceLevels(double lo, double hi, int n);

}  // namespace hrimpact::plot
