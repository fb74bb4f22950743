// The verdict badge: the page's request judged by the library's Assess() against the
// bundled ISO/TS 15066 body model, as the AssessmentJson() object `hrimpact assess --json`
// prints.
#include "assess.hpp"

#include "catalog.hpp"
#include "cli_common.hpp"
#include "hrimpact/safety/assessment.hpp"
#include "request.hpp"

namespace hrimpact::wasm {

using nlohmann::json;

std::string AssessJson(const std::string& request) {
  const json fields = ParseObject(request);
  const Request req = ParseRequest(request);
  AssessOptions o;
  o.region = fields.value("region", std::string(kModelRegion));
  o.site = fields.value("site", std::string());
  o.area = cli::ParseArea(FieldText(fields, "area"), "area");
  o.allow_other_region = fields.value("allow_other_region", false);
  o.energy = fields.value("energy", true);
  const Assessment a = Assess(req.params, req.scenario, BundledIso(), o, SharedWorkspace());
  return AssessmentJson(a, /*indent=*/-1);
}

}  // namespace hrimpact::wasm
