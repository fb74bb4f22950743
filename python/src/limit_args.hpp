// The keyword arguments of assess() / limit() as typed values (assess.cpp), shared with
// robot.map(), whose model-based limit takes limit()'s.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "bind.hpp"
#include "hrimpact/safety/assessment.hpp"

namespace hrimpact::py {

// The keyword arguments of assess() / limit() as typed values: the motion ones as
// simulate() takes them, the region and its data, the window.
struct SafetyKwargs {
  ModelKind kind = ModelKind::kPmla;
  MotionKwargs motion;  // the motion, contact and t_end (None: the settled window)
  ModelParams params;
  AssessOptions options;
  bool has_region = false;
  std::string iso_data;                                   // empty: the bundled copy
  std::optional<double> max_depth, max_speed, min_speed;  // limit
};

/// The keyword arguments of `fn` ("assess" or "limit") for `model`: TypeError for an
/// unexpected or mistyped one, InputError for a bad value; region is required.
SafetyKwargs ParseSafetyKwargs(std::string_view fn, const std::string& model, const pb::kwargs& kw);
/// The ISO data, and the region, site and area checked against it.
IsoData IsoArgs(const SafetyKwargs& s);
/// limit's scenario and search options; returns the motion searched.
MotionKind LimitArgs(const SafetyKwargs& s, Scenario& sc, LimitOptions& lim);

}  // namespace hrimpact::py
