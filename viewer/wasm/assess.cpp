// The verdict badge: the page's request judged by the library's Assess() against the
// bundled ISO/TS 15066 body model, as the AssessmentJson() object `hrimpact assess --json`
// prints.
#include "assess.hpp"

#include "catalog.hpp"
#include "hrimpact/core/units.hpp"
#include "hrimpact/safety/assessment.hpp"
#include "hrimpact/util/error.hpp"
#include "request.hpp"

namespace hrimpact::wasm {

using nlohmann::json;

std::string AssessJson(const std::string& request) {
  const json fields = ParseObject(request);
  const Request req = BuildRequest(ParseRequestSpec(fields, kAssessFields));
  AssessOptions o;
  o.region = StringField(fields, "region").value_or(std::string(kModelRegion));
  o.site = StringField(fields, "site").value_or(std::string());
  // [cm^2]: a number, or a string with an area unit ("150mm^2"); the library checks it.
  o.area = NumberInUnitField(fields, "area", "cm^2");
  o.allow_other_region = BoolField(fields, "allow_other_region").value_or(false);
  o.energy = BoolField(fields, "energy").value_or(true);
  const Assessment a = Assess(req.params, req.scenario, BundledIso(), o, SharedSimData());
  if (!req.scenario.robot.finite_mass()) return AssessmentJson(a, /*indent=*/-1);
  // A robot with finite mass: ISO/TS 15066 A.3's spring model of its mass beside it, as
  // `assess --json` gives it (docs/model.md §11).
  json j = json::parse(AssessmentJson(a, /*indent=*/-1));
  j["iso_spring_model"] = json::parse(
      SpringModelJson(IsoSpringModel(ResolveRegion(BundledIso(), o), a.site,
                                     req.scenario.robot.robot_mass, a.metrics.v_init, a.area)));
  return j.dump();
}

}  // namespace hrimpact::wasm
