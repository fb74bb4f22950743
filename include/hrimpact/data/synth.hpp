// Synthetic campaigns: the paper's experiment grid (docs/model.md §5) simulated, sampled like a
// logger (pre-contact baseline, own clock, Gaussian noise, optional force-sensor ringing).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact {

/// A damped force-sensor resonance added after the force peak:
/// A exp(-ζ 2π f τ) sin(2π f sqrt(1-ζ²) τ), τ = t - t_peak.
struct Ringing {
  double hz = 0;         ///< natural frequency f [Hz]; 0: none
  double damping = 0;    ///< damping ratio ζ in [0, 1)
  double amplitude = 0;  ///< A [N]
};

/// What `hrimpact synth` generates.
struct SynthOptions {
  ModelParams params;          ///< the "true" parameters
  std::vector<double> depths;  ///< stop depths [m]; empty: the paper's (§5)
  std::vector<double> decels;  ///< decelerations [m/s^2]; empty: 1..5
  Contact contact = Contact::kBilateral;
  double rate = 1000;         ///< sample rate [Hz]
  double pre_trigger = 0.05;  ///< logging before contact [s] (plus a seeded sub-sample jitter)
  double duration = 0.5;      ///< logging after contact [s]
  double noise_force = 0.2;   ///< force noise σ [N]
  double noise_vel =
      -1;  ///< velocity noise σ: PMLA omega [rad/s], human vel [m/s]; < 0: model default
  double noise_disp = 5e-5;  ///< displacement noise σ [m]
  Ringing ringing;
  std::uint64_t seed = 1;
};

/// Default velocity noise of a model (PMLA gyroscope 0.02 rad/s, human 0.002 m/s).
double DefaultVelNoise(ModelKind kind);

/// One synthetic experiment's CSV text and its metadata.
struct SynthExperiment {
  std::string name;  ///< "h20_a3"
  double depth = 0, decel = 0;
  double contact_time = 0;  ///< contact on the logger clock [s]
  std::string csv;
};

/// The experiments, or the simulation that failed (a numerical outcome, not an exception).
struct SynthResult {
  SimStatus status = SimStatus::kOk;  ///< the first failed simulation's; kOk: all ran
  /// status != kOk: "simulation of h20_a3 failed (STATUS): CAUSE at t = T s".
  std::string message;
  std::vector<SynthExperiment> experiments;  ///< empty unless status is kOk
  bool ok() const { return status == SimStatus::kOk; }
};

/// Generates the experiments (deterministic for a seed). Throws InputError on bad options
/// (a simulation refusing its input included); a failed simulation is the result's status.
[[nodiscard]] SynthResult Synthesize(const SynthOptions& options);

/// The campaign.toml text describing `experiments` (marked synthetic, with the true
/// parameters and the generator's settings in [meta]).
std::string SynthCampaignToml(const SynthOptions& options,
                              const std::vector<SynthExperiment>& experiments);

/// Writes DIR/campaign.toml and DIR/<name>.csv (creates DIR; files written atomically).
/// A failed simulation writes nothing and is the returned status.
[[nodiscard]] SynthResult WriteSynthCampaign(const std::string& dir, const SynthOptions& options);

/// Experiment name "h20_a3" for depth [m] and deceleration [m/s^2].
std::string ExperimentName(double depth, double decel);

}  // namespace hrimpact
