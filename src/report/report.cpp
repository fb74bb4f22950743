// The HTML report: validation of campaigns against parameter sets, the page.
#include "hrimpact/report/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "hrimpact/core/simulate.hpp"
#include "hrimpact/core/version.hpp"
#include "hrimpact/data/campaign.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/estimation/criterion.hpp"
#include "hrimpact/estimation/validate.hpp"
#include "hrimpact/report/citation.hpp"
#include "hrimpact/safety/iso.hpp"
#include "hrimpact/util/error.hpp"
#include "hrimpact/util/file_io.hpp"
#include "report/report_internal.hpp"
#include "util/message_text.hpp"

namespace hrimpact::report {
namespace {

using namespace detail;

// ---- model evaluation on an experiment's samples -----------------------------------

Traces Evaluate(const ModelParams& params, const Experiment& e, SimData& ws) {
  Traces tr;
  for (std::size_t i = 0; i < e.t.size(); ++i) {
    if (e.t[i] < 0) continue;
    tr.t.push_back(e.t[i]);
    for (int c = 0; c < kNumChannels; ++c)
      if (e.Has(static_cast<Channel>(c))) tr.meas[c].push_back(e.q[c][i]);
  }
  if (tr.t.size() < 2)
    throw InputError(
        fmt::format("{}: experiment '{}' has fewer than 2 samples after contact", e.file, e.name));
  Scenario sc;
  sc.robot = e.robot;
  sc.t_end = tr.t.back();
  std::vector<Sample> out;
  SimOptions opt;
  if (!SimulateExperiment(params, sc, tr.t, opt, ws, out).ok)
    return tr;  // no model traces (the table says why)
  for (int c = 0; c < kNumChannels; ++c) {
    if (!e.Has(static_cast<Channel>(c))) continue;
    tr.model[c].reserve(out.size());
    for (const Sample& s : out) tr.model[c].push_back(ChannelValue(s, static_cast<Channel>(c)));
  }
  return tr;
}

Loaded LoadSection(const Section& s, std::size_t index) {
  Loaded L;
  L.in = s;
  L.campaign = LoadCampaign(s.campaign_dir);
  L.params = LoadParamFile(s.params_file, L.campaign.model).params;
  if (!s.true_params_file.empty())
    L.truth = LoadParamFile(s.true_params_file, L.campaign.model).params;
  std::vector<std::string> train = s.train;
  if (train.empty() && s.fit) train = s.fit->train;
  if (train.empty()) train = ReadTrainList(s.params_file);
  for (const std::string& t : train) {
    if (!L.campaign.Find(t))
      throw InputError(fmt::format("train: no experiment '{}' in {}", t, s.campaign_dir));
    L.train.insert(t);
  }
  for (std::size_t i = 0; i < L.campaign.experiments.size(); ++i)
    if (s.subject.empty() || L.campaign.experiments[i].subject == s.subject) L.exps.push_back(i);
  if (L.exps.empty())
    throw InputError(fmt::format("{}: no experiments{}", s.campaign_dir,
                                 s.subject.empty() ? "" : " of subject '" + s.subject + "'"));
  L.title =
      !s.title.empty()
          ? s.title
          : fmt::format("{} — {}", L.campaign.model == ModelKind::kPmla ? "PMLA" : "Human arm",
                        fs::path(s.campaign_dir).filename().string());
  L.id = fmt::format("s{}", index + 1);
  return L;
}

// Validation numbers from hrimpact::Validate (the same as `hrimpact validate`); the
// model's traces on the measured samples for the figures.
void Validate(Loaded& L) {
  SimData ws;
  L.out.title = L.title;
  L.out.model = L.campaign.model;
  Campaign sub = L.campaign;
  sub.experiments.clear();
  for (std::size_t k : L.exps) {
    sub.experiments.push_back(L.campaign.experiments[k]);
    L.traces.push_back(Evaluate(L.params, L.campaign.experiments[k], ws));
  }
  const std::vector<std::string> train(L.train.begin(), L.train.end());
  const ValidationReport rep = hrimpact::Validate(sub, L.params, train);
  for (std::size_t j = 0; j < rep.rows.size(); ++j) {
    const hrimpact::ValidationRow& v = rep.rows[j];
    ValidationRow r;
    r.name = v.name;
    r.subject = sub.experiments[j].subject;
    r.depth = v.depth;
    r.decel = v.decel;
    r.train = v.train;
    r.peak_force_meas = v.peak_force_meas;
    r.peak_force_model = v.peak_force_model;
    r.peak_force_err = v.err_force_pct;
    r.max_disp_meas = v.has_disp ? v.max_disp_meas : kNaN;
    r.max_disp_model = v.has_disp ? v.max_disp_model : kNaN;
    r.max_disp_err = v.has_disp ? v.err_disp_pct : kNaN;
    r.peak_vel_meas = v.has_vel ? v.peak_vel_meas : kNaN;
    r.peak_vel_model = v.has_vel ? v.peak_vel_model : kNaN;
    r.peak_vel_err = v.has_vel ? v.err_vel_pct : kNaN;
    r.rmse_force = v.rmse[static_cast<int>(Channel::kForce)];
    r.failure = v.failure;
    L.out.rows.push_back(r);
  }
  const bool held = rep.held_out.count > 0;
  L.out.held_out_max_abs_force_err = held ? rep.held_out.max_force : kNaN;
  L.out.held_out_max_abs_disp_err = held ? rep.held_out.max_disp : kNaN;
  L.out.held_out_mean_abs_force_err = held ? rep.held_out.mean_force : kNaN;
  L.out.held_out_mean_abs_disp_err = held ? rep.held_out.mean_disp : kNaN;
}

}  // namespace

std::string HtmlEscape(std::string_view text) { return hrimpact::detail::EscapeMarkup(text); }

namespace {

// The page's head: title, provenance line, introduction, navigation.
void WritePageHead(std::ostream& h, const ReportInput& input, const std::vector<Loaded>& secs) {
  h << "<!DOCTYPE html>\n<html lang=en><head><meta charset=utf-8>\n<title>"
    << HtmlEscape(input.title)
    << "</title>\n<meta name=viewport content=\"width=device-width, initial-scale=1\">\n<style>"
    << kCss << "</style></head><body>\n<h1>" << HtmlEscape(input.title) << "</h1>\n"
    << "<p class=small>Made by hrimpact " << kVersion
    << " (robot end-effector / human lower-arm impact models"
       " of "
    << HtmlEscape(std::string(kSourcePaper))
    << "; docs/model.md). Self-contained: no script, no network; the figures are"
       " inlined and also saved as "
    << (input.render.png ? "SVG and PNG" : "SVG") << " under <code>figures/</code>.</p>\n";
  if (!input.intro.empty()) h << "<p>" << HtmlEscape(input.intro) << "</p>\n";
  h << "<nav>";
  for (const Loaded& L : secs) h << "<a href=\"#" << L.id << "\">" << HtmlEscape(L.title) << "</a>";
  if (input.motion) h << "<a href=\"#motion\">Robot motion</a>";
  if (input.mass_study) h << "<a href=\"#robot-mass\">Robot mass</a>";
  h << "<a href=\"#heatmaps\">Peak-force maps</a>";
  if (!input.robot_maps.empty()) h << "<a href=\"#robot-maps\">Robot workspace maps</a>";
  h << "<a href=\"#reproduce\">Reproduce</a>";
  for (const auto& [text, href] : input.links)
    h << "<a href=\"" << HtmlEscape(href) << "\">" << HtmlEscape(text) << "</a>";
  h << "</nav>\n";
}

// The summary table: one row per section.
void WriteSummary(std::ostream& h, const std::vector<Loaded>& secs) {
  h << "<h2 id=summary>Summary</h2>\n<table><tr><th class=l>section</th><th class=l>model</th>"
       "<th class=l>campaign</th><th>experiments</th><th>training</th><th class=l>fit method</th>"
       "<th>iterations / simulations</th><th>held-out mean / max |peak F err| [%]</th>"
       "<th>held-out mean / max |max disp err| [%]</th></tr>\n";
  for (const Loaded& L : secs) {
    const int ntrain = static_cast<int>(std::count_if(
        L.out.rows.begin(), L.out.rows.end(), [](const ValidationRow& r) { return r.train; }));
    h << "<tr><td class=l><a href=\"#" << L.id << "\">" << HtmlEscape(L.title)
      << "</a></td><td class=l>" << ModelName(L.campaign.model) << "</td><td class=l><code>"
      << HtmlEscape(L.in.campaign_dir) << "</code>" << (L.campaign.synthetic ? " (synthetic)" : "")
      << "</td><td>" << L.out.rows.size() << "</td><td>" << ntrain << "</td><td class=l>"
      << (L.in.fit ? HtmlEscape(L.in.fit->method) : "–") << "</td><td>"
      << (L.in.fit ? fmt::format("{} / {}", L.in.fit->iterations, L.in.fit->simulations) : "–")
      << "</td><td>" << Fixed2(L.out.held_out_mean_abs_force_err) << " / "
      << Fixed2(L.out.held_out_max_abs_force_err) << "</td><td>"
      << Fixed2(L.out.held_out_mean_abs_disp_err) << " / "
      << Fixed2(L.out.held_out_max_abs_disp_err) << "</td></tr>\n";
  }
  h << "</table>\n<p class=small>The paper's fminsearch fits took 669 iterations / 1097 "
       "simulations (PMLA, 8 parameters) and 547 / 966 (human arm, 6 parameters), each on one "
       "experiment.</p>\n";
}

// A section's description, parameters, fit, identifiability and validation table.
void WriteSectionText(std::ostream& h, const Loaded& L) {
  h << "<h2 id=" << L.id << ">" << HtmlEscape(L.title) << "</h2>\n<p>Campaign <code>"
    << HtmlEscape(L.in.campaign_dir) << "</code> (" << L.exps.size() << " experiments"
    << (L.in.subject.empty() ? "" : ", subject " + HtmlEscape(L.in.subject)) << ")"
    << (L.campaign.synthetic ? ", <b>synthetic</b> (made by <code>hrimpact synth</code>)" : "")
    << "; parameters <code>" << HtmlEscape(L.in.params_file) << "</code>.</p>\n";
  h << "<p>"
    << (L.campaign.model == ModelKind::kPmla
            ? "PMLA: the passive mechanical lower arm, one elbow joint with a pneumatic "
              "damper and Stribeck friction (stick/slip), tissue as a Kelvin–Voigt "
              "spring-damper; the robot's motion is forced (docs/model.md §1–3)."
            : "Human arm: two joints (shoulder, elbow) with damping and stick/slip "
              "muscle resistance, tissue as a Kelvin–Voigt spring-damper; the robot's "
              "motion is forced (docs/model.md §1, 2, 4).")
    << "</p>\n<h3>Parameters</h3>\n"
    << ParamTable(L) << FitBlock(L) << "<h3>Identifiability</h3>\n"
    << IdentifiabilityNotes(L)
    << "<h3>Validation</h3>\n<p class=small>Model simulated on each experiment's measured "
       "samples after contact (t ≥ 0); errors are (model − measured) in % of the measured "
       "value; |err| &gt; 3 % in red; training rows shaded.</p>\n"
    << ValidationTable(L.out);
}

// The heat maps' introduction: the region's transient limit and the validated domain.
void WriteHeatmapsIntro(std::ostream& h, const ReportInput& input, const IsoData& iso,
                        const BodyRegion& region, const ForceLimit& lim) {
  h << "<h2 id=heatmaps>Peak-force maps and the ISO/TS 15066 limit</h2>\n<p>Transient "
       "contact limit of the body region <i>"
    << HtmlEscape(region.name) << "</i>: F = " << Fmt(lim.force) << " N ("
    << HtmlEscape(iso.standard) << ", " << HtmlEscape(iso.tables) << "; twice the quasi-static "
    << Fmt(region.force_qs) << " N)";
  if (lim.pressure_force)
    h << "; with the contact area A = " << Fmt(*input.iso_area) << " cm² the transient pressure "
      << "limit of site <i>" << HtmlEscape(lim.site)
      << "</i> allows F = p·A = " << Fmt(*lim.pressure_force) << " N, so the " << lim.governing
      << " limit governs (" << Fmt(lim.value) << " N)";
  h << ". The dotted box is the models' validated domain (" << kDomainDepthMin << "–"
    << kDomainDepthMax << " mm × " << kDomainDecelMin << "–" << kDomainDecelMax << " m/s²).</p>\n";
}

}  // namespace

ReportOutput BuildReport(const ReportInput& input) {
  if (input.sections.empty()) throw InputError("sections: at least one campaign is required");
  if (input.out_dir.empty()) throw InputError("out_dir: an output folder is required");
  plot::FindGnuplot(input.render);  // fail early, before any simulation
  // Everything is written into a fresh folder that replaces OUT only when complete.
  OutputFolder folder(input.out_dir, "out_dir");
  const fs::path out_dir(folder.path());
  const fs::path fig_dir = out_dir / "figures";
  std::error_code ec;
  fs::create_directories(fig_dir, ec);
  if (ec)
    throw InputError(fmt::format("out_dir: cannot create {}: {}", fig_dir.string(), ec.message()));

  std::vector<Loaded> secs;
  for (std::size_t i = 0; i < input.sections.size(); ++i) {
    secs.push_back(LoadSection(input.sections[i], i));
    Validate(secs.back());
  }

  // ISO/TS 15066 transient force limit for the heat maps' contour.
  const IsoData iso = LoadIsoData(input.iso_file.empty() ? DefaultIsoDataPath() : input.iso_file);
  const BodyRegion& region = iso.Region(input.iso_region);
  MapLimits maps;
  maps.force = TransientForceLimit(region, input.iso_site, input.iso_area);
  maps.region = region.name;
  maps.standard = iso.standard;
  maps.area = input.iso_area;
  const ForceLimit& lim = maps.force;

  ReportOutput out;
  std::vector<std::string> svgs;                             // per figure, to inline
  std::map<std::string, std::vector<std::size_t>> sec_figs;  // section id -> figures
  auto render = [&](FigureJob& job) {
    plot::Rendered r = plot::Render(job.fig, fig_dir.string(), input.render);
    out.figures.push_back({job.fig.name, job.caption, r.svg, r.png, r.series});
    svgs.push_back(std::move(r.svg_text));
    return out.figures.size() - 1;
  };
  for (Loaded& L : secs) {
    if (!L.in.figures && !L.in.validation_chart) continue;
    for (FigureJob& job : SectionFigures(L)) sec_figs[L.id].push_back(render(job));
  }
  std::vector<std::size_t> heat;
  if (!input.sweeps.empty()) {
    for (std::size_t i = 0; i < input.sweeps.size(); ++i) {
      FigureJob job = HeatFigure(GridFromSweep(input.sweeps[i], i), i, maps);
      heat.push_back(render(job));
    }
  } else {
    std::set<ModelKind> done;
    for (const Loaded& L : secs) {
      if (!done.insert(L.campaign.model).second) continue;
      FigureJob job = HeatFigure(
          GridFromModel(
              L.params,
              fmt::format("{} model ({})",
                          L.campaign.model == ModelKind::kPmla ? "PMLA" : "human arm", L.title)),
          heat.size(), maps);
      heat.push_back(render(job));
    }
  }

  std::vector<std::vector<std::size_t>> robot_maps;
  for (std::size_t i = 0; i < input.robot_maps.size(); ++i) {
    robot_maps.emplace_back();
    for (FigureJob& job : RobotMapJobs(input.robot_maps[i], i))
      robot_maps.back().push_back(render(job));
  }

  std::optional<std::size_t> mass_fig;
  if (input.mass_study) {
    if (secs.empty()) throw InputError("mass_study: needs a section (its parameters)");
    FigureJob job = MassStudyFigure(*input.mass_study, secs.front().params, region, lim);
    mass_fig = render(job);
  }

  // ---- the page ----
  std::ostringstream h;
  WritePageHead(h, input, secs);
  WriteSummary(h, secs);

  for (const Loaded& L : secs) {
    WriteSectionText(h, L);
    if (sec_figs.count(L.id)) {
      h << "<h3>Figures</h3>\n";
      for (std::size_t i : sec_figs[L.id]) h << FigureHtml(out.figures[i], svgs[i], out_dir);
    }
  }
  if (input.motion) h << MotionHtml(input, secs, iso);
  if (mass_fig)
    h << MassStudyIntro() << FigureHtml(out.figures[*mass_fig], svgs[*mass_fig], out_dir);
  WriteHeatmapsIntro(h, input, iso, region, lim);
  for (std::size_t i : heat) h << FigureHtml(out.figures[i], svgs[i], out_dir);
  if (!input.robot_maps.empty()) h << RobotMapsIntro();
  for (std::size_t m = 0; m < robot_maps.size(); ++m) {
    h << RobotMapNumbersHtml(input.robot_maps[m]);
    for (std::size_t i : robot_maps[m]) h << FigureHtml(out.figures[i], svgs[i], out_dir);
  }
  h << "<h2 id=reproduce>Reproduce</h2>\n<p>The commands that made this report (from the "
       "repository root):</p>\n<pre>";
  for (const std::string& c : input.commands) h << HtmlEscape(c) << "\n";
  h << "</pre>\n<p class=small>Every figure can be re-drawn by hand from its data and script: "
       "<code>cd figures &amp;&amp; gnuplot NAME.gp</code>.</p>\n</body></html>\n";
  WriteFileAtomic((out_dir / "report.html").string(), h.str());
  folder.Commit();
  // The paths as they are now: under OUT, no longer under the temp folder.
  const fs::path final_dir(input.out_dir);
  auto moved = [&](std::string& p) {
    if (!p.empty()) p = (final_dir / fs::path(p).lexically_relative(out_dir)).string();
  };
  out.html = (final_dir / "report.html").string();
  for (FigureOut& f : out.figures) moved(f.svg), moved(f.png);
  for (const Loaded& L : secs) out.sections.push_back(L.out);
  return out;
}

}  // namespace hrimpact::report
