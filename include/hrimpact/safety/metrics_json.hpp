// The metrics JSON of `hrimpact simulate --metrics-json`: one function, so that every
// front end (CLI, Python, browser, FMU) gives the same keys.
#pragma once

#include <string>
#include <vector>

#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact {

/// Warnings on a result (strings, one per finding): the validated-domain warnings of
/// CheckRun() (assessment.hpp; for a reactive or profile motion the depth it reached, its
/// contact speed and braking, docs/model.md §9.4), then the motion's own ("not detected",
/// a truncated window).
std::vector<std::string> ResultWarnings(ModelKind kind, const Scenario& sc, const SimResult& res);

/// The metrics object as JSON text (`indent` < 0: one line). Keys: model, contact, motion,
/// depth, decel, t_end, v_init, t_imp, peak_force, t_peak_force, peak_vel, t_peak_vel,
/// max_disp, t_max_disp, final_force, final_disp, max_rotation, t_detect (null when
/// never detected), t_react, t_stop, stop_depth, switches, steps, rhs_evals, status,
/// warnings (array of strings), events (array of {t, kind, joint}); reactive adds
/// speed, detect_force, latency, brake, after, retract_speed; profile adds knots; a robot
/// with finite mass adds robot_mass, drive_force, reached_depth, robot_speed_at_peak.
std::string MetricsJson(ModelKind kind, const Scenario& sc, const SimResult& res, int indent = 2);
/// The same for a simulation with `params`, naming its tissue law as "contact_law" when it
/// is not the paper's Kelvin–Voigt (docs/model.md §12): "hunt-crossley".
std::string MetricsJson(const ModelParams& params, const Scenario& sc, const SimResult& res,
                        int indent = 2);

}  // namespace hrimpact
