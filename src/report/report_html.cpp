// The report's HTML pieces: tables, fit statistics, identifiability notes, figures.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "report/report_internal.hpp"

namespace hrimpact::report::detail {

// ---- HTML --------------------------------------------------------------------------

// Makes a gnuplot SVG embeddable: drops the XML prolog, prefixes every id (and its
// references) so that several figures can share one page.
std::string InlineSvg(std::string svg, const std::string& prefix) {
  if (auto p = svg.find("<svg"); p != std::string::npos) svg.erase(0, p);
  std::vector<std::string> ids;
  for (const char q : {'"', '\''}) {
    const std::string tag = std::string("id=") + q;
    for (std::size_t p = svg.find(tag); p != std::string::npos; p = svg.find(tag, p + 1)) {
      const std::size_t b = p + tag.size(), e = svg.find(q, b);
      if (e == std::string::npos) break;
      ids.push_back(svg.substr(b, e - b));
    }
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  // One pass over the text: rewrite id="X" and #X references ending in " ' or ).
  std::set<std::string> idset(ids.begin(), ids.end());
  std::string out;
  out.reserve(svg.size() + svg.size() / 20);
  for (std::size_t i = 0; i < svg.size();) {
    if (svg.compare(i, 4, "id=\"") == 0 || svg.compare(i, 4, "id='") == 0) {
      const char q = svg[i + 3];
      const std::size_t e = svg.find(q, i + 4);
      if (e != std::string::npos && (i == 0 || svg[i - 1] == ' ' || svg[i - 1] == '\t')) {
        out += "id=";
        out += q;
        out += prefix + svg.substr(i + 4, e - i - 4);
        out += q;
        i = e + 1;
        continue;
      }
    }
    if (svg[i] == '#') {
      std::size_t e = i + 1;
      while (e < svg.size() && svg[e] != '"' && svg[e] != '\'' && svg[e] != ')' && svg[e] != ' ')
        ++e;
      const std::string name = svg.substr(i + 1, e - i - 1);
      if (idset.count(name)) {
        out += "#" + prefix + name;
        i = e;
        continue;
      }
    }
    out += svg[i++];
  }
  // Responsive: let the page's CSS size it.
  return out;
}

extern const char* kCss;
const char* kCss = R"(
body{font-family:-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.7em;margin-bottom:.2em}h2{border-bottom:2px solid #0072B2;padding-bottom:.2em;margin-top:2em}
h3{margin-top:1.5em}table{border-collapse:collapse;margin:.6em 0;font-size:.88em}
th,td{border:1px solid #ccc;padding:.25em .55em;text-align:right}th{background:#f0f4f8}
td.l,th.l{text-align:left}tr.train td{background:#fff6e5}.bad{color:#b00020;font-weight:600}
.ok{color:#17692e}figure{margin:1.2em 0;padding:.5em;border:1px solid #e3e3e3;border-radius:4px}
figure svg{width:100%;height:auto;display:block}figcaption{font-size:.9em;color:#444;margin-top:.4em}
pre{background:#f6f8fa;padding:.8em;overflow-x:auto;font-size:.85em;border-radius:4px}
.note{background:#f3f7ff;border-left:4px solid #0072B2;padding:.5em .9em;margin:.8em 0}
.small{font-size:.85em;color:#555}nav a{margin-right:1em}
)";

std::string ParamTable(const Loaded& L) {
  std::ostringstream h;
  const bool truth = L.truth.has_value();
  h << "<table><tr><th class=l>parameter</th><th class=l>unit</th><th class=l>meaning</th>"
       "<th>value</th>";
  if (truth) h << "<th>true (generating)</th><th>fitted − true [%]</th>";
  h << "<th class=l>fitted by the paper</th></tr>\n";
  const auto info = L.params.Info();
  for (std::size_t i = 0; i < info.size(); ++i) {
    const ParamInfo& p = info[i];
    h << "<tr><td class=l><b>" << p.name << "</b></td><td class=l>" << HtmlEscape(p.unit)
      << "</td><td class=l>" << HtmlEscape(p.meaning) << "</td><td>" << Fmt(L.params.Get(i), 6)
      << "</td>";
    if (truth) {
      const double tv = L.truth->Get(i);
      const double d = tv != 0 ? (L.params.Get(i) - tv) / std::abs(tv) * 100 : kNaN;
      h << "<td>" << Fmt(tv, 6) << "</td><td"
        << (std::isfinite(d) && std::abs(d) > 10 ? " class=bad" : "") << ">"
        << (p.fitted ? Pct(d) : "") << "</td>";
    }
    h << "<td class=l>" << (p.fitted ? "yes" : "no (known)") << "</td></tr>\n";
  }
  h << "</table>\n";
  return h.str();
}

namespace {

std::string Joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + HtmlEscape(x);
  return s;
}

std::string Joined(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ", ") + Fmt(x, 6);
  return s;
}

// The fit's statistics as (label, value) rows: its own fields first, then the counts and
// lists a reader checks last.
std::vector<std::pair<std::string, std::string>> FitRows(const FitSummary& f) {
  const Weights& w = f.criterion.weights;
  std::vector<std::pair<std::string, std::string>> rows = {
      {"method", HtmlEscape(f.method)},
      {"criterion (docs/model.md §6)", std::string(CriterionName(f.criterion.kind))},
      {"training experiments", Joined(f.train)},
      {"iterations (Nelder–Mead)", std::to_string(f.iterations)},
      {"criterion evaluations", std::to_string(f.evaluations)},
      {"simulations run", std::to_string(f.simulations)},
      {"criterion at the start", Fmt(f.criterion_start, 6)},
      {"criterion at the optimum", Fmt(f.criterion_value, 6)},
      {"converged (tolerances met)", f.termination == TerminationType::kConvergence ? "yes" : "no"},
      {"stopped because", HtmlEscape(f.message)},
      {"wall time [s]", Fmt(f.seconds, 6)},
      {"searched in log space", f.log_space ? "yes" : "no"},
      {"weights wv, wf, wd, ρ1, ρ2, ρ3",
       Joined({w.w_vel, w.w_force, w.w_disp, w.rho_vel, w.rho_force, w.rho_disp})},
      {"failed_simulations", std::to_string(f.failed_simulations)}};
  if (!f.time_shifts.empty()) rows.emplace_back("time_shifts", Joined(f.time_shifts));
  if (!f.warnings.empty()) rows.emplace_back("warnings", Joined(f.warnings));
  return rows;
}

}  // namespace

// Fit statistics, estimates and identifiability of the section's FitSummary.
std::string FitBlock(const Loaded& L) {
  std::ostringstream h;
  if (!L.in.fit) {
    h << "<p class=small>No fit statistics given (pass the <code>hrimpact fit --json</code> "
         "output with <code>--fit FILE</code>).</p>\n";
    return h.str();
  }
  const FitSummary& f = *L.in.fit;
  h << "<h4>Fit statistics</h4><table>";
  for (const auto& [label, value] : FitRows(f))
    h << "<tr><th class=l>" << label << "</th><td class=l>" << value << "</td></tr>";
  h << "</table>\n";
  h << "<h4>Estimates</h4><table><tr><th class=l>parameter</th><th class=l>unit</th>"
       "<th>start</th><th>fitted</th><th>lower bound</th><th>upper bound</th>"
       "<th class=l>at a bound</th></tr>";
  for (const ParamEstimate& e : f.estimates)
    h << "<tr><td class=l>" << HtmlEscape(e.name) << "</td><td class=l>" << HtmlEscape(e.unit)
      << "</td><td>" << Fmt(e.start, 6) << "</td><td>" << Fmt(e.value, 6) << "</td><td>"
      << Fmt(e.lower, 6) << "</td><td>" << Fmt(e.upper, 6) << "</td><td class=l"
      << (e.at_bound ? " style=\"color:#b00020\">yes" : ">no") << "</td></tr>";
  h << "</table>\n";
  if (f.identifiability.names.empty()) return h.str();
  h << "<h4>Local identifiability (Jacobian of the residuals at the optimum)</h4>\n";
  // The library's one identifiability summary, as `fit` prints it.
  h << "<pre>";
  for (const std::string& line : IdentifiabilitySummary(f.identifiability))
    h << HtmlEscape(line) << "\n";
  h << "</pre>\n";
  return h.str();
}

std::string IdentifiabilityNotes(const Loaded& L) {
  std::ostringstream h;
  h << "<div class=note><b>Identifiability.</b> ";
  if (L.campaign.model == ModelKind::kPmla)
    h << "In the PMLA model the friction lever <code>PL</code> enters only through "
         "<code>PL·Kcoul</code> and <code>PL·Kvisc</code>, and <code>PL·Kvisc</code> only "
         "through <code>b + PL·Kvisc</code>: of the 8 fitted parameters only 6 combinations "
         "can be determined from data (docs/model.md §3). Individual values of <code>PL</code>, "
         "<code>Kcoul</code>, <code>Kvisc</code> and <code>b</code> therefore need not match "
         "the generating ones even when every prediction does; compare the combinations "
         "below.";
  else
    h << "In the human model the tissue damping <code>br</code> enters only through "
         "<code>br·ẋ</code>, tiny next to <code>Kr·x</code> at these speeds (about "
         "0.5 N s/m × 0.3 m/s ≈ 0.2 N against peaks of 30–80 N): it is practically not "
         "determined by the data and may end at a bound. The shoulder's Coulomb torque "
         "<code>K1</code> matters only around break-away (the shoulder slips almost at once), "
         "so it is weakly determined too. Neither affects the predictions much: judge the fit "
         "by the validation below, not by these two values.";
  h << "</div>\n";
  // Data-driven notes: parameters at a bound, far from the generating values, flagged.
  std::vector<std::string> notes;
  if (L.in.fit) {
    std::string at;
    for (const ParamEstimate& e : L.in.fit->estimates)
      if (e.at_bound) at += (at.empty() ? "" : ", ") + e.name;
    if (!at.empty()) notes.push_back("At a fit bound: <b>" + HtmlEscape(at) + "</b>.");
  }
  if (L.truth) {
    std::string far;
    const auto info = L.params.Info();
    for (std::size_t i = 0; i < info.size(); ++i) {
      if (!info[i].fitted) continue;
      const double t = L.truth->Get(i), v = L.params.Get(i);
      if (t != 0 && std::abs(v - t) / std::abs(t) > 0.2)
        far += (far.empty() ? "" : ", ") +
               fmt::format("{} ({:+.0f} %)", info[i].name, (v - t) / std::abs(t) * 100);
    }
    if (!far.empty())
      notes.push_back("More than 20 % from the generating value: <b>" + HtmlEscape(far) + "</b>.");
    else
      notes.push_back("Every fitted value is within 20 % of the generating one.");
  }
  if (!notes.empty()) {
    h << "<ul>";
    for (const std::string& n : notes) h << "<li>" << n << "</li>";
    h << "</ul>\n";
  }
  if (L.campaign.model == ModelKind::kPmla) {
    const PmlaParams& p = L.params.pmla();
    h << "<table><tr><th class=l>combination</th><th>value</th>";
    if (L.truth) h << "<th>true</th><th>fitted − true [%]</th>";
    h << "</tr>";
    auto row = [&](const char* name, const char* unit, auto f) {
      const double v = f(p);
      h << "<tr><td class=l>" << name << " [" << unit << "]</td><td>" << Fmt(v, 5) << "</td>";
      if (L.truth) {
        const double t = f(L.truth->pmla());
        h << "<td>" << Fmt(t, 5) << "</td><td>" << Pct((v - t) / std::abs(t) * 100) << "</td>";
      }
      h << "</tr>";
    };
    row("PL·Kcoul (Coulomb torque)", "N m", [](const PmlaParams& q) { return q.PL * q.Kcoul; });
    row("b + PL·Kvisc (viscous torque)", "N m s/rad",
        [](const PmlaParams& q) { return q.b + q.PL * q.Kvisc; });
    row("PL·Kcoul·(1+Kstat) (static limit N_s)", "N m",
        [](const PmlaParams& q) { return q.PL * q.Kcoul * (1 + q.Kstat); });
    h << "</table>\n";
  }
  return h.str();
}

std::string ValidationTable(const SectionOut& s) {
  std::ostringstream h;
  const bool pmla = s.model == ModelKind::kPmla;
  h << "<table><tr><th class=l>experiment</th><th class=l>subject</th><th>h [mm]</th>"
       "<th>a [m/s²]</th><th class=l>role</th><th>peak F meas [N]</th><th>model [N]</th>"
       "<th>err [%]</th><th>max disp meas [mm]</th><th>model [mm]</th><th>err [%]</th><th>peak "
    << (pmla ? "|ω| meas [rad/s]" : "|vel| meas [m/s]")
    << "</th><th>err [%]</th><th>RMSE F [N]</th></tr>\n";
  auto cls = [](double e) { return std::isfinite(e) && std::abs(e) > 3 ? " class=bad" : ""; };
  for (const ValidationRow& r : s.rows) {
    h << "<tr" << (r.train ? " class=train" : "") << "><td class=l>" << HtmlEscape(r.name)
      << "</td><td class=l>" << HtmlEscape(r.subject) << "</td><td>" << Fmt(r.depth * 1e3)
      << "</td><td>" << Fmt(r.decel) << "</td><td class=l>" << (r.train ? "train" : "held-out");
    if (!r.failure.empty()) {
      h << "</td><td class=\"l bad\" colspan=9>simulation FAILED: " << HtmlEscape(r.failure)
        << "</td></tr>\n";
      continue;
    }
    h << "</td><td>" << Fmt(r.peak_force_meas) << "</td><td>" << Fmt(r.peak_force_model)
      << "</td><td" << cls(r.peak_force_err) << ">" << Pct(r.peak_force_err) << "</td><td>"
      << Fmt(r.max_disp_meas * 1e3) << "</td><td>" << Fmt(r.max_disp_model * 1e3) << "</td><td"
      << cls(r.max_disp_err) << ">" << Pct(r.max_disp_err) << "</td><td>" << Fmt(r.peak_vel_meas)
      << "</td><td" << cls(r.peak_vel_err) << ">" << Pct(r.peak_vel_err) << "</td><td>"
      << Fmt(r.rmse_force, 3) << "</td></tr>\n";
  }
  // Summary rows: mean |err| and max |err| over held-out experiments.
  for (int which = 0; which < 2; ++which) {
    double fsum = 0, dsum = 0, vsum = 0, fmax = 0, dmax = 0, vmax = 0;
    int n = 0, nd = 0, nv = 0;
    for (const ValidationRow& r : s.rows) {
      if (r.train != (which == 0)) continue;
      if (std::isfinite(r.peak_force_err))
        fsum += std::abs(r.peak_force_err), fmax = std::max(fmax, std::abs(r.peak_force_err)), ++n;
      if (std::isfinite(r.max_disp_err))
        dsum += std::abs(r.max_disp_err), dmax = std::max(dmax, std::abs(r.max_disp_err)), ++nd;
      if (std::isfinite(r.peak_vel_err))
        vsum += std::abs(r.peak_vel_err), vmax = std::max(vmax, std::abs(r.peak_vel_err)), ++nv;
    }
    if (!n) continue;
    h << "<tr><th class=l colspan=5>" << (which ? "held-out" : "training") << " (" << n
      << "): mean |err| / max |err|</th><td></td><td></td><th>"
      << fmt::format("{:.2f} / {:.2f}", fsum / n, fmax) << "</th><td></td><td></td><th>"
      << (nd ? fmt::format("{:.2f} / {:.2f}", dsum / nd, dmax) : "–") << "</th><td></td><th>"
      << (nv ? fmt::format("{:.2f} / {:.2f}", vsum / nv, vmax) : "–") << "</th><td></td></tr>\n";
  }
  h << "</table>\n";
  return h.str();
}

std::string FigureHtml(const FigureOut& f, const std::string& svg_text, const fs::path& out_dir) {
  std::ostringstream h;
  const std::string svg_rel = fs::relative(f.svg, out_dir).generic_string();
  const std::string png_rel = fs::relative(f.png, out_dir).generic_string();
  h << "<figure id=\"fig-" << f.id << "\" data-series=\"" << f.series << "\" data-svg=\""
    << HtmlEscape(svg_rel) << "\">\n"
    << InlineSvg(svg_text, f.id + "-") << "\n<figcaption>" << HtmlEscape(f.caption)
    << " <span class=small>[<a href=\"" << HtmlEscape(svg_rel) << "\">SVG</a> · <a href=\""
    << HtmlEscape(png_rel) << "\">PNG</a> · data and gnuplot script beside them]</span>"
    << "</figcaption>\n</figure>\n";
  return h.str();
}

}  // namespace hrimpact::report::detail
