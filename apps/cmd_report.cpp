// hrimpact report: the HTML report with the paper's figures for any campaign.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "fit_json.hpp"
#include "hrimpact/core/units.hpp"
#include "hrimpact/data/csv.hpp"
#include "hrimpact/report/report.hpp"
#include "hrimpact/robot/map.hpp"
#include "hrimpact/sweep/sweep.hpp"
#include "hrimpact/util/error.hpp"
#include "hrimpact/util/file_io.hpp"
#include "motion_flags.hpp"
#include "robot_flags.hpp"
#include "util/message_text.hpp"

namespace hrimpact::cli {

namespace fs = std::filesystem;

namespace {

struct ReportArgs : IsoFlags {
  ReportArgs() { region = "lower-arm"; }
  std::vector<std::string> campaigns, params, fits, truths, subjects, titles, trains, figures;
  std::vector<std::string> links;
  std::vector<std::string> sweeps, robot_maps;
  std::string out, title = "hrimpact report", intro, commands_file, gnuplot;
  std::string mass_study;  // --mass-study M1,M2,...: the "Robot mass" figure
  bool no_png = false;
  // The robot motion judged with each section's parameters (none unless given).
  MotionArgs motion;
  UrdfMassArgs urdf_mass;  // --urdf ...: the judged robot's mass as its m_u(q)
  std::string depth, decel, contact = "bilateral";
  const CLI::Option* motion_flag = nullptr;
};

// Shell-quotes a word when needed (for the printed reproduce command).
std::string ShellWord(const std::string& w) {
  if (!w.empty() && w.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-./=:,+@%") == std::string::npos)
    return w;
  std::string q = "'";
  for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A per-section option: absent, or exactly one value per --campaign ("-" = none).
std::string PerSection(const std::vector<std::string>& v, std::size_t i, std::size_t n,
                       const char* flag) {
  if (v.empty()) return "";
  if (v.size() != n)
    throw InputError(fmt::format("{}: give it once per --campaign ({} times, '-' for none); got {}",
                                 flag, n, v.size()));
  return v[i] == "-" ? "" : v[i];
}

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s + ",") {
    if (c == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return out;
}

void AddReportFlags(CLI::App* cmd, ReportArgs& a) {
  cmd->add_option("--campaign", a.campaigns, "campaign folder (with campaign.toml); repeatable")
      ->required();
  cmd->add_option("--params", a.params, "parameter file for the campaign (e.g. fit --output)")
      ->required();
  cmd->add_option("--fit", a.fits,
                  "the `hrimpact fit --json` output: fit statistics (per section)");
  cmd->add_option("--true-params", a.truths,
                  "generating parameters of a synthetic campaign, shown beside the fitted ones");
  cmd->add_option("--subject", a.subjects, "only this subject's experiments (per section)");
  cmd->add_option("--train", a.trains,
                  "training experiments NAME,NAME (per section; default: those of --fit)");
  cmd->add_option("--section-title", a.titles, "heading of the section (per section)");
  cmd->add_option("--figures", a.figures,
                  "yes | bars | no: the section's figures (yes: the paper's + validation bars; "
                  "bars: only the validation bar chart) (per section)");
  cmd->add_option("--sweep", a.sweeps,
                  "sweep CSV (hrimpact sweep --output) for a peak-force heat map; repeatable "
                  "(default: a map computed from each model's parameters)");
  cmd->add_option("--robot-map", a.robot_maps,
                  "robot map CSV (hrimpact robot map --output) for a workspace heat map; "
                  "repeatable");
  cmd->add_option("--out", a.out, "output folder (created; report.html and figures/)")->required();
  cmd->add_option("--title", a.title, "report title");
  cmd->add_option("--intro", a.intro, "a paragraph under the title");
  cmd->add_option("--link", a.links, "TEXT=HREF: a link in the navigation bar (repeatable)");
  cmd->add_option("--commands", a.commands_file,
                  "text file of the commands that produced the inputs (shown in the report)");
  AddIsoFlags(cmd, a, "ISO/TS 15066 body region of the maps' limit contours (default lower-arm)",
              false);
  cmd->add_option("--gnuplot", a.gnuplot,
                  "gnuplot executable (default: $HRIMPACT_GNUPLOT or gnuplot)");
  cmd->add_flag("--no-png", a.no_png, "write SVG figures only");
  cmd->add_option("--mass-study", a.mass_study,
                  "robot effective masses M1,M2,... (5kg,10kg,20kg,inf; inf: prescribed): a "
                  "figure of peak force vs contact speed, model vs ISO spring model");
  // The robot motion of the "Robot motion" table (docs/motions.md): present when --motion
  // or a decel flag is given.
  AddMotionFlags(cmd, a.motion);
  a.motion_flag = cmd->get_option("--motion");
  cmd->add_option("--depth", a.depth, "decel: stop depth h of the judged motion (20mm)");
  cmd->add_option("--decel", a.decel, "decel: deceleration a of the judged motion [m/s^2]");
  cmd->add_option("--speed", a.motion.speed,
                  "contact speed V [m/s] of the judged motion (decel: instead of --depth)");
  cmd->add_option("--contact", a.contact,
                  "contact law of the judged motion: bilateral (default) | unilateral");
  AddUrdfMassFlags(cmd, a.urdf_mass);
}

// The report command itself, as it was given (the last line of "Reproduce"): each flag
// with its values, a single value only when it is not the default.
std::string ReproduceCommand(const ReportArgs& a) {
  using Values = std::vector<std::string>;
  auto one = [](const std::string& v, const char* dflt = "") {
    return v == dflt ? Values{} : Values{v};
  };
  const MotionArgs& m = a.motion;
  const std::pair<const char*, Values> flags[] = {
      {"--campaign", a.campaigns},
      {"--params", a.params},
      {"--fit", a.fits},
      {"--true-params", a.truths},
      {"--subject", a.subjects},
      {"--train", a.trains},
      {"--section-title", a.titles},
      {"--figures", a.figures},
      {"--sweep", a.sweeps},
      {"--robot-map", a.robot_maps},
      {"--title", one(a.title, "hrimpact report")},
      {"--intro", one(a.intro)},
      {"--link", a.links},
      {"--commands", one(a.commands_file)},
      {"--iso-data", one(a.iso_data)},
      {"--region", one(a.region, "lower-arm")},
      {"--area", one(a.area)},
      {"--site", one(a.site)},
      {"--motion", a.motion_flag->count() > 0 ? Values{m.motion} : Values{}},
      {"--depth", one(a.depth)},
      {"--decel", one(a.decel)},
      {"--speed", one(m.speed)},
      {"--detect-force", one(m.detect_force)},
      {"--latency", one(m.latency)},
      {"--brake", one(m.brake)},
      {"--after", one(m.after, "hold")},
      {"--retract-speed", one(m.retract_speed)},
      {"--profile", one(m.profile)},
      {"--profile-columns", one(m.profile_columns)},
      {"--profile-scale", one(m.profile_scale)},
      {"--robot-mass", a.urdf_mass.urdf.empty() ? one(m.robot_mass) : Values{}},
      {"--urdf", one(a.urdf_mass.urdf)},
      {"--tip", one(a.urdf_mass.tip)},
      {"--q", one(a.urdf_mass.q)},
      {"--direction", one(a.urdf_mass.direction)},
      {"--offset", one(a.urdf_mass.offset)},
      {"--payload", one(a.urdf_mass.payload)},
      {"--drive-force", one(m.drive_force)},
      {"--contact", one(a.contact, "bilateral")},
      {"--mass-study", one(a.mass_study)}};
  std::string self = "hrimpact report";
  for (const auto& [flag, values] : flags)
    for (const std::string& v : values) self += fmt::format(" {} {}", flag, ShellWord(v));
  if (a.no_png) self += " --no-png";
  return self + " --out " + ShellWord(a.out);
}

// The report's fields as flags.
constexpr FieldFlag kReportFlags[] = {
    {"sections", "--campaign"}, {"out_dir", "--out"}, {"train", "--train"}};

// A `sweep --output` CSV (columns depth [m], decel, peak_force; the first row's model)
// as the heat map's typed sweep, titled "<model> model, sweep FILE".
report::SweepInput LoadSweepCsv(const std::string& path) {
  const std::string text = ReadFileBounded(path, kMaxCsvFileBytes, "a sweep CSV");
  const CsvTable t = ParseCsv(text, path);
  report::SweepInput in;
  in.sweep = SweepResultFromPoints(t.Column("depth"), t.Column("decel"), t.Column("peak_force"));
  if (in.sweep.depths.size() < 2 || in.sweep.decels.size() < 2)
    throw InputError(
        fmt::format("{}: a heat map needs at least 2 depths and 2 decelerations (got {} x {})",
                    path, in.sweep.depths.size(), in.sweep.decels.size()));
  if (const int mc = t.Find("model"); mc >= 0) {
    // The first data row's cell (the table keeps numbers only).
    std::istringstream lines(text);
    std::string line;
    std::getline(lines, line);
    while (std::getline(lines, line) && (line.empty() || line[0] == '#')) {
    }
    std::istringstream cells(line);
    for (int i = 0; std::getline(cells, in.sweep.model, ','); ++i)
      if (i == mc) break;
  }
  const std::string& m = in.sweep.model;
  in.title = fmt::format("{}sweep {}",
                         m == "pmla"    ? "PMLA model, "
                         : m == "human" ? "human arm model, "
                                        : "",
                         fs::path(path).filename().string());
  return in;
}

// The sections of the flags (per-section options once per --campaign).
std::vector<report::Section> Sections(const ReportArgs& a) {
  if (a.params.size() != a.campaigns.size())
    throw InputError(fmt::format("--params: give one per --campaign ({} campaigns, {} params)",
                                 a.campaigns.size(), a.params.size()));
  std::vector<report::Section> out;
  const std::size_t n = a.campaigns.size();
  for (std::size_t i = 0; i < n; ++i) {
    report::Section s;
    s.campaign_dir = a.campaigns[i];
    s.params_file = a.params[i];
    if (const std::string fit = PerSection(a.fits, i, n, "--fit"); !fit.empty())
      s.fit = LoadFitSummaryJson(fit);
    s.true_params_file = PerSection(a.truths, i, n, "--true-params");
    s.subject = PerSection(a.subjects, i, n, "--subject");
    s.title = PerSection(a.titles, i, n, "--section-title");
    s.train = SplitList(PerSection(a.trains, i, n, "--train"));
    const std::string fig = PerSection(a.figures, i, n, "--figures");
    if (!fig.empty() && fig != "yes" && fig != "no" && fig != "bars")
      throw InputError(fmt::format("--figures: expected yes, no or bars (got '{}')", fig));
    s.figures = fig.empty() || fig == "yes";
    s.validation_chart = fig != "no";
    out.push_back(std::move(s));
  }
  return out;
}

void RunReport(const ReportArgs& a) {
  report::ReportInput in;
  in.sections = Sections(a);
  for (const std::string& s : a.sweeps) in.sweeps.push_back(LoadSweepCsv(s));
  for (const std::string& m : a.robot_maps) {
    const std::string text = ReadFileBounded(m, kMaxCsvFileBytes, "a robot map CSV");
    in.robot_maps.push_back({ParseRobotMapCsv(text, m), ""});
  }
  in.out_dir = a.out;
  in.title = a.title;
  in.intro = a.intro;
  for (const std::string& l : a.links) {
    const auto eq = l.find('=');
    if (eq == 0 || eq == std::string::npos || eq + 1 == l.size())
      throw InputError(fmt::format("--link: expected TEXT=HREF (got '{}')", l));
    in.links.emplace_back(l.substr(0, eq), l.substr(eq + 1));
  }
  in.iso_file = a.iso_data;
  in.iso_region = a.region;
  in.iso_area = ParseArea(a.area);
  in.iso_site = a.site;
  if (a.motion_flag->count() > 0 || !a.depth.empty() || !a.decel.empty() ||
      !a.motion.speed.empty()) {
    in.motion = ParseMotionFlags(a.motion, a.depth, a.decel);
    in.motion_text = DescribeMotion(*in.motion);
    if (!a.urdf_mass.urdf.empty())
      in.motion_text += fmt::format(" (m_R: the effective mass m_u of {}'s {} at q = {})",
                                    fs::path(a.urdf_mass.urdf).filename().string(), a.urdf_mass.tip,
                                    a.urdf_mass.q);
  } else {
    RefuseOtherMotionFlags(a.motion, MotionKind::kDecel);
    // --urdf first: it has set robot_mass, which the user did not give.
    for (const auto& [text, flag] : {std::pair{&a.urdf_mass.urdf, "--urdf"},
                                     {&a.motion.robot_mass, "--robot-mass"},
                                     {&a.motion.drive_force, "--drive-force"}})
      if (!text->empty())
        throw InputError(fmt::format(
            "{}: a property of the judged motion: give it with --motion or --depth/--decel", flag));
  }
  in.motion_contact = ParseContactFlag(a.contact);
  if (!a.mass_study.empty()) {
    report::MassStudyInput study;
    for (const std::string& m : SplitList(a.mass_study)) {
      const double mass = m == "inf" ? std::numeric_limits<double>::infinity()
                                     : ParseQuantity(m, Quantity::kMass, "--mass-study");
      if (!(mass > 0 && mass <= kMaxRobotMass) && std::isfinite(mass))
        throw InputError(
            fmt::format("--mass-study: '{}' must be a mass > 0 kg (at most {:g} kg), or inf", m,
                        kMaxRobotMass));
      study.masses.push_back(mass);
    }
    if (in.motion) {  // the judged motion, prescribed: the study sets each point's mass
      if (in.motion->kind == MotionKind::kProfile)
        throw InputError("--mass-study: a profile motion has no contact speed to vary");
      study.motion = *in.motion;
      study.motion.robot_mass = std::numeric_limits<double>::infinity();
      study.motion.drive_force = 0;
    }
    in.mass_study = std::move(study);
  }
  in.render.gnuplot = a.gnuplot;
  in.render.png = !a.no_png;
  if (!a.commands_file.empty()) {
    std::istringstream f(ReadFileBounded(a.commands_file, kMaxSmallFileBytes, "a commands file"));
    for (std::string line; std::getline(f, line);)
      if (!line.empty()) in.commands.push_back(line);
  }
  in.commands.push_back(ReproduceCommand(a));

  report::ReportOutput out;
  try {
    WithFlags([&] { out = report::BuildReport(in); }, kReportFlags);
  } catch (const plot::PlotError& e) {
    throw CliExit(5, e.what());
  } catch (const fs::filesystem_error& e) {
    // The report reads its inputs through the library's readers (InputError): what the file
    // system refuses here is the output folder.
    throw InputError(fmt::format("--out {}: {}", a.out, e.what()));
  }
  std::printf("report: %s\n", out.html.c_str());
  for (const report::SectionOut& s : out.sections)
    std::printf("  %-40s %3zu experiments, held-out max |peak F err| %s %%, max |disp err| %s %%\n",
                detail::ShownInMessage(s.title, 200, true).c_str(), s.rows.size(),
                fmt::format("{:.2f}", s.held_out_max_abs_force_err).c_str(),
                fmt::format("{:.2f}", s.held_out_max_abs_disp_err).c_str());
  std::printf("figures (%zu, %s): %s/figures/\n", out.figures.size(),
              a.no_png ? "SVG" : "SVG + PNG", a.out.c_str());
}

}  // namespace

void RegisterReport(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "report",
      "Build a self-contained HTML report (report.html + figures as SVG/PNG) of campaigns\n"
      "judged by parameter files: parameter and validation tables, the paper's figures,\n"
      "peak-force maps with the ISO/TS 15066 limit, and the commands that reproduce it.\n"
      "Repeat --campaign/--params for several sections; per-section options are then given\n"
      "once per --campaign, in the same order ('-' for none). With --motion (or --depth/\n"
      "--decel) it also judges that robot motion with each section's parameters.");
  auto a = std::make_shared<ReportArgs>();
  AddReportFlags(cmd, *a);
  cmd->callback([a] {
    WithFlags([&] {
      ApplyUrdfMass(a->urdf_mass, a->motion);
      RunReport(*a);
    });
  });
}

}  // namespace hrimpact::cli
