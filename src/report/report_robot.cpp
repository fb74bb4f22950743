// A robot's permissible-speed map as a heat map and as the report's section (report.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "hrimpact/core/error.hpp"
#include "hrimpact/report/report.hpp"
#include "report/report_internal.hpp"

namespace hrimpact::report {

namespace {

// The two grid axes with more than one step (a box: the first two; the first layer of the
// third is drawn).
std::array<int, 2> PlaneAxes(const MapGrid& g) {
  std::array<int, 2> ax{-1, -1};
  int n = 0;
  for (int a = 0; a < 3 && n < 2; ++a)
    if (g.steps[a] > 1) ax[n++] = a;
  if (n < 2)
    throw InputError("robot map: a heat map needs two axes with at least 2 steps (--steps)");
  return ax;
}

}  // namespace

std::string RobotMapTitle(const RobotMap& map) {
  return fmt::format("{} at '{}', u = ({:.3g}, {:.3g}, {:.3g})", map.robot, map.tip,
                     map.direction[0], map.direction[1], map.direction[2]);
}

plot::Figure RobotMapFigure(const RobotMap& map, const std::string& name, const std::string& title,
                            bool iso) {
  const MapGrid& g = map.grid;
  const auto [ax, ay] = PlaneAxes(g);
  const std::size_t stride[3] = {1, static_cast<std::size_t>(g.steps[0]),
                                 static_cast<std::size_t>(g.steps[0]) * g.steps[1]};
  plot::HeatMap h;
  const char* names[] = {"x", "y", "z"};
  h.xlabel = fmt::format("{} [m]", names[ax]);
  h.ylabel = fmt::format("{} [m]", names[ay]);
  const bool model = !map.model.empty() && !iso;
  h.zlabel = model ? "model's limit [m/s]" : "ISO speed, m_R = m_u [m/s]";
  for (int i = 0; i < g.steps[ax]; ++i) h.x.push_back(g.Point(i * stride[ax])[ax]);
  for (int j = 0; j < g.steps[ay]; ++j) h.y.push_back(g.Point(j * stride[ay])[ay]);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int j = 0; j < g.steps[ay]; ++j)
    for (int i = 0; i < g.steps[ax]; ++i) {
      const RobotMapPoint& p = map.points[i * stride[ax] + j * stride[ay]];
      double v = nan;  // unreachable (or no passing speed found): no colour
      if (p.reachable) v = model ? p.model_speed.value_or(nan) : p.iso_speed;
      h.z.push_back(v);
    }
  h.isolines = 5;
  h.contours.push_back({.level = map.iso_speed,
                        .label = fmt::format("ISO/TS 15066 with M/2 + m_L = {:.3g} kg: {:.3g} m/s",
                                             map.iso_mass, map.iso_speed)});
  plot::Figure f;
  f.name = name;
  f.title = title;
  f.body = std::move(h);
  return f;
}

