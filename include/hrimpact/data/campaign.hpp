// Measurement campaigns: campaign.toml + one CSV per experiment (docs/model.md §5).
//
//   model = "pmla"                 # or "human"
//   synthetic = true               # optional; written by `hrimpact synth`
//   [channels]                     # optional, for every experiment: channel -> column
//   force = { column = "Fz" }                        # a JR3 force in N
//   disp  = { column = "marker3_z", scale = -0.001 } # Optotrak mm, pointing up
//   omega = { column = "gyro", scale = 0.0174533 }   # deg/s -> rad/s
//   [[experiment]]
//   name  = "h20_a3"
//   file  = "h20_a3.csv"
//   depth = 0.020                  # m, or "20mm"
//   decel = 3.0                    # m/s^2
//   subject = "S1"                 # optional
//   channels = { force = "Fz" }    # optional per-experiment mapping (overrides)
//
// Any other key or table is an error (FILE:LINE:COL); free-form data go in [meta] (or
// `meta = { ... }` in an experiment).
// Channels: t [s] (required), force [N] (required: the onset is detected on it),
// omega [rad/s] (PMLA gyroscope), vel [m/s], disp [m]; absent channels are absent.
// Each may be mapped to a column with a scale factor (sign included) or `sign = -1`.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hrimpact/core/params.hpp"
#include "hrimpact/core/robot.hpp"

namespace hrimpact {

/// Measured channels.
enum class Channel : int { kForce = 0, kOmega = 1, kVel = 2, kDisp = 3 };
inline constexpr int kNumChannels = 4;
/// "force", "omega", "vel", "disp".
std::string_view ChannelName(Channel c);
/// Unit of a channel ("N", "rad/s", "m/s", "m").
std::string_view ChannelUnit(Channel c);

/// One experiment, aligned: contact (the detected onset) is t = 0.
struct Experiment {
  std::string name;
  std::string file;     ///< CSV path as given (relative to the campaign folder)
  std::string subject;  ///< optional
  RobotMotion robot;
  std::vector<double> t;                            ///< aligned time [s]; negative before the onset
  std::array<std::vector<double>, kNumChannels> q;  ///< SI values; empty when absent
  std::size_t onset = 0;                            ///< index of the onset sample (t[onset] == 0)
  double clock_onset = 0;                           ///< onset time on the logger's own clock [s]
  double dt = 0;                                    ///< median sample spacing [s]

  bool Has(Channel c) const { return !q[static_cast<int>(c)].empty(); }
  const std::vector<double>& Get(Channel c) const { return q[static_cast<int>(c)]; }
  /// Last aligned time [s].
  double TEnd() const { return t.empty() ? 0.0 : t.back(); }
};

/// A loaded campaign.
struct Campaign {
  std::string dir;
  ModelKind model = ModelKind::kPmla;
  bool synthetic = false;
  std::vector<Experiment> experiments;
  /// Plausibility warnings ("FILE:LINE:COL: reason"): a force peak below 1 N or above
  /// 5 kN, a force swinging negative (a sign error), a sample rate below 200 Hz.
  std::vector<std::string> warnings;

  /// Experiment by name, or nullptr.
  const Experiment* Find(std::string_view name) const;
  /// Indices of the named experiments; throws InputError naming `flag` for an unknown name.
  std::vector<std::size_t> Select(const std::vector<std::string>& names,
                                  std::string_view flag) const;
};

/// Loading options.
struct CampaignOptions {
  double filter_hz = 0;        ///< zero-phase low-pass cut-off [Hz] for all channels; 0: off
  double onset_threshold = 0;  ///< force rise above baseline [N] marking contact; 0: automatic
  bool zero_baseline = true;   ///< subtract each channel's pre-onset mean
};

/// Loads DIR/campaign.toml and its CSVs, aligns every experiment on its force onset and
/// optionally filters. Throws InputError "FILE:LINE:COL: reason" for malformed TOML,
/// unknown keys, a missing column, a non-numeric / NaN cell, time not strictly
/// increasing, an empty file, or no onset found.
Campaign LoadCampaign(const std::string& dir, const CampaignOptions& options = {});

/// Result of onset detection on a force signal.
struct Onset {
  std::size_t index = 0;  ///< the sample before the rise
  double baseline = 0;    ///< pre-contact force level [N]
  double noise = 0;       ///< robust pre-contact noise level (1.4826 MAD) [N]
  double threshold = 0;   ///< absolute threshold crossed [N]
};
/// Detects the impact onset: the force rising through a threshold (baseline + max(5σ,
/// 5 % of the rise), or baseline + `threshold` when > 0), refined back to the last
/// sample before the rise. Throws InputError prefixed by `where` when none is found.
Onset DetectOnset(std::span<const double> force, std::string_view where, double threshold = 0);

/// Zero-phase low-pass (2nd-order Butterworth, forward and backward, steady-state start
/// with odd-reflection padding): cut-off `fc` [Hz] at sample rate `fs` [Hz], fc < fs/2.
std::vector<double> LowPassZeroPhase(std::span<const double> x, double fs, double fc);

}  // namespace hrimpact
