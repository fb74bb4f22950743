// The report's "Robot motion" section: one robot motion (decel, reactive or profile)
// judged with each section's parameters by the one verdict function (Assess).
#include <sstream>

#include "hrimpact/safety/assessment.hpp"
#include "report_internal.hpp"

namespace hrimpact::report::detail {

namespace {

std::string Ms(const std::optional<double>& t) { return t ? Fmt(*t * 1e3) : "–"; }

std::string Row(const Loaded& L, const Assessment& a) {
  std::ostringstream h;
  const Metrics& m = a.metrics;
  h << "<tr><td class=l><a href=\"#" << L.id << "\">" << HtmlEscape(L.title)
    << "</a></td><td class=l>" << ModelName(L.campaign.model) << "</td>";
  if (a.status != SimStatus::kOk) {
    h << "<td colspan=6 class=l>simulation failed (" << SimStatusName(a.status)
      << "): " << HtmlEscape(a.message) << "</td><td class=l>INVALID</td></tr>\n";
    return h.str();
  }
  const SafetyCriterion* g = a.governing >= 0 ? &a.criteria[a.governing] : nullptr;
  h << "<td>" << Fmt(m.peak_force) << "</td><td>" << Ms(m.t_detect) << "</td><td>"
    << Fmt(m.reached_depth * 1e3) << "</td><td>" << Fmt(m.final_force) << "</td><td class=l>"
    << (g ? HtmlEscape(g->quantity) : "–") << "</td><td>" << (g ? Pct(g->margin) : "–")
    << "</td><td class=l><b>" << VerdictName(a.verdict) << "</b>";
  for (const std::string& r : a.reasons)
    h << "<br><span class=small>" << HtmlEscape(r) << "</span>";
  for (const std::string& w : a.run.domain)
    h << "<br><span class=small>outside the validated domain: " << HtmlEscape(w) << "</span>";
  h << "</td></tr>\n";
  return h.str();
}

}  // namespace

std::string MotionHtml(const ReportInput& in, const std::vector<Loaded>& secs, const IsoData& iso) {
  Scenario sc;
  sc.robot = *in.motion;
  sc.contact = in.motion_contact;
  sc.t_end = SettledEndTime(sc.robot);
  // The maps may draw another region's limit: its verdict then says the models are of a
  // lower arm (AssessOptions::allow_other_region).
  AssessOptions o;
  o.region = in.iso_region;
  o.site = in.iso_site;
  o.area = in.iso_area;
  o.allow_other_region = true;
  std::ostringstream h;
  h << "<h2 id=motion>Robot motion</h2>\n<p>" << HtmlEscape(in.motion_text) << ", "
    << ContactName(sc.contact) << " contact, window t_end = " << Fmt(sc.t_end)
    << " s, judged with each section's parameters against the ISO/TS 15066 limits of <i>"
    << HtmlEscape(in.iso_region) << "</i>"
    << (in.iso_area ? " (contact area " + Fmt(*in.iso_area) + " cm²)" : std::string())
    << ": the full verdict, transient and quasi-static (docs/safety.md).</p>\n"
    << "<table><tr><th class=l>section</th><th class=l>model</th><th>peak force [N]</th>"
       "<th>detected [ms]</th><th>depth reached [mm]</th><th>force at t_end [N]</th>"
       "<th class=l>governing</th><th>margin [%]</th><th class=l>verdict</th></tr>\n";
  SimData ws;
  for (const Loaded& L : secs) h << Row(L, Assess(L.params, sc, iso, o, ws));
  h << "</table>\n";
  return h.str();
}

}  // namespace hrimpact::report::detail
