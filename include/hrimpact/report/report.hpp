// The HTML report: a campaign judged by a parameter set, with the paper's figures.
//
// BuildReport() loads each section's campaign and parameters, simulates every experiment
// on its measured samples, writes the figures (hrimpact/plot.hpp: SVG + PNG + data +
// gnuplot script) into OUT/figures/ and a self-contained OUT/report.html (inline CSS, the
// SVGs inlined; no script, no network) with: a summary table, per section the model and
// parameter table (units, fit statistics), the validation table, the figures, the
// identifiability notes, and the commands that reproduce it. The studies come in typed:
// a section's fit as the FitSummary that Fit() returned, a heat map's sweep as a
// SweepResult; the library reads no fit or sweep file back (the CLI does, `report --fit`
// and `--sweep`).
//
//   hrimpact::report::ReportInput in;
//   const hrimpact::FitSummary fit = hrimpact::Fit(campaign, train, start, options);
//   in.sections.push_back({.campaign_dir = "data/campaigns/pmla", .params_file = "fit.toml",
//                          .fit = fit});
//   in.sweeps.push_back({.sweep = hrimpact::SweepResultFromRows(plan, rows)});
//   in.out_dir = "out/report";
//   hrimpact::report::ReportOutput out = hrimpact::report::BuildReport(in);
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hrimpact/core/motion.hpp"
#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"
#include "hrimpact/estimation/fit.hpp"
#include "hrimpact/report/plot.hpp"
#include "hrimpact/robot/map.hpp"
#include "hrimpact/sweep/sweep.hpp"

