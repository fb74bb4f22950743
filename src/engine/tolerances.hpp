// The one check of SimOptions' tolerances, for the batch and the real-time paths
// (private header).
#pragma once

#include <string>

#include "hrimpact/core/simulate.hpp"

namespace hrimpact::detail {

/// The smallest rtol double precision can meet: a session, which must not fail mid-run,
/// refuses a smaller one up front.
inline constexpr double kMinMeetableRtol = 1e-13;

/// Empty when rtol is in [rtol_min, 1) (in (0, 1) for rtol_min = 0) and atol_scale,
/// max_step and event_tol are > 0; otherwise a one-line reason naming the option.
std::string ValidateTolerances(const SimOptions& o, double rtol_min);

}  // namespace hrimpact::detail
