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

std::string JsonScalar(const json& v) {
  if (v.is_number_float()) return Fmt(v.get<double>(), 6);
  if (v.is_number()) return v.dump();
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_string()) return HtmlEscape(v.get<std::string>());
  if (v.is_array() &&
      std::all_of(v.begin(), v.end(), [](const json& x) { return !x.is_structured(); })) {
    std::string s;
    for (const json& x : v) s += (s.empty() ? "" : ", ") + JsonScalar(x);
    return s;
  }
  return "";
}

// Fit statistics and identifiability from `hrimpact fit --json` (FitResult's fields;
// unknown scalar keys are shown as they are).
std::string FitBlock(const Loaded& L) {
  std::ostringstream h;
  if (!L.fit.is_object()) {
    h << "<p class=small>No fit statistics given (pass the <code>hrimpact fit --json</code> "
         "output with <code>--fit FILE</code>).</p>\n";
    return h.str();
  }
  const json& f = L.fit;
  h << "<h4>Fit statistics</h4><table>";
  static const std::vector<std::pair<const char*, const char*>> kKnown = {
      {"method", "method"},
      {"criterion", "criterion (docs/model.md §6)"},
      {"train", "training experiments"},
      {"iterations", "iterations (Nelder–Mead)"},
      {"evaluations", "criterion evaluations"},
      {"simulations", "simulations run"},
      {"criterion_start", "criterion at the start"},
      {"criterion_value", "criterion at the optimum"},
      {"converged", "converged (tolerances met)"},
      {"message", "stopped because"},
      {"seconds", "wall time [s]"},
      {"log_space", "searched in log space"},
      {"weights", "weights wv, wf, wd, ρ1, ρ2, ρ3"}};
  std::set<std::string> shown = {"campaign", "output", "model", "parameters", "identifiability"};
  for (const auto& [key, label] : kKnown) {
    shown.insert(key);
    if (!f.contains(key)) continue;
    h << "<tr><th class=l>" << label << "</th><td class=l>" << JsonScalar(f[key]) << "</td></tr>";
  }
  for (auto it = f.begin(); it != f.end(); ++it) {
    if (shown.count(it.key())) continue;
    const std::string v = JsonScalar(it.value());
    if (!v.empty())
      h << "<tr><th class=l>" << HtmlEscape(it.key()) << "</th><td class=l>" << v << "</td></tr>";
  }
  h << "</table>\n";
  if (f.contains("parameters") && f["parameters"].is_array()) {
    h << "<h4>Estimates</h4><table><tr><th class=l>parameter</th><th class=l>unit</th>"
         "<th>start</th><th>fitted</th><th>lower bound</th><th>upper bound</th>"
         "<th class=l>at a bound</th></tr>";
    for (const json& p : f["parameters"]) {
      auto num = [&](const char* k) {
        return p.contains(k) && p[k].is_number() ? Fmt(p[k].get<double>(), 6) : "–";
      };
      h << "<tr><td class=l>" << JsonScalar(p.value("name", json(""))) << "</td><td class=l>"
        << JsonScalar(p.value("unit", json(""))) << "</td><td>" << num("start") << "</td><td>"
        << num("value") << "</td><td>" << num("lower") << "</td><td>" << num("upper")
        << "</td><td class=l"
        << (p.value("at_bound", false) ? " style=\"color:#b00020\">yes" : ">no") << "</td></tr>";
    }
    h << "</table>\n";
  }
  if (!f.contains("identifiability") || !f["identifiability"].is_object()) return h.str();
  const json& id = f["identifiability"];
  h << "<h4>Local identifiability (Jacobian of the residuals at the optimum)</h4>\n";
  // The library's one identifiability summary (IdentifiabilitySummary), as `fit` prints it.
  if (id.contains("summary") && id["summary"].is_array()) {
    h << "<pre>";
    for (const json& line : id["summary"])
      if (line.is_string()) h << HtmlEscape(line.get<std::string>()) << "\n";
    h << "</pre>\n";
    return h.str();
  }
  if (id.contains("note") && id["note"].is_string() && !id["note"].get<std::string>().empty())
    h << "<p>" << HtmlEscape(id["note"].get<std::string>()) << "</p>\n";
  if (id.contains("flagged") && id["flagged"].is_array() && !id["flagged"].empty())
    h << "<p class=bad>Not separately identifiable from these data: " << JsonScalar(id["flagged"])
      << "</p>\n";
  if (id.contains("unidentifiable") && id["unidentifiable"].is_array() &&
      !id["unidentifiable"].empty()) {
    h << "<p>Near-null directions of the Jacobian (combinations the data cannot separate):</p><ul>";
    for (const json& c : id["unidentifiable"])
      h << "<li>" << JsonScalar(c.value("params", json::array())) << " (relative singular value "
        << (c.contains("singular_value") && c["singular_value"].is_number()
                ? fmt::format("{:.1e}", c["singular_value"].get<double>())
                : "–")
        << ")</li>";
    h << "</ul>\n";
  }
  if (id.contains("correlated") && id["correlated"].is_array() && !id["correlated"].empty()) {
    h << "<p>Strongly correlated estimates (|r| &gt; 0.95): ";
    bool first = true;
    for (const json& c : id["correlated"]) {
      h << (first ? "" : ", ") << JsonScalar(c.value("a", json(""))) << "–"
        << JsonScalar(c.value("b", json(""))) << " (r = "
        << (c.contains("r") && c["r"].is_number() ? fmt::format("{:+.3f}", c["r"].get<double>())
                                                  : "?")
        << ")";
      first = false;
    }
    h << "</p>\n";
  }
  const json* names = id.contains("names") ? &id["names"] : nullptr;
  const json* corr = id.contains("correlation") ? &id["correlation"] : nullptr;
  if (names && corr && names->is_array() && corr->is_array()) {
    h << "<p class=small>Correlation matrix of the estimates (|r| &gt; 0.95 in red)";
    if (id.contains("sensitivity")) h << "; last row: sensitivity |∂r/∂log p|";
    h << ":</p><table><tr><th></th>";
    for (const json& n : *names) h << "<th>" << JsonScalar(n) << "</th>";
    h << "</tr>";
    for (std::size_t i = 0; i < corr->size(); ++i) {
      h << "<tr><th>" << (i < names->size() ? JsonScalar((*names)[i]) : "") << "</th>";
      for (std::size_t j = 0; j < (*corr)[i].size(); ++j) {
        const json& c = (*corr)[i][j];
        const double v = c.is_number() ? c.get<double>() : kNaN;
        h << "<td" << (i != j && std::isfinite(v) && std::abs(v) > 0.95 ? " class=bad" : "") << ">"
          << (std::isfinite(v) ? fmt::format("{:+.2f}", v) : "–") << "</td>";
      }
      h << "</tr>";
    }
    if (id.contains("sensitivity") && id["sensitivity"].is_array()) {
      h << "<tr><th>sens.</th>";
      for (const json& v : id["sensitivity"])
        h << "<td>" << (v.is_number() ? fmt::format("{:.3g}", v.get<double>()) : "–") << "</td>";
      h << "</tr>";
    }
    h << "</table>\n";
  }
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
  if (L.fit.is_object() && L.fit.contains("parameters") && L.fit["parameters"].is_array()) {
    std::string at;
    for (const json& p : L.fit["parameters"])
      if (p.value("at_bound", false))
        at += (at.empty() ? "" : ", ") + p.value("name", std::string("?"));
    if (!at.empty()) notes.push_back("At a fit bound: <b>" + HtmlEscape(at) + "</b>.");
  }
  // (A fit's own summary carries the weak sensitivities; this is for older fit files.)
  if (L.fit.is_object() && L.fit.contains("identifiability") &&
      !L.fit["identifiability"].contains("summary") &&
      L.fit["identifiability"].contains("sensitivity") &&
      L.fit["identifiability"].contains("names")) {
    const json& id = L.fit["identifiability"];
    double smax = 0;
    for (const json& v : id["sensitivity"])
      smax = std::max(smax, v.is_number() ? v.get<double>() : 0.0);
    std::string weak;
    for (std::size_t i = 0; i < id["sensitivity"].size() && i < id["names"].size(); ++i) {
      const double v = id["sensitivity"][i].is_number() ? id["sensitivity"][i].get<double>() : 0.0;
      if (smax > 0 && v < 0.03 * smax)
        weak +=
            (weak.empty() ? "" : ", ") +
            fmt::format("{} ({:.1g} of the largest)", id["names"][i].get<std::string>(), v / smax);
    }
    if (!weak.empty())
      notes.push_back("Weak sensitivity of the residuals (&lt; 3 % of the largest): <b>" +
                      HtmlEscape(weak) + "</b>.");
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
