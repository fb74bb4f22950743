// Figures with gnuplot: data + script files, then one gnuplot run per figure.
#include "hrimpact/report/plot.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <mutex>
#include <sstream>
#include <utility>

#include "hrimpact/util/error.hpp"
#include "hrimpact/util/file_io.hpp"
#include "util/message_text.hpp"

extern char** environ;

namespace hrimpact::plot {
namespace {

namespace fs = std::filesystem;

// Okabe–Ito colour-blind safe cycle (black moved to the end).
constexpr std::array<const char*, 8> kColors = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                "#E69F00", "#56B4E9", "#F0E442", "#000000"};

const char* Color(int index, std::size_t position) {
  const std::size_t i = index >= 0 ? static_cast<std::size_t>(index) : position;
  return kColors[i % kColors.size()];
}

int DashType(Dash d) {
  switch (d) {
    case Dash::kSolid:
      return 1;
    case Dash::kDashed:
      return 2;
    case Dash::kDashDot:
      return 4;
    case Dash::kDotted:
      return 3;
  }
  return 1;
}

std::string Quote(std::string_view text) { return GnuplotString(text, true); }
std::string QuotePlain(std::string_view text) { return GnuplotString(text, false); }

// Text in a `#` comment line of a script or data file: one line.
std::string CommentText(std::string_view text) {
  std::string s = GnuplotString(text, false);
  return s.substr(1, s.size() - 2);
}

std::string Num(double v) {
  if (!std::isfinite(v)) return "NaN";
  return fmt::format("{:.9g}", v);
}

// A colour given by the caller goes into the script: #RRGGBB only.
void CheckColor(const std::string& color) {
  if (color.size() != 7 || color[0] != '#' ||
      !std::all_of(color.begin() + 1, color.end(),
                   [](char c) { return std::isxdigit(static_cast<unsigned char>(c)); }))
    throw InputError(
        fmt::format("contour colour '{}': expected #RRGGBB", detail::ShownInMessage(color)));
}

// A `set key` position goes into the script: gnuplot's words only.
void CheckKey(const std::string& key) {
  if (!std::all_of(key.begin(), key.end(),
                   [](char c) { return (c >= 'a' && c <= 'z') || c == ' '; }))
    throw InputError(
        fmt::format("key position '{}': letters and spaces only", detail::ShownInMessage(key)));
}

void CheckName(const std::string& name) {
  if (name.empty() || !std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
      }))
    throw InputError(fmt::format("figure name '{}': use letters, digits, '_' and '-' only", name));
}

void Preamble(std::ostringstream& gp, const Figure& f) {
  gp << "# " << f.name << ": " << CommentText(f.title) << "\n"
     << "# Made by hrimpact (src/report/plot.cpp). Re-run by hand: gnuplot " << f.name << ".gp\n"
     << "if (!exists(\"outstem\")) outstem = " << QuotePlain(f.name) << "\n"
     << "if (!exists(\"formats\")) formats = \"svg png\"\n"
     << "datafile = " << QuotePlain(f.name + ".dat") << "\n"
     << "set encoding utf8\n"
     << "set title " << Quote(f.title) << " font \",13\"\n"
     << "set border lw 1.2\n"
     << "set grid lc rgb \"#dddddd\" lw 1\n";
  if (!std::holds_alternative<HeatMap>(f.body))
    gp << "set xtics nomirror out\nset ytics nomirror out\nset border 3\n";
  else
    gp << "set tics out\nset border 15\nunset grid\n";
}

void Outputs(std::ostringstream& gp, const Figure& f, const std::vector<std::string>& plots) {
  gp << "\n# Output: one terminal per requested format, same plot.\n"
     << "do for [ext in formats] {\n"
     << "  if (ext eq \"svg\") {\n"
     << "    set terminal svg size " << f.width << "," << f.height
     << " dynamic enhanced font \"Helvetica,13\" background \"white\"\n"
     << "  } else {\n"
     << "    set terminal pngcairo size " << f.width << "," << f.height
     << " enhanced font \"Sans,11\" background \"white\"\n"
     << "  }\n"
     << "  set output outstem.\".\".ext\n"
     << "  plot ";
  for (std::size_t i = 0; i < plots.size(); ++i) gp << (i ? ", \\\n       " : "") << plots[i];
  gp << "\n"
     << "  unset output\n"
     << "}\n";
}

