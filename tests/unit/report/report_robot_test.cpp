// The report's robot-map section (report_robot.cpp): with the model-based limit its heat map
// and ISO's beside it, and the numbers of both.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <variant>

#include "hrimpact/report/report.hpp"
#include "report/report_internal.hpp"

namespace hrimpact::report {
namespace {

// A 2 x 2 map by hand: three reachable points, one where no speed passes.
RobotMap ModelMap() {
  RobotMap m;
  m.robot = "arm";
  m.tip = "tool";
  m.grid = {.lower = {0, 0, 0}, .upper = {1, 1, 0}, .steps = {2, 2, 1}};
  m.direction = {0, 0, -1};
  m.region = "lower-arm";
  m.site = "forearm-muscle";
  m.iso_mass = 9.85;
  m.iso_speed = 1.241;
  m.model = "human";
  m.model_motion = "reactive";
  m.model_min_speed = 0.14;
  m.model_max_speed = 5;
  m.model_extrapolated = true;
  m.points.resize(4);
  const double mu[] = {4.0, 5.0, 6.0, 0}, iso[] = {1.39, 1.35, 1.30, 0};
  const char* bound[] = {"fail", "fail", "none", ""};
  for (int i = 0; i < 3; ++i) {
    m.points[i].reachable = true;
    m.points[i].effective_mass = mu[i];
    m.points[i].iso_speed = iso[i];
    m.points[i].model_bound = bound[i];
  }
  m.points[0].model_speed = 2.72;
  m.points[1].model_speed = 2.60;
  m.reachable = 3;
  return m;
}

TEST(ReportRobot, AModelMapHasItsLimitAndIsosSpeedBesideIt) {
  const RobotMapInput in{.map = ModelMap()};
  const std::vector<detail::FigureJob> jobs = detail::RobotMapJobs(in, 0);
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[0].fig.name, "robot_map_1");
  EXPECT_EQ(jobs[1].fig.name, "robot_map_1_iso");
  const auto& model = std::get<plot::HeatMap>(jobs[0].fig.body);
  const auto& iso = std::get<plot::HeatMap>(jobs[1].fig.body);
  ASSERT_EQ(model.z.size(), 4u);
  EXPECT_EQ(model.z[0], 2.72);
  EXPECT_EQ(model.z[1], 2.60);
  EXPECT_TRUE(std::isnan(model.z[2]));  // no speed passes: no colour
  EXPECT_TRUE(std::isnan(model.z[3]));  // unreachable
  EXPECT_EQ(iso.z[2], 1.30);
  EXPECT_NE(jobs[0].caption.find("human model's largest contact speed"), std::string::npos);
  EXPECT_NE(jobs[0].caption.find("an extrapolation"), std::string::npos) << jobs[0].caption;
  const std::string html = detail::RobotMapNumbersHtml(in);
  EXPECT_NE(html.find("<td>4 to 6</td><td>1.300 to 1.390</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("<td>2.600 to 2.720</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("2 points fail"), std::string::npos) << html;
  EXPECT_NE(html.find("1 point none"), std::string::npos) << html;
}

TEST(ReportRobot, AMapWithoutAModelIsIsosSpeedAlone) {
  RobotMap m = ModelMap();
  m.model.clear();
  m.model_motion.clear();
  const RobotMapInput in{.map = m, .title = "plane"};
  const std::vector<detail::FigureJob> jobs = detail::RobotMapJobs(in, 1);
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].fig.name, "robot_map_2");
  EXPECT_EQ(std::get<plot::HeatMap>(jobs[0].fig.body).z[0], 1.39);
  const std::string html = detail::RobotMapNumbersHtml(in);
  EXPECT_EQ(html.find("model"), std::string::npos) << html;
  EXPECT_NE(html.find("<h3>plane</h3>"), std::string::npos);
}

}  // namespace
}  // namespace hrimpact::report
