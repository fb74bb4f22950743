// A robot's permissible-speed map as a heat map and as the report's section (report.hpp).
#include <fmt/format.h>

#include <cmath>
#include <limits>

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

plot::Figure RobotMapFigure(const RobotMap& map, const std::string& name,
                            const std::string& title) {
  const MapGrid& g = map.grid;
  const auto [ax, ay] = PlaneAxes(g);
  const std::size_t stride[3] = {1, static_cast<std::size_t>(g.steps[0]),
                                 static_cast<std::size_t>(g.steps[0]) * g.steps[1]};
  plot::HeatMap h;
  const char* names[] = {"x", "y", "z"};
  h.xlabel = fmt::format("{} [m]", names[ax]);
  h.ylabel = fmt::format("{} [m]", names[ay]);
  const bool model = !map.model_motion.empty();
  h.zlabel = model ? "model's limit, m_R = m_u [m/s]" : "ISO speed, m_R = m_u [m/s]";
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

FigureJob RobotMapJob(const RobotMapInput& in, std::size_t index) {
  const RobotMap& m = in.map;
  const std::string title = in.title.empty() ? RobotMapTitle(m) : in.title;
  FigureJob job{RobotMapFigure(m, fmt::format("robot_map_{}", index + 1), title), ""};
  const std::string what =
      m.model_motion.empty()
          ? std::string("ISO/TS 15066 A.3 permissible transient speed")
          : fmt::format(
                "the impact model's largest contact speed whose verdict is PASS ({} "
                "motion, finite robot mass)",
                m.model_motion);
  job.caption = fmt::format(
      "{}: {} against the {} (site {}) with the robot's effective mass m_u in the direction "
      "({:.3g}, {:.3g}, {:.3g}) at each contact "
      "point, {} of {} grid points reachable (blank: not reached within the joint limits). "
      "The red line is ISO's own figure, with m_R = M/2 + m_L = {:.4g} kg: {:.4g} m/s.",
      title, what, m.region, m.site, m.direction[0], m.direction[1], m.direction[2], m.reachable,
      m.points.size(), m.iso_mass, m.iso_speed);
  return job;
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