// The script with its series count and the text written into its data and commands.
Script Finished(Script s, int series, const std::ostringstream& dat, const std::ostringstream& gp) {
  s.series = series;
  s.data = dat.str();
  s.script = gp.str();
  return s;
}

Script LineScript(const Figure& f, const LineChart& c) {
  Script s;
  std::ostringstream dat, gp;
  if (c.series.empty()) throw InputError(fmt::format("figure {}: no series", f.name));
  for (std::size_t i = 0; i < c.series.size(); ++i) {
    const Series& se = c.series[i];
    if (se.x.size() != se.y.size())
      throw InputError(fmt::format("figure {}: series '{}' has {} x but {} y values", f.name,
                                   se.label, se.x.size(), se.y.size()));
    const bool any =
        std::any_of(se.y.begin(), se.y.end(), [](double v) { return std::isfinite(v); });
    if (!any) throw InputError(fmt::format("figure {}: series '{}' is empty", f.name, se.label));
    if (i) dat << "\n\n";
    dat << "# series " << i << ": " << CommentText(se.label) << "\n";
    for (std::size_t k = 0; k < se.x.size(); ++k)
      dat << Num(se.x[k]) << ' ' << Num(se.y[k]) << '\n';
  }
  CheckKey(c.key);
  Preamble(gp, f);
  gp << "set xlabel " << Quote(c.xlabel) << "\n"
     << "set ylabel " << Quote(c.ylabel) << "\n"
     << "set key " << c.key << " box samplen 3.5 spacing 1.1 font \",11\"\n";
  if (c.xrange)
    gp << "set xrange [" << Num(c.xrange->first) << ":" << Num(c.xrange->second) << "]\n";
  if (c.yrange)
    gp << "set yrange [" << Num(c.yrange->first) << ":" << Num(c.yrange->second) << "]\n";
  gp << "set xzeroaxis lt 1 lc rgb \"#999999\" lw 1\n";
  // Headroom above the curves for the key (autoscaled y only).
  if (!c.yrange && c.key.find("top") != std::string::npos)
    gp << "set offsets 0, 0, graph 0.32, 0\n";
  for (std::size_t i = 0; i < c.series.size(); ++i) {
    const Series& se = c.series[i];
    std::string title = se.label.empty() ? "notitle" : "title " + Quote(se.label);
    s.plots.push_back(
        fmt::format("datafile index {} using 1:2 with lines lw {} dt {} lc rgb '{}' {}", i,
                    Num(se.width), DashType(se.dash), Color(se.color, i), title));
  }
  return Finished(std::move(s), static_cast<int>(c.series.size()), dat, gp);
}