namespace hrimpact::report {

/// One campaign and the parameters it is judged by.
struct Section {
  std::string campaign_dir;  ///< folder with campaign.toml
  std::string params_file;   ///< parameter file (e.g. `hrimpact fit --output`)
  /// Optional: the fit that made the parameters: its statistics (method, iterations,
  /// simulations, criterion, training experiments), estimates and identifiability.
  std::optional<FitSummary> fit;
  std::string title;    ///< heading; empty: "<model> — <campaign folder>"
  std::string subject;  ///< only this subject's experiments (empty: all)
  /// Training experiments (marked "train"; the others are held out). Empty: the fit's,
  /// else the parameter file's [meta] train list, else none.
  std::vector<std::string> train;
  /// Optional: the parameters that generated a synthetic campaign, shown beside the
  /// fitted ones (fitted-vs-true column).
  std::string true_params_file;
  bool figures = true;           ///< draw this section's time-series figures (the paper's)
  bool validation_chart = true;  ///< draw its validation bar chart
};

/// A sweep result to draw as a heat map of peak force over depth x deceleration.
struct SweepInput {
  SweepResult sweep;  ///< at least 2 depths and 2 decelerations
  std::string title;  ///< empty: "<model> model, sweep <index>"
};

/// A robot's permissible-speed map (hrimpact robot map) to draw as a heat map.
struct RobotMapInput {
  RobotMap map;
  std::string title;  ///< the figure's title; empty: RobotMapTitle
};

/// The robot's effective mass (docs/model.md §11): peak force against contact speed for
/// each mass, the model's beside ISO/TS 15066 A.3's spring model F = v sqrt(mu k) of the
/// same m_R (mu = 1/(1/m_H + 1/m_R), m_H and k of the report's region).
struct MassStudyInput {
  /// [kg], each > 0; +inf: the prescribed robot (the spring model's fixed body, mu = m_H)
  std::vector<double> masses;
  /// The motion each point runs with its contact speed set (decel: h = v²/(2a); reactive:
  /// its approach speed); the report's judged motion when given, else decel at 3 m/s².
  RobotMotion motion = RobotMotion::Decel(0.02, 3.0);
  double speed_min = 0.05, speed_max = 0.6;  ///< contact speeds [m/s]
  int points = 23;                           ///< speeds, evenly spaced (>= 2)
};

/// What to build.
struct ReportInput {
  std::vector<Section> sections;
  /// Heat maps of sweeps. When empty, each section's model gets a heat map
  /// computed here with its parameters over the validated domain (5-30 mm x 1-5 m/s^2).
  std::vector<SweepInput> sweeps;
  std::string out_dir;  ///< created if missing
  std::string title = "hrimpact report";
  std::string intro;  ///< optional paragraph under the title (plain text)
  /// Extra links in the report's navigation bar: (text, href), e.g. the 3D viewer.
  std::vector<std::pair<std::string, std::string>> links;
  /// Commands that reproduce the report, shown verbatim (the report command itself is
  /// appended by the CLI).
  std::vector<std::string> commands;
  /// ISO/TS 15066 body-model file for the limit contour; empty: the bundled one.
  std::string iso_file;
  std::string iso_region = "lower-arm";
  /// Contact area [cm^2] for the pressure limit (its force p·A is drawn too when it
  /// governs); none: the force limit only.
  std::optional<double> iso_area;
  std::string iso_site;  ///< specific area of the region (empty: lowest pressure)
  /// A robot motion judged with each section's parameters against the ISO/TS 15066
  /// limits of iso_region (over the settled window SettledEndTime): the report gets a
  /// "Robot motion" table of the verdicts. None: no such table.
  std::optional<RobotMotion> motion;
  /// Robot workspace maps (section "Robot workspace maps"); none: no such section.
  std::vector<RobotMapInput> robot_maps;
  std::string motion_text;  ///< the motion in words, as its heading says it
  /// The robot-mass figure, simulated with the first section's parameters (section
  /// "Robot mass"); none: no such section.
  std::optional<MassStudyInput> mass_study;
  Contact motion_contact = Contact::kBilateral;
  plot::RenderOptions render;
};

/// One rendered figure.
struct FigureOut {
  std::string id;       ///< html id and file stem
  std::string caption;  ///< plain text
  std::string svg;      ///< path
  std::string png;      ///< path
  int series = 0;       ///< plotted series (what the SVG's plot groups should count)
};

/// Validation of one experiment (errors in % of the measured value, model - measured), as
/// hrimpact::Validate computes them (hrimpact/validate.hpp), with the subject.
struct ValidationRow {
  std::string name, subject;
  double depth = 0, decel = 0;  ///< [m], [m/s^2]
  bool train = false;
  double peak_force_meas = 0, peak_force_model = 0, peak_force_err = 0;  ///< [N], [N], [%]
  double max_disp_meas = 0, max_disp_model = 0, max_disp_err = 0;        ///< [m], [m], [%]
  double peak_vel_meas = 0, peak_vel_model = 0, peak_vel_err = 0;        ///< [m/s] (NaN: absent)
  double rmse_force = 0;                                                 ///< [N]
  std::string failure;  ///< non-empty: the simulation failed (excluded from the stats)
};

/// Summary of one section.
struct SectionOut {
  std::string title;
  ModelKind model = ModelKind::kPmla;
  std::vector<ValidationRow> rows;
  double held_out_max_abs_force_err = 0;   ///< [%] (NaN without held-out experiments)
  double held_out_max_abs_disp_err = 0;    ///< [%]
  double held_out_mean_abs_force_err = 0;  ///< [%]
  double held_out_mean_abs_disp_err = 0;   ///< [%]
};

/// What BuildReport() wrote.
struct ReportOutput {
  std::string html;  ///< path of report.html
  std::vector<FigureOut> figures;
  std::vector<SectionOut> sections;
};

/// Builds the report. Throws InputError for bad inputs (files, names, fields such as
/// "out_dir", "sections", "train") and PlotError when gnuplot is missing or fails; a
/// simulation that fails is a row of the validation table, not an exception.
ReportOutput BuildReport(const ReportInput& input);

/// A robot's permissible-speed map as a heat map over the grid's two axes with more than
/// one step: the model's largest passing contact speed when the map has the model (and
/// `iso` is false), else ISO/TS 15066's speed with m_R = m_u; unreachable points (and
/// points where no speed passes) uncoloured; ISO's speed with M/2 + m_L as a contour.
/// Throws InputError when fewer than two axes have 2 steps.
plot::Figure RobotMapFigure(const RobotMap& map, const std::string& name, const std::string& title,
                            bool iso = false);
/// "ROBOT at 'TIP', u = (UX, UY, UZ)".
std::string RobotMapTitle(const RobotMap& map);

/// Escapes text for HTML (&, <, >, ").
std::string HtmlEscape(std::string_view text);

}  // namespace hrimpact::report
