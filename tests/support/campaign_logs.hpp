// Campaign tests' inputs: a small measured-looking log on its own clock and units.
#pragma once

#include <string>

#include "hrimpact/data/campaign.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact::testing {

// A small measured-looking log: contact at t = 0.0105 s on the logger clock.
inline std::string LogCsv(double scale_disp = 1, bool up = false) {
  std::string s = "time_ms,Fz,marker3_z,gyro\n";
  for (int k = 0; k < 200; ++k) {
    const double t = k * 1e-3 + 0.2;  // own clock
    const double tau = t - 0.2105;
    const double f = tau > 0 ? 5 + 800 * tau : 0.0;
    const double d = tau > 0 ? 0.5 * tau : 0.0;
    s += std::to_string(t * 1e3) + "," + std::to_string(f) + "," +
         std::to_string((up ? -1 : 1) * d / scale_disp + 1.0) + "," +
         std::to_string(tau > 0 ? 57.29578 * tau : 0.0) + "\n";
  }
  return s;
}

// The message of loading the campaign in `dir` ("" when it loads).
inline std::string ErrorOfLoad(const std::string& dir) {
  try {
    LoadCampaign(dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace hrimpact::testing