Script BarScript(const Figure& f, const BarChart& c) {
  Script s;
  std::ostringstream dat, gp;
  const std::size_t n = c.categories.size();
  if (n == 0 || c.groups.empty()) throw InputError(fmt::format("figure {}: no bars", f.name));
  for (const BarGroup& g : c.groups)
    if (g.values.size() != n)
      throw InputError(fmt::format("figure {}: bar group '{}' has {} values for {} categories",
                                   f.name, g.label, g.values.size(), n));
  // Side-by-side offsets where several groups have a bar at the same category.
  std::vector<int> per_cat(n, 0);
  std::size_t max_per = 1;
  for (std::size_t k = 0; k < n; ++k) {
    for (const BarGroup& g : c.groups) per_cat[k] += std::isfinite(g.values[k]) ? 1 : 0;
    max_per = std::max<std::size_t>(max_per, per_cat[k]);
  }
  const double width = 0.8 / static_cast<double>(max_per);
  std::vector<int> placed(n, 0);
  int drawn = 0;
  std::vector<std::size_t> nonempty;
  for (std::size_t gi = 0; gi < c.groups.size(); ++gi) {
    const BarGroup& g = c.groups[gi];
    bool any = false;
    std::ostringstream block;
    block << "# series " << drawn << ": " << CommentText(g.label) << "\n";
    for (std::size_t k = 0; k < n; ++k) {
      if (!std::isfinite(g.values[k])) continue;
      const double pos = static_cast<double>(k) + (placed[k] - (per_cat[k] - 1) / 2.0) * width;
      ++placed[k];
      block << Num(pos) << ' ' << Num(g.values[k]) << '\n';
      any = true;
    }
    if (!any) continue;  // a group without bars is not plotted (no empty legend entry)
    if (drawn) dat << "\n\n";
    dat << block.str();
    nonempty.push_back(gi);
    ++drawn;
  }
  if (!drawn) throw InputError(fmt::format("figure {}: no finite bar values", f.name));
  Preamble(gp, f);
  gp << "set xlabel " << Quote(c.xlabel) << "\n"
     << "set ylabel " << Quote(c.ylabel) << "\n"
     << "set key top right box font \",11\"\n"
     << "set style fill solid 0.85 border lc rgb \"#333333\"\n"
     << "set boxwidth " << Num(width * 0.95) << "\n"
     << "set xrange [-0.7:" << Num(static_cast<double>(n) - 0.3) << "]\n"
     << "set xzeroaxis lt 1 lc rgb \"#333333\" lw 1\n"
     << "set grid noxtics ytics\n";
  const int font = n > 40 ? 8 : (n > 20 ? 9 : 11);
  gp << "set xtics noenhanced rotate by 90 right font \"," << font << "\" (";
  for (std::size_t k = 0; k < n; ++k)
    gp << (k ? ", " : "") << QuotePlain(c.categories[k]) << " " << k;
  gp << ")\n";
  for (std::size_t i = 0; i < c.reference_lines.size(); ++i) {
    const double y = c.reference_lines[i];
    gp << "set arrow from graph 0, first " << Num(y) << " to graph 1, first " << Num(y)
       << " nohead dt 2 lw 1.5 lc rgb \"#555555\" front\n";
    if (i == 0 && !c.reference_label.empty())
      gp << "set label " << Quote(c.reference_label) << " at graph 0.01, first " << Num(y)
         << " offset 0,0.6 font \",10\" textcolor rgb \"#555555\" front\n";
  }
  for (std::size_t i = 0; i < nonempty.size(); ++i) {
    const BarGroup& g = c.groups[nonempty[i]];
    s.plots.push_back(fmt::format("datafile index {} using 1:2 with boxes lc rgb '{}' title {}", i,
                                  Color(g.color, nonempty[i]), Quote(g.label)));
  }
  return Finished(std::move(s), drawn, dat, gp);
}

