// Synthetic campaigns for the unit tests of fitting, identifiability and synthesis: the
// options of a small campaign, written to a fresh folder and loaded.
#pragma once

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hrimpact/core/params.hpp"
#include "hrimpact/data/campaign.hpp"
#include "hrimpact/data/synth.hpp"
#include "test_files.hpp"

namespace hrimpact::testing {

/// `kind`'s defaults with the given values set.
inline ModelParams ParamsWith(ModelKind kind,
                              std::initializer_list<std::pair<const char*, double>> values = {}) {
  ModelParams p(kind);
  for (const auto& [name, v] : values) p.Set(name, v);
  return p;
}

/// Synthesis of `params` with `seed`: the paper's grid, or the one experiment h20_a3
/// (20 mm, 3 m/s^2) when `one`; sensor noise off when `noise_free`.
inline SynthOptions SynthOf(const ModelParams& params, unsigned seed, bool one, bool noise_free) {
  SynthOptions o;
  o.params = params;
  o.seed = seed;
  if (one) o.depths = {0.02}, o.decels = {3};
  if (noise_free) o.noise_force = o.noise_vel = o.noise_disp = 0;
  return o;
}

/// `o` written into the fresh temp folder `name` and loaded.
inline Campaign SynthCampaign(const std::string& name, const SynthOptions& o) {
  const auto d = TempDir(name);
  const SynthResult r = WriteSynthCampaign(d.string(), o);
  if (!r.ok()) throw std::runtime_error(r.message);  // a test's own options: a bug
  return LoadCampaign(d.string());
}

}  // namespace hrimpact::testing