namespace detail {

std::vector<FigureJob> RobotMapJobs(const RobotMapInput& in, std::size_t index) {
  const RobotMap& m = in.map;
  const std::string title = in.title.empty() ? RobotMapTitle(m) : in.title;
  const std::string against = fmt::format(
      "against the {} (site {}) with the robot's effective mass m_u in the direction ({:.3g}, "
      "{:.3g}, {:.3g}) at each contact point, {} of {} grid points reachable (blank: not "
      "reached within the joint limits",
      m.region, m.site, m.direction[0], m.direction[1], m.direction[2], m.reachable,
      m.points.size());
  const std::string iso_line =
      fmt::format("The red line is ISO's own figure, with m_R = M/2 + m_L = {:.4g} kg: {:.4g} m/s.",
                  m.iso_mass, m.iso_speed);
  std::vector<FigureJob> jobs;
  const std::string stem = fmt::format("robot_map_{}", index + 1);
  if (!m.model.empty()) {
    FigureJob job{RobotMapFigure(m, stem, title + ": the model's limit"), ""};
    job.caption = fmt::format(
        "{}: the {} model's largest contact speed whose full verdict is PASS ({} motion, "
        "the finite robot mass m_R = m_u; searched {:.3g} to {:.3g} m/s{}) {}; or no speed "
        "passes). {}",
        title, m.model, m.model_motion, m.model_min_speed, m.model_max_speed,
        m.model_extrapolated ? ", beyond the models' validated domain: an extrapolation" : "",
        against, iso_line);
    jobs.push_back(std::move(job));
  }
  FigureJob job{RobotMapFigure(m, m.model.empty() ? stem : stem + "_iso", title, true), ""};
  job.caption = fmt::format("{}: ISO/TS 15066 A.3 permissible transient speed {}). {}", title,
                            against, iso_line);
  jobs.push_back(std::move(job));
  return jobs;
}

std::string RobotMapNumbersHtml(const RobotMapInput& in) {
  const RobotMap& m = in.map;
  double mu_lo = INFINITY, mu_hi = -INFINITY, v_lo = INFINITY, v_hi = -INFINITY;
  double s_lo = INFINITY, s_hi = -INFINITY;
  std::size_t with_speed = 0;
  std::map<std::string, std::size_t> bounds;
  for (const RobotMapPoint& p : m.points) {
    if (!p.reachable) continue;
    mu_lo = std::min(mu_lo, p.effective_mass), mu_hi = std::max(mu_hi, p.effective_mass);
    v_lo = std::min(v_lo, p.iso_speed), v_hi = std::max(v_hi, p.iso_speed);
    if (m.model.empty()) continue;
    ++bounds[p.model_bound];
    if (!p.model_speed) continue;
    ++with_speed;
    s_lo = std::min(s_lo, *p.model_speed), s_hi = std::max(s_hi, *p.model_speed);
  }
  const std::string title = in.title.empty() ? RobotMapTitle(m) : in.title;
  std::ostringstream h;
  h << "<h3>" << HtmlEscape(title) << "</h3>\n<table>\n<tr><th></th><th>effective mass "
    << "[kg]</th><th>permissible contact speed [m/s]</th></tr>\n";
  h << fmt::format(
      "<tr><td>ISO/TS 15066 A.3, m_R = M/2 + m_L</td><td>{:.3g}</td><td>{:.3f}</td>"
      "</tr>\n",
      m.iso_mass, m.iso_speed);
  if (m.reachable == 0) return h.str() + "</table>\n<p>No point of the grid is reachable.</p>\n";
  h << fmt::format(
      "<tr><td>ISO/TS 15066 A.3, m_R = m_u</td><td>{:.3g} to {:.3g}</td><td>{:.3f} "
      "to {:.3f}</td></tr>\n",
      mu_lo, mu_hi, v_lo, v_hi);
  if (!m.model.empty()) {
    const std::string range =
        with_speed == 0 ? std::string("none passes") : fmt::format("{:.3f} to {:.3f}", s_lo, s_hi);
    h << fmt::format(
        "<tr><td>{} model, {} motion, m_R = m_u</td><td>{:.3g} to {:.3g}</td><td>{}"
        "</td></tr>\n",
        m.model, m.model_motion, mu_lo, mu_hi, range);
  }
  h << "</table>\n";
  if (!m.model.empty()) {
    std::string what;
    for (const auto& [b, n] : bounds) {
      const char* meaning = b == "fail"      ? "a FAIL just beyond"
                            : b == "invalid" ? "no verdict just beyond"
                            : b == "range"   ? "the whole searched range passes"
                            : b == "none"    ? "not even the lowest searched speed passes"
                                             : "the search failed";
      what += fmt::format("{}{} point{} {} ({})", what.empty() ? "" : ", ", n, n == 1 ? "" : "s", b,
                          meaning);
    }
    h << fmt::format(
        "<p>The model's limit is hrimpact limit's search at each point with the robot's finite "
        "mass m_R = m_u (docs/model.md §11), {:.3g} to {:.3g} m/s searched{}. What bounds it: "
        "{}.</p>\n",
        m.model_min_speed, m.model_max_speed,
        m.model_extrapolated ? " (beyond the models' validated domain: an extrapolation)" : "",
        what);
  }
  return h.str();
}

std::string RobotMapsIntro() {
  return "<h2 id=robot-maps>Robot workspace maps</h2>\n<p>The robot's effective mass at the "
         "contact point, m_u = 1/(u<sup>T</sup> J<sub>v</sub> M<sup>-1</sup> "
         "J<sub>v</sub><sup>T</sup> u), from its URDF (the whole robot's mass matrix; "
         "docs/robot.md), in place of ISO/TS 15066's m_R = M/2 + m_L, over a grid of contact "
         "points reached by inverse kinematics (<code>hrimpact robot map</code>).</p>\n";
}

}  // namespace detail

}  // namespace hrimpact::report