Script HeatScript(const Figure& f, const HeatMap& h) {
  Script s;
  std::ostringstream dat, gp;
  const std::size_t nx = h.x.size(), ny = h.y.size();
  if (nx < 2 || ny < 2)
    throw InputError(fmt::format("figure {}: a heat map needs at least 2 x 2 grid points", f.name));
  if (h.z.size() != nx * ny)
    throw InputError(
        fmt::format("figure {}: {} z values for a {} x {} grid", f.name, h.z.size(), nx, ny));
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : h.z)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(lo <= hi)) throw InputError(fmt::format("figure {}: no finite z values", f.name));
  dat << "# series 0: " << CommentText(h.zlabel + " over " + h.xlabel + " x " + h.ylabel) << "\n";
  for (std::size_t iy = 0; iy < ny; ++iy) {
    for (std::size_t ix = 0; ix < nx; ++ix)
      dat << Num(h.x[ix]) << ' ' << Num(h.y[iy]) << ' ' << Num(h.z[iy * nx + ix]) << '\n';
    dat << '\n';
  }
  Preamble(gp, f);
  const double dx = (h.x.back() - h.x.front()) / static_cast<double>(nx - 1);
  const double dy = (h.y.back() - h.y.front()) / static_cast<double>(ny - 1);
  gp << "set xlabel " << Quote(h.xlabel) << "\n"
     << "set ylabel " << Quote(h.ylabel) << "\n"
     << "set cblabel " << Quote(h.zlabel) << "\n"
     << "set xrange [" << Num(h.x.front() - dx / 2) << ":" << Num(h.x.back() + dx / 2) << "]\n"
     << "set yrange [" << Num(h.y.front() - dy / 2) << ":" << Num(h.y.back() + dy / 2) << "]\n"
     << "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n"
     << "set key bmargin center horizontal box font \",11\"\n"
     << "set bmargin 6\n"
     << "set rmargin 14\n"  // the colour box and its label (gnuplot's default clips a long one)
     << "set view map\n";
  std::vector<std::string> plots = {"datafile index 0 using 1:2:3 with image notitle"};
  int series = 1;
  const std::vector<double> iso =
      h.isolines > 0 ? NiceLevels(lo, hi, h.isolines) : std::vector<double>{};
  auto table = [&](const std::string& var, const std::vector<double>& levels) {
    gp << "set contour base\nunset surface\nset cntrparam linear\nset cntrparam levels discrete ";
    for (std::size_t i = 0; i < levels.size(); ++i) gp << (i ? "," : "") << Num(levels[i]);
    gp << "\nset table " << var << "\nsplot datafile index 0 using 1:2:3 with lines notitle\n"
       << "unset table\nunset contour\nset surface\n";
  };
  if (!iso.empty()) {
    table("$iso", iso);
    double step = iso.size() > 1 ? iso[1] - iso[0] : 0;
    // The unit is the z label's, in brackets at its end ("model's limit [m/s]" -> m/s).
    const std::size_t ub = h.zlabel.rfind('['), ue = h.zlabel.rfind(']');
    const std::string unit =
        ub != std::string::npos && ue > ub ? h.zlabel.substr(ub + 1, ue - ub - 1) : "";
    std::string label = step > 0 ? fmt::format("iso-lines every {} {}", Num(step), unit)
                                 : fmt::format("iso-line {} {}", Num(iso[0]), unit);
    while (!label.empty() && label.back() == ' ') label.pop_back();
    plots.push_back("$iso using 1:2 with lines lw 1.5 lc rgb '#ffffff' dt 2 title " + Quote(label));
    // Their values, written on each line (one label per contour segment).
    plots.push_back(
        "$iso using 1:2:(sprintf('%g', $3)) every ::6::6 with labels font ',10' "
        "textcolor rgb '#ffffff' notitle");
    series += 2;
  }
  for (std::size_t i = 0; i < h.contours.size(); ++i) {
    const ContourLevel& c = h.contours[i];
    CheckColor(c.color);
    if (!(c.level > lo && c.level < hi)) {
      s.contours_out_of_range.push_back(c.level);
      // Say so on the figure itself, under the title.
      // The line break is gnuplot's own "\n" between two literal strings.
      gp << "set title " << Quote(f.title) << ".\"\\n\"."
         << Quote(
                fmt::format("{{/*0.8 {}: not reached (range {:.3g} to {:.3g})}}", c.label, lo, hi))
         << " font \",13\"\n";
      continue;
    }
    const std::string var = fmt::format("$lim{}", i);
    table(var, {c.level});
    plots.push_back(fmt::format("{} using 1:2 with lines lw {} lc rgb '{}' title {}", var,
                                Num(c.width), c.color, Quote(c.label)));
    s.contours_drawn.push_back(c.level);
    ++series;
  }
  if (h.box) {
    const Box& b = *h.box;
    for (double v : {b.x0, b.x1, b.y0, b.y1})
      if (!std::isfinite(v))
        throw InputError(fmt::format("figure {}: box corner not finite", f.name));
    gp << "$box << EOD\n"
       << Num(b.x0) << ' ' << Num(b.y0) << '\n'
       << Num(b.x1) << ' ' << Num(b.y0) << '\n'
       << Num(b.x1) << ' ' << Num(b.y1) << '\n'
       << Num(b.x0) << ' ' << Num(b.y1) << '\n'
       << Num(b.x0) << ' ' << Num(b.y0) << "\nEOD\n";
    plots.push_back("$box using 1:2 with lines lw 2 dt 3 lc rgb '#ffffff' title " + Quote(b.label));
    ++series;
  }
  s.plots = plots;
  return Finished(std::move(s), series, dat, gp);
}

std::string GnuplotPath(const RenderOptions& o) {
  if (!o.gnuplot.empty()) return o.gnuplot;
  if (const char* env = std::getenv("HRIMPACT_GNUPLOT"); env && *env) return env;
  return "gnuplot";
}

