// The page's bundled data: campaign experiments, their fits and the ISO body model.
#pragma once

#include <nlohmann/json.hpp>

#include "hrimpact/safety/iso.hpp"

namespace hrimpact::wasm {

/// {campaigns: [{id, model, synthetic, experiments, fitted}], motions, iso: {standard, regions}}.
nlohmann::json CatalogJson();
/// {campaign, name} -> the aligned experiment {name, model, depth, decel, t, force, ...}.
nlohmann::json ExperimentJson(const nlohmann::json& request);
/// The bundled ISO/TS 15066 body-model data (loaded once).
const IsoData& BundledIso();

}  // namespace hrimpact::wasm
