// The report's "Robot mass" section: peak force against contact speed for robots of
// several effective masses (docs/model.md §11), the model's beside ISO/TS 15066 A.3's
// spring model of the same mass.
#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "hrimpact/safety/iso.hpp"
#include "hrimpact/util/error.hpp"
#include "report_internal.hpp"

namespace hrimpact::report::detail {

namespace {

std::string MassLabel(double m) {
  return std::isfinite(m) ? fmt::format("m_R = {:g} kg", m) : std::string("prescribed (∞)");
}

// The motion of one point: the study's motion at contact speed v.
RobotMotion AtSpeed(const RobotMotion& base, double v, double mass) {
  RobotMotion m = base;
  if (m.kind == MotionKind::kDecel)
    m.depth = v * v / (2 * m.decel);
  else
    m.reactive.speed = v;
  m.robot_mass = mass;
  return m;
}

}  // namespace

FigureJob MassStudyFigure(const MassStudyInput& in, const ModelParams& params,
                          const BodyRegion& region, const ForceLimit& limit) {
  if (in.masses.empty() || in.points < 2 || !(in.speed_min > 0 && in.speed_max > in.speed_min))
    throw InputError("mass_study: needs masses and a speed range lo < hi with >= 2 points");
  if (in.motion.kind == MotionKind::kProfile)
    throw InputError("mass_study: a profile has no contact speed to vary (decel or reactive)");
  plot::LineChart chart{.xlabel = "contact speed v [m/s]", .ylabel = "peak force [N]"};
  chart.key = "top left";
  std::vector<double> v;
  for (int i = 0; i < in.points; ++i)
    v.push_back(in.speed_min + (in.speed_max - in.speed_min) * i / (in.points - 1));
  const Model model(params);
  SimData ws;
  SimOptions opt;
  opt.sampling = Sampling::None();
  int failed = 0;
  for (std::size_t k = 0; k < in.masses.size(); ++k) {
    const double mass = in.masses[k];
    if (!(mass > 0)) throw InputError(fmt::format("mass_study: a mass must be > 0 (got {})", mass));
    plot::Series sim{.label = MassLabel(mass) + ", model", .x = v};
    plot::Series spring{
        .label = MassLabel(mass) + ", ISO spring", .x = v, .dash = plot::Dash::kDashed};
    sim.color = spring.color = static_cast<int>(k);
    // ISO/TS 15066 A.3: F = v sqrt(mu k); a prescribed robot is its fixed body, mu = m_H.
    const double mu = std::isfinite(mass) ? ReducedMass(region.mass, mass) : region.mass;
    for (double speed : v) {
      Scenario sc;
      sc.robot = AtSpeed(in.motion, speed, mass);
      if (std::string why = sc.robot.Validate(); !why.empty())
        throw InputError(fmt::format("mass_study: {}", why));
      sc.t_end = SettledEndTime(sc.robot);
      const SimResult& r = Simulate(model, sc, opt, ws);
      failed += r.status != SimStatus::kOk;
      sim.y.push_back(r.status == SimStatus::kOk ? r.metrics.peak_force : std::nan(""));
      spring.y.push_back(speed * std::sqrt(mu * region.stiffness));
    }
    chart.series.push_back(std::move(sim));
    chart.series.push_back(std::move(spring));
  }
  chart.series.push_back({.label = fmt::format("transient limit {:g} N", limit.value),
                          .x = {v.front(), v.back()},
                          .y = {limit.value, limit.value},
                          .dash = plot::Dash::kDotted,
                          .color = static_cast<int>(in.masses.size())});
  FigureJob job;
  job.fig.name = "robot_mass";
  job.fig.title = fmt::format("Peak force vs contact speed by robot effective mass ({})",
                              ModelName(params.kind()));
  job.fig.body = std::move(chart);
  job.caption = fmt::format(
      "Peak force against contact speed for each robot effective mass m_R: the {} model's "
      "(solid; the robot a body the arm slows, docs/model.md §11) and ISO/TS 15066 A.3's "
      "spring model of the same m_R (dashed, F = v sqrt(mu k), mu = 1/(1/m_H + 1/m_R), m_H = "
      "{:g} kg, k = {:g} N/mm of {}; the prescribed robot: mu = m_H). Motion: {} at the "
      "contact speed.{}",
      ModelName(params.kind()), region.mass, region.stiffness * 1e-3, region.name,
      in.motion.kind == MotionKind::kDecel ? fmt::format("decel, a = {:g} m/s^2", in.motion.decel)
                                           : std::string("reactive"),
      failed ? fmt::format(" {} simulations failed (gaps).", failed) : std::string());
  return job;
}

std::string MassStudyIntro() {
  return "<h2 id=robot-mass>Robot mass</h2>\n<p>A power-and-force-limited robot is light: "
         "the arm slows it. Each curve is one robot effective mass m_R (docs/model.md §11), "
         "the models' results beyond the paper's validation (a prescribed robot), beside the "
         "ISO/TS 15066 Annex A.3 spring model of the same mass.</p>\n";
}

}  // namespace hrimpact::report::detail