// Runs argv in `cwd` with stdout+stderr to `log` (empty: /dev/null); returns the exit
// status, or -1 with errno-derived `why` when the program could not be started. The
// child gets default signal handling and mask (the CLI blocks and ignores some), and
// is terminated with the process at a signal exit.
int Run(const std::vector<std::string>& args, const std::string& cwd, const std::string& log,
        std::string& why) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&fa, cwd.c_str());
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(
      &fa, STDOUT_FILENO, log.empty() ? "/dev/null" : log.c_str(),
      log.empty() ? O_WRONLY : O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW, 0600);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGXFSZ}) sigaddset(&defaults, sig);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  int rc;
  {
    // Registered before a signal exit can miss it.
    std::lock_guard<std::mutex> lock(temps::Mutex());
    rc = posix_spawnp(&pid, argv[0], &fa, &attr, argv.data(), environ);
  }
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    why = std::strerror(rc);
    return -1;
  }
  temps::AddChild(pid);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      temps::ForgetChild(pid);
      why = std::strerror(errno);
      return -1;
    }
  }
  temps::ForgetChild(pid);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  why = "killed by a signal";
  return 128;
}

// The first `max` bytes of gnuplot's log (its messages; never large).
std::string ReadLog(const std::string& path, std::size_t max = 1 << 16) {
  std::string out(max, '\0');
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return "";
  std::size_t got = 0;
  for (ssize_t n; got < max && (n = ::read(fd, out.data() + got, max - got)) > 0;)
    got += static_cast<std::size_t>(n);
  ::close(fd);
  out.resize(got);
  return out;
}

// A fresh folder `.gnuplot.XXXXXX` in `parent`, removed with its content at scope exit
// (and at a signal exit).
struct PrivateDir {
  explicit PrivateDir(const fs::path& parent) {
    std::string tmpl = (parent / ".gnuplot.XXXXXX").string();
    std::lock_guard<std::mutex> lock(temps::Mutex());
    if (!::mkdtemp(tmpl.data()))
      throw InputError(fmt::format("{}: cannot create a folder for gnuplot ({})", parent.string(),
                                   std::strerror(errno)));
    path = tmpl;
    name = fs::path(tmpl).filename().string();
    temps::Add(path);
  }
  ~PrivateDir() {
    std::lock_guard<std::mutex> lock(temps::Mutex());
    std::error_code ec;
    fs::remove_all(path, ec);
    temps::Forget(path);
  }
  std::string path, name;
};

std::string NotFound(const std::string& exe, const std::string& why) {
  return fmt::format(
      "gnuplot not found ('{}': {}): the figures need it; install it (Debian/Ubuntu: "
      "apt-get install gnuplot-nox) or set HRIMPACT_GNUPLOT=/path/to/gnuplot",
      exe, why);
}

}  // namespace

std::string GnuplotString(std::string_view text, bool enhanced) {
  std::string out = "'";
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t len = detail::Utf8Length(text, i);
    if (len == 0) {  // not UTF-8: the SVG would not be valid XML
      out += '?';
      ++i;
      continue;
    }
    if (detail::IsControlAt(text, i, len)) {  // a newline would end the command
      out += ' ';
      i += len;
      continue;
    }
    const char c = text[i];
    if (c == '\'')
      out += "''";
    else if (enhanced && (c == '_' || c == '@' || c == '&' || c == '~' || c == '\\'))
      out += std::string("\\") + c;
    else
      out.append(text.substr(i, len));
    i += len;
  }
  return out + "'";
}

std::vector<double> NiceLevels(double lo, double hi, int n) {
  std::vector<double> out;
  if (!(hi > lo) || n <= 0 || !std::isfinite(lo) || !std::isfinite(hi)) return out;
  const double raw = (hi - lo) / n;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  for (double v = std::ceil(lo / step) * step; v < hi; v += step) {
    const double r = std::round(v / step) * step;
    if (r > lo && r < hi) out.push_back(r);
  }
  return out;
}

int CountSvgSeries(std::string_view svg) {
  // Distinct ids: an opaque key is drawn twice, repeating the groups of its entries.
  constexpr std::string_view kTag = "id=\"gnuplot_plot_";
  std::vector<std::string_view> ids;
  for (std::size_t p = svg.find(kTag); p != std::string_view::npos; p = svg.find(kTag, p + 1)) {
    const std::size_t b = p + kTag.size();
    const std::size_t e = svg.find('"', b);
    if (e == std::string_view::npos) break;
    const std::string_view id = svg.substr(b, e - b);
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
  }
  return static_cast<int>(ids.size());
}

