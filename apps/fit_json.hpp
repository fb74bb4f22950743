// `hrimpact fit --json`: a FitSummary as JSON, and back (for `report --fit FILE`). One
// home for the format's keys, written by `fit` and read by `report`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "hrimpact/estimation/fit.hpp"

namespace hrimpact::cli {

/// The summary as `fit --json` prints it (without the command's own "output" key).
nlohmann::json FitSummaryJson(const FitSummary& summary);

/// Reads a `fit --json` file into a summary (params: the model's defaults with the
/// estimates' values). Throws InputError naming the file and, for a field of the wrong
/// type, the field ("fit.json: iterations: expected a number").
FitSummary LoadFitSummaryJson(const std::string& path);

}  // namespace hrimpact::cli
