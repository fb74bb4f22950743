// The report's figures: the paper's time series, validation bars, peak-force maps.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "hrimpact/util/error.hpp"
#include "report/report_internal.hpp"

namespace hrimpact::report::detail {
namespace {

// ---- figures -----------------------------------------------------------------------

struct PaperFig {
  Channel channel;
  double decel;
  const char* paper;  // "Fig. 4"
  const char* what;   // "impact force"
  const char* ylabel;
  double scale;  // SI -> display
  double t_max_ms;
};

std::vector<PaperFig> PaperFigs(ModelKind m) {
  if (m == ModelKind::kPmla)
    return {{Channel::kForce, 3, "Fig. 4", "impact force", "impact force F [N]", 1, 300},
            {Channel::kOmega, 4, "Fig. 5", "elbow angular velocity",
             "angular velocity {/Symbol w} [rad/s]", 1, 400},
            {Channel::kDisp, 1, "Fig. 6", "vertical displacement",
             "displacement (away from the robot) [mm]", 1e3, 500}};
  return {{Channel::kForce, 3, "Fig. 8", "impact force", "impact force F [N]", 1, 300},
          {Channel::kVel, 2, "Fig. 9", "vertical velocity", "velocity (away from the robot) [m/s]",
           1, 400},
          {Channel::kDisp, 5, "Fig. 10", "vertical displacement",
           "displacement (away from the robot) [mm]", 1e3, 500}};
}

// Up to three depths: the smallest, the middle and the largest.
std::vector<double> PickDepths(std::vector<double> depths) {
  std::sort(depths.begin(), depths.end());
  depths.erase(std::unique(depths.begin(), depths.end(),
                           [](double a, double b) { return std::abs(a - b) < 1e-9; }),
               depths.end());
  if (depths.size() <= 3) return depths;
  return {depths.front(), depths[depths.size() / 2], depths.back()};
}

std::string SectionSubjectForFigures(const Loaded& L) {
  if (!L.in.subject.empty()) return L.in.subject;
  for (std::size_t k : L.exps)
    if (!L.campaign.experiments[k].subject.empty()) return L.campaign.experiments[k].subject;
  return "";
}

// Validation bar chart: peak-force error per experiment, train vs held-out.
FigureJob ValidationFigure(const Loaded& L, bool several_subjects, const std::string& model_name) {
  plot::BarChart bars;
  bars.xlabel = "experiment";
  bars.ylabel = "peak force error (model − measured) [%]";
  plot::BarGroup tr, ho;
  tr.label = "training";
  tr.color = 1;
  ho.label = "held-out";
  ho.color = 0;
  for (const ValidationRow& r : L.out.rows) {
    bars.categories.push_back(several_subjects && !r.subject.empty() &&
                                      r.name.rfind(r.subject, 0) != 0
                                  ? r.subject + " " + r.name
                                  : r.name);
    tr.values.push_back(r.train ? r.peak_force_err : kNaN);
    ho.values.push_back(r.train ? kNaN : r.peak_force_err);
  }
  bars.groups = {tr, ho};
  bars.reference_lines = {3.0, -3.0};
  bars.reference_label = "±3 %";
  FigureJob vb;
  vb.fig.name = fmt::format("{}_{}_validation", L.id, model_name);
  vb.fig.title = fmt::format("{}: peak force error per experiment", L.title);
  vb.fig.width = std::max(860, static_cast<int>(bars.categories.size()) * 16 + 160);
  vb.fig.body = std::move(bars);
  vb.caption = fmt::format(
      "{} — peak-force error of the model per experiment in % of the measured peak, "
      "training experiments vs held-out ones; dashed lines at ±3 %.",
      L.title);
  return vb;
}

}  // namespace

std::vector<FigureJob> SectionFigures(const Loaded& L) {
  std::vector<FigureJob> jobs;
  const std::string subject = SectionSubjectForFigures(L);
  const bool several_subjects = [&] {
    std::set<std::string> s;
    for (std::size_t k : L.exps) s.insert(L.campaign.experiments[k].subject);
    return s.size() > 1;
  }();
  const std::string model_name = L.campaign.model == ModelKind::kPmla ? "pmla" : "human";
  for (const PaperFig& pf : L.in.figures ? PaperFigs(L.campaign.model) : std::vector<PaperFig>{}) {
    // Experiments of the subject with this channel; the deceleration nearest the paper's.
    std::vector<std::size_t> cand;
    for (std::size_t j = 0; j < L.exps.size(); ++j) {
      const Experiment& e = L.campaign.experiments[L.exps[j]];
      if ((subject.empty() || e.subject == subject) && e.Has(pf.channel)) cand.push_back(j);
    }
    if (cand.empty()) continue;
    double decel = L.campaign.experiments[L.exps[cand[0]]].robot.decel;
    for (std::size_t j : cand) {
      const double a = L.campaign.experiments[L.exps[j]].robot.decel;
      if (std::abs(a - pf.decel) < std::abs(decel - pf.decel)) decel = a;
    }
    std::vector<double> depths;
    for (std::size_t j : cand)
      if (std::abs(L.campaign.experiments[L.exps[j]].robot.decel - decel) < 1e-9)
        depths.push_back(L.campaign.experiments[L.exps[j]].robot.depth);
    const std::vector<double> pick = PickDepths(depths);
    plot::LineChart chart;
    chart.xlabel = "time since contact t [ms]";
    chart.ylabel = pf.ylabel;
    chart.xrange = std::make_pair(-10.0, pf.t_max_ms);
    int color = 0;
    for (double h : pick) {
      std::size_t j = cand[0];
      for (std::size_t c : cand) {
        const Experiment& e = L.campaign.experiments[L.exps[c]];
        if (std::abs(e.robot.decel - decel) < 1e-9 && std::abs(e.robot.depth - h) < 1e-9) {
          j = c;
          break;
        }
      }
      const Experiment& e = L.campaign.experiments[L.exps[j]];
      const Traces& tr = L.traces[j];
      const int ch = static_cast<int>(pf.channel);
      plot::Series meas, model;
      meas.label = fmt::format("h = {:g} mm, measured", h * 1e3);
      meas.dash = plot::Dash::kSolid;
      meas.color = color;
      meas.width = 1.6;
      model.label = fmt::format("h = {:g} mm, model", h * 1e3);
      model.dash = plot::Dash::kDashed;
      model.color = color;
      model.width = 2.4;
      // Measured: include the pre-contact baseline (t < 0) as recorded.
      for (std::size_t i = 0; i < e.t.size(); ++i) {
        const double tms = e.t[i] * 1e3;
        if (tms < -10 || tms > pf.t_max_ms) continue;
        meas.x.push_back(tms);
        meas.y.push_back(e.q[ch][i] * pf.scale);
      }
      // The model at rest before contact (every channel is 0 there), then its samples.
      model.x = {-10.0, 0.0};
      model.y = {0.0, 0.0};
      for (std::size_t i = 0; i < tr.model[ch].size(); ++i) {
        const double tms = tr.t[i] * 1e3;
        if (tms > pf.t_max_ms) break;
        model.x.push_back(tms);
        model.y.push_back(tr.model[ch][i] * pf.scale);
      }
      chart.series.push_back(std::move(meas));
      if (!tr.model[ch].empty()) chart.series.push_back(std::move(model));
      ++color;
    }
    FigureJob job;
    const std::string chan{ChannelName(pf.channel)};
    job.fig.name = fmt::format("{}_{}_{}", L.id, model_name, chan);
    const std::string who = several_subjects || !subject.empty()
                                ? fmt::format(", subject {}", subject.empty() ? "?" : subject)
                                : "";
    job.fig.title = fmt::format("{}{}: {}, a = {:g} m/s^2 (cf. paper {})",
                                L.campaign.model == ModelKind::kPmla ? "PMLA" : "Human arm", who,
                                pf.what, decel, pf.paper);
    job.fig.body = std::move(chart);
    job.caption = fmt::format(
        "{} — {}: {} at deceleration a = {:g} m/s² and stop depths {}{}; measured "
        "(solid) vs model with the report's parameters (dashed), as the paper's {}.{}",
        L.title, job.fig.name, pf.what, decel,
        [&] {
          std::string s;
          for (std::size_t i = 0; i < pick.size(); ++i)
            s += fmt::format("{}{:g}", i ? (i + 1 == pick.size() ? " and " : ", ") : "",
                             pick[i] * 1e3);
          return s + " mm";
        }(),
        who, pf.paper, L.campaign.synthetic ? " The measurements are synthetic." : "");
    jobs.push_back(std::move(job));
  }
  if (!L.in.validation_chart) return jobs;
  jobs.push_back(ValidationFigure(L, several_subjects, model_name));
  return jobs;
}

// ---- heat maps ---------------------------------------------------------------------

Grid GridFromSweep(const SweepInput& s, std::size_t index) {
  const SweepResult& r = s.sweep;
  if (r.depths.size() < 2 || r.decels.size() < 2 ||
      r.peak_force.size() != r.depths.size() * r.decels.size())
    throw InputError(fmt::format(
        "sweeps[{}]: a heat map needs at least 2 depths and 2 decelerations (got {} x {})", index,
        r.depths.size(), r.decels.size()));
  Grid g;
  g.label = !s.title.empty() ? s.title
                             : fmt::format("{}sweep {}",
                                           r.model == "pmla"    ? "PMLA model, "
                                           : r.model == "human" ? "human arm model, "
                                                                : "",
                                           index + 1);
  g.decels = r.decels;
  for (double x : r.depths) g.depths_mm.push_back(x * 1e3);
  g.peak = r.peak_force;
  return g;
}

Grid GridFromModel(const ModelParams& params, const std::string& label) {
  Grid g;
  g.label = label;
  for (int i = 0; i <= 25; ++i) g.depths_mm.push_back(5.0 + i);
  for (int j = 0; j <= 16; ++j) g.decels.push_back(1.0 + 0.25 * j);
  SimData ws;
  SimOptions opt;
  opt.sampling = Sampling::None();
  for (double a : g.decels)
    for (double h : g.depths_mm) {
      Scenario sc;
      sc.robot.depth = h * 1e-3;
      sc.robot.decel = a;
      const SimResult& r = Simulate(params, sc, opt, ws);
      g.peak.push_back(r.status == SimStatus::kOk ? r.metrics.peak_force : kNaN);
    }
  return g;
}

FigureJob HeatFigure(const Grid& g, std::size_t index, const MapLimits& lim) {
  plot::HeatMap hm;
  hm.xlabel = "stop depth h [mm]";
  hm.ylabel = "deceleration a [m/s^2]";
  hm.zlabel = "peak force [N]";
  hm.x = g.depths_mm;
  hm.y = g.decels;
  hm.z = g.peak;
  // The limits as force levels: the transient force limit, and with an area the force
  // p·A at the transient pressure limit (the lower of the two governs the verdict).
  struct Level {
    double value;
    std::string name, color;
  };
  std::vector<Level> levels = {
      {lim.force.force, fmt::format("{} {} transient force limit", lim.standard, lim.region),
       "#d62728"}};
  if (lim.force.pressure_force)
    levels.push_back(
        {*lim.force.pressure_force,
         fmt::format("transient pressure limit x {:g} cm^2 ({})", *lim.area, lim.force.site),
         "#ff7f0e"});
  for (const Level& l : levels)
    hm.contours.push_back(
        {.level = l.value, .label = fmt::format("{}: {:g} N", l.name, l.value), .color = l.color});
  hm.box = plot::Box{kDomainDepthMin, kDomainDepthMax, kDomainDecelMin, kDomainDecelMax,
                     "validated domain of the models"};
  FigureJob job;
  job.fig.name = fmt::format("heatmap{}", index + 1);
  job.fig.title = fmt::format("Peak impact force over h × a: {}", g.label);
  job.fig.body = std::move(hm);
  double zmax = -1, hx = 0, ay = 0;
  for (std::size_t iy = 0; iy < g.decels.size(); ++iy)
    for (std::size_t ix = 0; ix < g.depths_mm.size(); ++ix) {
      const double z = g.peak[iy * g.depths_mm.size() + ix];
      if (std::isfinite(z) && z > zmax) zmax = z, hx = g.depths_mm[ix], ay = g.decels[iy];
    }
  job.caption = fmt::format(
      "{}: simulated peak impact force over stop depth h ({:g}–{:g} mm) and deceleration a "
      "({:g}–{:g} m/s²); dotted white iso-force lines; the dotted box is the models' validated "
      "domain. ",
      g.label, g.depths_mm.front(), g.depths_mm.back(), g.decels.front(), g.decels.back());
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const Level& l = levels[i];
    if (zmax < l.value)
      job.caption += fmt::format(
          "The {} ({:g} N) is not reached anywhere in this range: the largest peak force is "
          "{:.1f} N (at h = {:g} mm, a = {:g} m/s²), {:.0f} % of it, so no contour is drawn "
          "for it. ",
          l.name, l.value, zmax, hx, ay, zmax / l.value * 100);
    else
      job.caption += fmt::format("The {} line is the {} ({:g} N); scenarios beyond it exceed it. ",
                                 i == 0 ? "red" : "orange", l.name, l.value);
  }
  if (!job.caption.empty() && job.caption.back() == ' ') job.caption.pop_back();
  return job;
}

}  // namespace hrimpact::report::detail
