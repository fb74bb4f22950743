// The binding's types and the registration of each part of the module.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "args.hpp"
#include "common.hpp"
#include "hrimpact/core/request.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact::py {

/// The motion's keyword arguments (simulate, simulate_at, assess, limit, RealtimeSession),
/// in the order of their docstrings.
inline constexpr std::string_view kMotionKwargs[] = {
    "motion", "depth",         "decel",   "speed",   "detect_force", "latency",     "brake",
    "after",  "retract_speed", "profile", "contact", "robot_mass",   "drive_force", "contact_law"};

/// The request of the motion keyword arguments, as typed values.
struct MotionKwargs {
  ScenarioSpec spec;                      // motion and contact (t_end is each function's own)
  bool motion_given = false;              // motion= was given (RealtimeSession: a built-in motion)
  bool field_given = false;               // another motion argument was given
  std::optional<ContactLaw> contact_law;  // contact_law= (the parameters' tissue law)
};
/// Reads the keyword `name` into `m` when it is one of kMotionKwargs (a quantity: a
/// number in SI or a str with a unit; None: not given); false otherwise. TypeError for a
/// wrong type, InputError for an unknown name of a motion, contact law or after-stop.
bool SetMotionKwarg(std::string_view name, const pb::handle& value, MotionKwargs& m);

/// The keyword arguments of simulate() / simulate_at(), as typed values.
struct SimulateKwargs {
  ModelKind kind = ModelKind::kPmla;
  MotionKwargs motion;  // t_end in motion.spec (nullopt: the settled window)
  ModelParams params;
  double dt = 1e-3;
  double rtol = 1e-8;
  Method method = Method::kDopri5;  // the integrator (SimOptions::method)
  bool samples = true;
};

/// hrimpact.Result: one simulation; the dicts and arrays are built on first access.
struct PyResult {
  ModelKind kind = ModelKind::kPmla;
  ContactLaw law = ContactLaw::kKelvinVoigt;  // the tissue law (the metrics' contact_law)
  Scenario scenario;
  SimResult result;  // status, message, metrics, events (samples below)
  std::vector<Sample> samples;

  pb::object Metrics();
  pb::dict Samples();
  pb::object Events();
  pb::object ToPandas();

 private:
  std::optional<pb::object> metrics_;
  std::optional<pb::dict> samples_;
};

/// The samples as one numpy array per CSV column (float64; modes int32).
pb::dict SamplesToNumpy(ModelKind kind, const std::vector<Sample>& samples,
                        bool robot_body = false);

/// The knots of a profile given as arrays: an (n, 2) / (n, 3) array, a sequence
/// (t, s[, v]) or a mapping / DataFrame with columns t, s[, v] (the library's checks).
ProfileKnots ProfileArrays(const pb::handle& profile);

/// Runs one simulation of the request (at `times` when non-null); raises on failure.
std::unique_ptr<PyResult> RunSimulate(const SimulateKwargs& k, const double* times,
                                      std::size_t n_times);

// The parts of the module, each adding its types and functions (module.cpp calls them in
// order: a type before the functions that take or return it).
void RegisterSimulate(pb::module_& m);
void RegisterSweep(pb::module_& m);
void BindExperiment(pb::module_& m);
void BindCampaign(pb::module_& m);
void BindIdentifiability(pb::module_& m);
void BindFit(pb::module_& m);       // fit (after Campaign)
void BindValidate(pb::module_& m);  // validate (after Campaign)
void RegisterSafety(pb::module_& m);
void RegisterAssess(pb::module_& m);  // assess, limit
void RegisterRobot(pb::module_& m);   // robot.mass, robot.map
void RegisterRealtime(pb::module_& m);

}  // namespace hrimpact::py
