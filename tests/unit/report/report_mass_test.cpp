// The report's robot-mass figure (report_mass.cpp): per mass the model's peak force, as
// Simulate gives it for that robot, beside ISO/TS 15066 A.3's spring model of that mass.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <variant>

#include "hrimpact/report/report.hpp"
#include "hrimpact/safety/iso.hpp"
#include "hrimpact/util/error.hpp"
#include "report/report_internal.hpp"

namespace hrimpact::report {
namespace {

TEST(ReportMass, CurvesAreTheSimulationsAndTheSpringModelOfEachMass) {
  const IsoData iso = LoadIsoData(DefaultIsoDataPath());
  const BodyRegion& region = iso.Region("lower-arm");
  const ForceLimit lim = TransientForceLimit(region, "", std::nullopt);
  MassStudyInput in;
  in.masses = {10.0, std::numeric_limits<double>::infinity()};
  in.speed_min = 0.1;
  in.speed_max = 0.5;
  in.points = 5;
  const ModelParams params(ModelKind::kPmla);
  const detail::FigureJob job = detail::MassStudyFigure(in, params, region, lim);
  const auto& chart = std::get<plot::LineChart>(job.fig.body);
  ASSERT_EQ(chart.series.size(), 5u);  // model and spring per mass, and the limit
  SimData ws;
  for (std::size_t k = 0; k < 2; ++k) {
    const plot::Series &sim = chart.series[2 * k], &spring = chart.series[2 * k + 1];
    ASSERT_EQ(sim.x.size(), 5u);
    // The spring model: F = v sqrt(mu k) with lower-arm's m_H = 2 kg, k = 40 N/mm.
    const double mu = k == 0 ? 1 / (1 / 2.0 + 1 / 10.0) : 2.0;
    for (std::size_t i = 0; i < sim.x.size(); ++i) {
      const double v = sim.x[i];
      EXPECT_NEAR(spring.y[i], v * std::sqrt(mu * 40e3), 1e-9) << k << " " << v;
      Scenario sc{.robot = RobotMotion::Decel(v * v / 6, 3.0)};
      sc.robot.robot_mass = in.masses[k];
      sc.t_end = SettledEndTime(sc.robot);
      SimOptions opt;
      opt.sampling = Sampling::None();
      EXPECT_EQ(sim.y[i], Simulate(params, sc, opt, ws).metrics.peak_force) << k << " " << v;
    }
  }
  EXPECT_EQ(chart.series[4].y.front(), 320);
  // A heavier robot pushes harder at the same speed.
  for (std::size_t i = 0; i < 5; ++i) EXPECT_LT(chart.series[0].y[i], chart.series[2].y[i]);
  in.masses = {-1};
  EXPECT_THROW(detail::MassStudyFigure(in, params, region, lim), InputError);
}

}  // namespace
}  // namespace hrimpact::report