Script MakeScript(const Figure& figure, const RenderOptions& options) {
  (void)options;
  CheckName(figure.name);
  Script s = std::visit(
      [&](const auto& body) -> Script {
        using T = std::decay_t<decltype(body)>;
        if constexpr (std::is_same_v<T, LineChart>)
          return LineScript(figure, body);
        else if constexpr (std::is_same_v<T, BarChart>)
          return BarScript(figure, body);
        else
          return HeatScript(figure, body);
      },
      figure.body);
  std::ostringstream gp;
  gp << s.script;
  Outputs(gp, figure, s.plots);
  s.script = gp.str();
  return s;
}

std::string FindGnuplot(const RenderOptions& options) {
  const std::string exe = GnuplotPath(options);
  std::string why;
  const int rc = Run({exe, "--version"}, "", "", why);
  if (rc == -1) throw PlotError(NotFound(exe, why));
  if (rc != 0) throw PlotError(NotFound(exe, fmt::format("'--version' exited with {}", rc)));
  return exe;
}

Rendered Render(const Figure& figure, const std::string& dir, const RenderOptions& options) {
  const Script s = MakeScript(figure, options);
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(fmt::format("{}: output folder does not exist", dir));
  const fs::path d(dir);
  Rendered r;
  r.name = figure.name;
  r.series = s.series;
  r.contours_drawn = s.contours_drawn;
  r.contours_out_of_range = s.contours_out_of_range;
  r.data = (d / (figure.name + ".dat")).string();
  r.script = (d / (figure.name + ".gp")).string();
  WriteFileAtomic(r.data, s.data);
  WriteFileAtomic(r.script, s.script);
  std::string formats;
  if (options.svg) formats += "svg";
  if (options.png) formats += formats.empty() ? "png" : " png";
  if (formats.empty()) return r;
  const std::string exe = GnuplotPath(options);
  // gnuplot writes into a private folder (mkdtemp, mode 0700) that nobody else can plant
  // a link in; the figures are renamed out of it when complete.
  const PrivateDir priv(d);
  const std::string stem = priv.name + "/" + figure.name;
  const std::string log = (d / priv.name / "gnuplot.log").string();
  std::string why;
  const int rc = Run(
      {exe, "-e", fmt::format("outstem='{}'; formats='{}'", stem, formats), figure.name + ".gp"},
      dir, fs::absolute(log).string(), why);
  const std::string out = ReadLog(log);
  if (rc == -1) throw PlotError(NotFound(exe, why));
  if (rc != 0) {
    // gnuplot's message: the line after the offending command (its "line N: ..." part).
    std::string first;
    std::istringstream lines(out);
    for (std::string l; std::getline(lines, l);)
      if (l.find("line ") != std::string::npos || l.find("rror") != std::string::npos) {
        first = l;
        break;
      }
    if (first.empty()) first = out.substr(0, out.find('\n'));
    throw PlotError(fmt::format("gnuplot failed on {} (exit {}): {}", r.script, rc,
                                detail::ShownInMessage(first, 200, true)));
  }
  auto publish = [&](const char* ext, std::string& path, std::string* text) {
    const fs::path from = d / (stem + ext), to = d / (figure.name + ext);
    if (!fs::exists(from, ec) || fs::file_size(from, ec) == 0)
      throw PlotError(
          fmt::format("gnuplot wrote no {} for {} ({})", ext, r.script,
                      detail::ShownInMessage(out.substr(0, out.find('\n')), 200, true)));
    struct stat st {};
    if (::lstat(to.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
      throw InputError(fmt::format("{}: not a regular file: not replaced", to.string()));
    if (text) *text = ReadFileBounded(from.string(), kMaxCsvFileBytes, "an SVG figure");
    fs::rename(from, to, ec);
    if (ec) throw PlotError(fmt::format("{}: cannot replace file: {}", to.string(), ec.message()));
    path = to.string();
  };
  if (options.svg) publish(".svg", r.svg, &r.svg_text);
  if (options.png) publish(".png", r.png, nullptr);
  return r;
}

}  // namespace hrimpact::plot
