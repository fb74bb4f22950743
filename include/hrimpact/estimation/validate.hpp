// Validation of parameters on a campaign: per-experiment peak errors and RMSE (the paper's
// §3.1.9 / §3.2.7 made numeric).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"
#include "hrimpact/data/campaign.hpp"

namespace hrimpact {

/// One experiment's comparison. Measured peaks are RobustPeak() estimates (a quadratic
/// over the top of a smoothed copy, noise from the pre-contact samples), so that sensor
/// noise does not inflate them as it does the raw maximum (most on plateaus); the model's
/// are those of the continuous solution (docs/model.md §7).
struct ValidationRow {
  std::string name;
  bool train = false;
  double depth = 0, decel = 0;
  double peak_force_meas = 0, peak_force_model = 0, err_force_pct = 0;  ///< [N], [%]
  bool has_vel = false;
  Channel vel_channel = Channel::kVel;                            ///< omega (PMLA gyroscope) or vel
  double peak_vel_meas = 0, peak_vel_model = 0, err_vel_pct = 0;  ///< max |.|
  bool has_disp = false;
  double max_disp_meas = 0, max_disp_model = 0, err_disp_pct = 0;  ///< [m], [%]
  // A channel the experiment lacks has NaN figures (has_vel / has_disp false); so has an
  // error relative to a measured peak of 0.
  std::array<double, kNumChannels> rmse{};  ///< per channel (SI), NaN when absent
  std::string failure;  ///< non-empty: the simulation failed (row excluded from the stats)
};

/// Summary over a group of rows (mean and max of |error| in %). A channel's figures are
/// over the rows that have it (count_vel, count_disp) and NaN when none has: an absent
/// channel is no match.
struct ValidationStats {
  int count = 0, count_vel = 0, count_disp = 0;
  double mean_force = 0, max_force = 0, mean_vel = 0, max_vel = 0, mean_disp = 0, max_disp = 0;
};

struct ValidationReport {
  std::vector<ValidationRow> rows;
  ValidationStats held_out, train, all;
  int failed = 0;  ///< rows whose simulation failed
};

/// Simulates every experiment with `params` and compares. Experiments named in `train`
/// are marked as training ones. A failed simulation (after a retry at rtol 1e-10) marks its
/// row (`failure`) and is left out of the statistics.
ValidationReport Validate(const Campaign& campaign, const ModelParams& params,
                          const std::vector<std::string>& train,
                          Contact contact = Contact::kBilateral);

/// The `train = [...]` list of a parameter file's [meta] (written by `hrimpact fit`), or empty.
std::vector<std::string> ReadTrainList(const std::string& params_path);

}  // namespace hrimpact
