// The motion flags' texts of keyword arguments, for the tool's own motion parsing.
#pragma once

#include <string>

#include "bind.hpp"
#include "motion_flags.hpp"

namespace hrimpact::py {

/// The flags' texts (cli::MotionArgs) of the motion keyword arguments, each value turned
/// into text by `text` (a quantity for simulate, a range for sweep; None: not given).
cli::MotionArgs MotionArgTexts(const std::string& motion, const pb::handle& speed,
                               const pb::handle& detect_force, const pb::handle& latency,
                               const pb::handle& brake, const std::string& after,
                               const pb::handle& retract_speed,
                               std::string (*text)(const pb::handle&));

}  // namespace hrimpact::py
