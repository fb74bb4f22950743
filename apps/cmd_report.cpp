// hrimpact report: the HTML report with the paper's figures for any campaign.
#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "hrimpact/core/error.hpp"
#include "hrimpact/report/report.hpp"
#include "hrimpact/util/file_io.hpp"
#include "util/message_text.hpp"

namespace hrimpact::cli {

namespace {

struct ReportArgs {
  std::vector<std::string> campaigns, params, fits, truths, subjects, titles, trains, figures;
  std::vector<std::string> links;
  std::vector<std::string> sweeps;
  std::string out, title = "hrimpact report", intro, commands_file, gnuplot, iso_file;
  std::string region = "lower-arm", area, site;
  bool no_png = false;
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

}  // namespace

void RegisterReport(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "report",
      "Build a self-contained HTML report (report.html + figures as SVG/PNG) of campaigns\n"
      "judged by parameter files: parameter and validation tables, the paper's figures,\n"
      "peak-force maps with the ISO/TS 15066 limit, and the commands that reproduce it.\n"
      "Repeat --campaign/--params for several sections; per-section options are then given\n"
      "once per --campaign, in the same order ('-' for none).");
  auto a = std::make_shared<ReportArgs>();
  cmd->add_option("--campaign", a->campaigns, "campaign folder (with campaign.toml); repeatable")
      ->required();
  cmd->add_option("--params", a->params, "parameter file for the campaign (e.g. fit --output)")
      ->required();
  cmd->add_option("--fit", a->fits,
                  "the `hrimpact fit --json` output: fit statistics (per section)");
  cmd->add_option("--true-params", a->truths,
                  "generating parameters of a synthetic campaign, shown beside the fitted ones");
  cmd->add_option("--subject", a->subjects, "only this subject's experiments (per section)");
  cmd->add_option("--train", a->trains,
                  "training experiments NAME,NAME (per section; default: those of --fit)");
  cmd->add_option("--section-title", a->titles, "heading of the section (per section)");
  cmd->add_option("--figures", a->figures,
                  "yes | bars | no: the section's figures (yes: the paper's + validation bars; "
                  "bars: only the validation bar chart) (per section)");
  cmd->add_option("--sweep", a->sweeps,
                  "sweep CSV (hrimpact sweep --output) for a peak-force heat map; repeatable "
                  "(default: a map computed from each model's parameters)");
  cmd->add_option("--out", a->out, "output folder (created; report.html and figures/)")->required();
  cmd->add_option("--title", a->title, "report title");
  cmd->add_option("--intro", a->intro, "a paragraph under the title");
  cmd->add_option("--link", a->links, "TEXT=HREF: a link in the navigation bar (repeatable)");
  cmd->add_option("--commands", a->commands_file,
                  "text file of the commands that produced the inputs (shown in the report)");
  cmd->add_option("--iso-data", a->iso_file, "ISO/TS 15066 body-model file (default: bundled)");
  cmd->add_option("--region", a->region,
                  "ISO/TS 15066 body region of the maps' limit contours (default lower-arm)");
  cmd->add_option("--area", a->area,
                  "contact area [cm^2]: the maps also draw the pressure limit's force p*A");
  cmd->add_option("--site", a->site, "specific area of the region (default: lowest pressure)");
  cmd->add_option("--gnuplot", a->gnuplot,
                  "gnuplot executable (default: $HRIMPACT_GNUPLOT or gnuplot)");
  cmd->add_flag("--no-png", a->no_png, "write SVG figures only");
  cmd->callback([a] {
    if (a->params.size() != a->campaigns.size())
      throw InputError(fmt::format("--params: give one per --campaign ({} campaigns, {} params)",
                                   a->campaigns.size(), a->params.size()));
    report::ReportInput in;
    const std::size_t n = a->campaigns.size();
    for (std::size_t i = 0; i < n; ++i) {
      report::Section s;
      s.campaign_dir = a->campaigns[i];
      s.params_file = a->params[i];
      s.fit_json = PerSection(a->fits, i, n, "--fit");
      s.true_params_file = PerSection(a->truths, i, n, "--true-params");
      s.subject = PerSection(a->subjects, i, n, "--subject");
      s.title = PerSection(a->titles, i, n, "--section-title");
      s.train = SplitList(PerSection(a->trains, i, n, "--train"));
      const std::string fig = PerSection(a->figures, i, n, "--figures");
      if (!fig.empty() && fig != "yes" && fig != "no" && fig != "bars")
        throw InputError(fmt::format("--figures: expected yes, no or bars (got '{}')", fig));
      s.figures = fig.empty() || fig == "yes";
      s.validation_chart = fig != "no";
      in.sections.push_back(std::move(s));
    }
    for (const std::string& s : a->sweeps) in.sweeps.push_back({s, ""});
    in.out_dir = a->out;
    in.title = a->title;
    in.intro = a->intro;
    for (const std::string& l : a->links) {
      const auto eq = l.find('=');
      if (eq == 0 || eq == std::string::npos || eq + 1 == l.size())
        throw InputError(fmt::format("--link: expected TEXT=HREF (got '{}')", l));
      in.links.emplace_back(l.substr(0, eq), l.substr(eq + 1));
    }
    in.iso_file = a->iso_file;
    in.iso_region = a->region;
    in.iso_area = ParseArea(a->area);
    in.iso_site = a->site;
    in.render.gnuplot = a->gnuplot;
    in.render.png = !a->no_png;
    if (!a->commands_file.empty()) {
      std::istringstream f(
          ReadFileBounded(a->commands_file, kMaxSmallFileBytes, "a commands file"));
      for (std::string line; std::getline(f, line);)
        if (!line.empty()) in.commands.push_back(line);
    }
    // The report command itself, as it was given.
    std::string self = "hrimpact report";
    auto add = [&](const char* flag, const std::vector<std::string>& v) {
      for (const std::string& x : v) self += fmt::format(" {} {}", flag, ShellWord(x));
    };
    add("--campaign", a->campaigns);
    add("--params", a->params);
    add("--fit", a->fits);
    add("--true-params", a->truths);
    add("--subject", a->subjects);
    add("--train", a->trains);
    add("--section-title", a->titles);
    add("--figures", a->figures);
    add("--sweep", a->sweeps);
    if (a->title != "hrimpact report") add("--title", {a->title});
    if (!a->intro.empty()) add("--intro", {a->intro});
    add("--link", a->links);
    if (!a->commands_file.empty()) add("--commands", {a->commands_file});
    if (!a->iso_file.empty()) add("--iso-data", {a->iso_file});
    if (a->region != "lower-arm") add("--region", {a->region});
    if (!a->area.empty()) add("--area", {a->area});
    if (!a->site.empty()) add("--site", {a->site});
    if (a->no_png) self += " --no-png";
    add("--out", {a->out});
    in.commands.push_back(self);

    report::ReportOutput out;
    try {
      out = report::BuildReport(in);
    } catch (const plot::PlotError& e) {
      throw CliExit(5, e.what());
    } catch (const InputError&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw CliExit(3, e.what());
    }
    std::printf("report: %s\n", out.html.c_str());
    for (const report::SectionOut& s : out.sections)
      std::printf(
          "  %-40s %3zu experiments, held-out max |peak F err| %s %%, max |disp err| %s %%\n",
          detail::ShownInMessage(s.title, 200, true).c_str(), s.rows.size(),
          fmt::format("{:.2f}", s.held_out_max_abs_force_err).c_str(),
          fmt::format("{:.2f}", s.held_out_max_abs_disp_err).c_str());
    std::printf("figures (%zu, %s): %s/figures/\n", out.figures.size(),
                a->no_png ? "SVG" : "SVG + PNG", a->out.c_str());
  });
}

}  // namespace hrimpact::cli
