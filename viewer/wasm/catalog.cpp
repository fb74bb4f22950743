// What the page bundles besides the model: campaign experiments (aligned by the library's
// campaign loader), their fitted parameter files (made by `hrimpact fit` when the page is
// built) and the ISO/TS 15066 body-model data. The files sit in the module's embedded
// file system under /data (viewer/viewer.mk).
#include "catalog.hpp"

#include <fmt/format.h>

#include <map>

#include "hrimpact/core/error.hpp"
#include "hrimpact/data/campaign.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/safety/iso.hpp"
#include "request.hpp"

namespace hrimpact::wasm {
namespace {

using nlohmann::json;

// The bundled campaigns: id (the folder under /data/campaigns) -> fitted parameter file.
struct Bundled {
  const char* id;
  const char* fit;
};
constexpr Bundled kBundled[] = {{"pmla", "/data/fits/pmla.toml"},
                                {"human/S1", "/data/fits/human_S1.toml"}};

const Bundled& Find(const std::string& id) {
  for (const auto& b : kBundled)
    if (id == b.id) return b;
  throw InputError(
      fmt::format("campaign: unknown bundled campaign '{}' (expected pmla, human/S1)", id));
}

const Campaign& Load(const std::string& id) {
  static std::map<std::string, Campaign> cache;
  auto it = cache.find(id);
  if (it == cache.end())
    it = cache.emplace(id, LoadCampaign(std::string("/data/campaigns/") + Find(id).id)).first;
  return it->second;
}

json Values(const ModelParams& p) {
  json out = json::object();
  for (std::size_t i = 0; i < p.size(); ++i) out[std::string(p.Info()[i].name)] = p.Get(i);
  return out;
}

}  // namespace

const IsoData& BundledIso() {
  static const IsoData iso = LoadIsoData(DefaultIsoDataPath());
  return iso;
}

json CatalogJson() {
  json campaigns = json::array();
  for (const auto& b : kBundled) {
    const Campaign& c = Load(b.id);
    json names = json::array();
    for (const auto& e : c.experiments) names.push_back(e.name);
    campaigns.push_back({{"id", b.id},
                         {"model", std::string(ModelName(c.model))},
                         {"synthetic", c.synthetic},
                         {"experiments", names},
                         {"fitted", Values(LoadParamFile(b.fit, c.model).params)}});
  }
  const IsoData& iso = BundledIso();
  json regions = json::array();
  for (const auto& r : iso.regions) {
    json sites = json::array();
    for (const auto& s : r.sites) sites.push_back({{"id", s.id}, {"name", s.name}});
    regions.push_back({{"id", r.id}, {"name", r.name}, {"sites", sites}});
  }
  json motions = json::array();
  for (auto m : kMotions) motions.push_back(std::string(m));
  return {{"campaigns", campaigns},
          {"motions", motions},
          {"iso", {{"standard", iso.standard}, {"regions", regions}}}};
}

json ExperimentJson(const json& req) {
  static constexpr std::string_view kFields[] = {"campaign", "name"};
  RefuseUnknownFields(req, kFields);
  const Campaign& c = Load(StringField(req, "campaign").value_or(""));
  const std::string name = StringField(req, "name").value_or("");
  const Experiment* e = c.Find(name);
  if (!e) throw InputError(fmt::format("name: no experiment '{}' in campaign '{}'", name, c.dir));
  json out{{"name", e->name},
           {"model", std::string(ModelName(c.model))},
           {"depth", e->robot.depth},
           {"decel", e->robot.decel},
           {"t", e->t}};
  for (int ch = 0; ch < kNumChannels; ++ch) {
    const auto channel = static_cast<Channel>(ch);
    if (e->Has(channel)) out[std::string(ChannelName(channel))] = e->Get(channel);
  }
  return out;
}

}  // namespace hrimpact::wasm
