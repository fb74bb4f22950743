// Python signatures and docstrings of simulate / simulate_at / params / Result.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include "bind.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact::py {

namespace {

constexpr const char* kSimulateArgs = R"(
Arguments (keyword-only after `model`); numbers in SI units, or strings with a unit
suffix as the command-line flags take them ("20mm", "10ms", "300mm/s", "0.1kN"):
  model         "pmla" | "human"
  motion        "decel" (the paper's: decelerate from contact) | "reactive" (approach at
                `speed`, detect at `detect_force`, react after `latency`, brake at
                `brake`, then hold or retract) | "profile" (logged knots); docs/motions.md
  depth         decel: stop depth h [m]
  decel         decel: deceleration a [m/s^2] (required)
  speed         decel: contact speed v [m/s] instead of depth (h = v^2/(2a));
                reactive: the approach speed v [m/s] (required)
  detect_force  reactive: detection threshold F_det [N] (required)
  latency       reactive: reaction latency t_lat [s] (default 0)
  brake         reactive: braking deceleration a_b [m/s^2] (required)
  after         reactive: "hold" (default) | "retract" once braked to rest
  retract_speed reactive, after="retract": retract speed v_ret [m/s] (required)
  profile       profile: a CSV path (columns t [s], s [m], optional v [m/s]), an (n, 2) /
                (n, 3) array of knots (t, s[, v]), the arrays (t, s[, v]), or a dict /
                DataFrame with columns "t", "s"[, "v"]; t from 0 increasing, s(0) = 0
  contact       "bilateral" (the paper's) | "unilateral"
  robot_mass    decel, reactive (hold): the robot effective mass m_R [kg]; the arm slows
                the robot (docs/model.md §11); None (default): a prescribed motion
  drive_force   with robot_mass: the controller's force before the reaction [N] (default 0)
  contact_law   "kelvin-voigt" | "hunt-crossley" (docs/model.md §12); None: the params'
  t_end         end time [s]; None (default): the robot's stop + 0.5 s settling, the
                window of the CLI and the page (a reactive robot: + 0.5 s to detect)
  dt            sample spacing [s]
  params        None (defaults), a parameter file path, or a dict name -> value
  rtol          relative tolerance of the integrator
  method        the integrator: "dopri5" (default) | "dop853" (docs/numerics.md)
  samples       False: metrics only (fastest; .samples is empty)
Arguments of another motion are refused. Raises TypeError (an argument of the wrong
type, or an unknown one: the message names it and lists the expected ones), InputError
(a bad value: the library's one-line message naming the argument, a profile CSV's as
FILE:LINE:COL) or SimulationError (numerical failure; .status names it).)";

// The keyword arguments, matched by name over the ones given only: pybind11's own
// matching looks every declared argument up in the dict, a third of the call's overhead.
constexpr std::string_view kTimes[] = {"times"};
constexpr std::string_view kAtOwn[] = {"t_end", "params", "rtol", "method"};
constexpr std::string_view kSimulateOwn[] = {"t_end", "dt", "params", "rtol", "method", "samples"};

SimulateKwargs ParseKwargs(std::string_view fn, const std::string& model, const pb::kwargs& kw,
                           bool at, pb::object* times) {
  SimulateKwargs k;
  k.kind = ModelArg(model);
  pb::object params = pb::none();  // read once contact_law is known
  for (const auto& [key, value] : kw) {
    const std::string_view name = KeyName(key);
    if (SetMotionKwarg(name, value, k.motion)) continue;
    if (name == "t_end")
      k.motion.spec.t_end = OptQuantity(value, name, Quantity::kTime);
    else if (name == "params")
      params = pb::reinterpret_borrow<pb::object>(value);
    else if (name == "rtol")
      k.rtol = Float(value, name);
    else if (name == "method")
      k.method = MethodNamed(Str(value, name), name);
    else if (!at && name == "dt")
      k.dt = QuantityArg(value, name, Quantity::kTime);
    else if (!at && name == "samples")
      k.samples = Bool(value, name);
    else if (at && name == "times")
      *times = pb::reinterpret_borrow<pb::object>(value);
    else if (at)
      UnexpectedKwarg(fn, name, {kTimes, kMotionKwargs, kAtOwn});
    else
      UnexpectedKwarg(fn, name, {kMotionKwargs, kSimulateOwn});
  }
  k.params = ParamsArg(k.kind, params, k.motion.contact_law);
  return k;
}

}  // namespace

void RegisterSimulate(pb::module_& m) {
  pb::class_<PyResult>(m, "Result", "One simulated impact. Built by simulate() / simulate_at().")
      .def_property_readonly("metrics", &PyResult::Metrics,
                             "dict with the keys of `hrimpact simulate --metrics-json` (SI: "
                             "N, m, m/s, s, rad; 'events' and 'status' included)")
      .def_property_readonly("samples", &PyResult::Samples,
                             "dict column -> numpy array, the columns of `simulate --output` "
                             "(t [s], s [m], force [N], x [m], angles [rad], rates [rad/s], "
                             "disp [m], vel [m/s] as float64; modes as int32)")
      .def_property_readonly("events", &PyResult::Events,
                             "list of {'t' [s], 'kind', 'joint'}: every located mode switch")
      .def_property_readonly(
          "status", [](const PyResult& r) { return std::string(SimStatusName(r.result.status)); },
          "'ok' (a failed simulation raises SimulationError)")
      .def_property_readonly("model",
                             [](const PyResult& r) { return std::string(ModelName(r.kind)); })
      .def("to_pandas", &PyResult::ToPandas, "The samples as a pandas.DataFrame.")
      .def("__repr__", [](PyResult& r) -> std::string {
        const Metrics& mt = r.result.metrics;
        return fmt::format("<hrimpact.Result {} peak_force={:.5g} N max_disp={:.5g} m, {} samples>",
                           ModelName(r.kind), mt.peak_force, mt.max_disp, r.samples.size());
      });

  // The docstrings carry the full signature (pybind11's would read "**kwargs").
  pb::options sig;
  sig.disable_function_signatures();
  m.def(
      "simulate",
      [](const std::string& model, const pb::kwargs& kw) {
        return RunSimulate(ParseKwargs("simulate", model, kw, false, nullptr), nullptr, 0);
      },
      pb::arg("model"),
      (std::string("simulate(model, *, depth=None, decel=None, motion='decel', speed=None, "
                   "detect_force=None, latency=None, brake=None, after='hold', "
                   "retract_speed=None, profile=None, contact='bilateral', robot_mass=None, "
                   "drive_force=None, contact_law=None, t_end=None, "
                   "dt=1e-3, params=None, rtol=1e-8, method='dopri5', samples=True) -> Result\n\n"
                   "Simulates one impact (`hrimpact simulate`).\n") +
       kSimulateArgs)
          .c_str());

  m.def(
      "simulate_at",
      [](const std::string& model, const pb::kwargs& kw) {
        pb::object times_arg;
        SimulateKwargs k = ParseKwargs("simulate_at", model, kw, true, &times_arg);
        if (!times_arg) throw pb::type_error("simulate_at() missing keyword argument 'times'");
        if (PyUnicode_Check(times_arg.ptr()) || PyBytes_Check(times_arg.ptr()))
          WrongType("times", "a 1-D array of times [s]", times_arg);
        const auto times =
            pb::array_t<double, pb::array::c_style | pb::array::forcecast>::ensure(times_arg);
        if (!times || times.ndim() != 1) WrongType("times", "a 1-D array of times [s]", times_arg);
        k.dt = 0.0;
        try {
          return RunSimulate(k, times.data(), static_cast<std::size_t>(times.size()));
        } catch (const InputError& e) {
          // The library's sampling check speaks of "sample time(s)": the argument is times.
          const std::string m = e.what();
          if (m.rfind("sample time", 0) == 0) throw InputError("times: " + m);
          throw;
        }
      },
      pb::arg("model"),
      (std::string("simulate_at(model, *, times, depth=None, decel=None, motion='decel', "
                   "speed=None, detect_force=None, latency=None, brake=None, after='hold', "
                   "retract_speed=None, profile=None, contact='bilateral', robot_mass=None, "
                   "drive_force=None, contact_law=None, t_end=None, "
                   "params=None, rtol=1e-8, method='dopri5') -> Result\n\n"
                   "Simulates like simulate() and samples the continuous solution at `times` "
                   "[s] (sorted ascending, <= t_end; times < 0 give the rest state before "
                   "contact). The metrics are those over [0, t_end].\n") +
       kSimulateArgs)
          .c_str());

  sig.enable_function_signatures();
  m.def(
      "params",
      [](const std::string& model) {
        const ModelParams p(ModelArg(model));
        pb::dict out;
        for (std::size_t i = 0; i < p.size(); ++i)
          out[pb::str(std::string(p.Info()[i].name))] = p.Get(i);
        return out;
      },
      pb::arg("model"),
      "The model's default parameters, name -> value in the unit of param_info() "
      "(`hrimpact params`).");
  m.def(
      "param_info",
      [](const std::string& model) {
        pb::list out;
        for (const ParamInfo& i : ModelParams::InfoFor(ModelArg(model))) {
          pb::dict d;
          d["name"] = std::string(i.name);
          d["unit"] = std::string(i.unit);
          d["meaning"] = std::string(i.meaning);
          d["fitted"] = i.fitted;
          d["lower"] = i.lower;
          d["upper"] = i.upper;
          out.append(d);
        }
        return out;
      },
      pb::arg("model"),
      "Each parameter's name, unit, meaning, whether the paper fits it, and default fit "
      "bounds.");
}

}  // namespace hrimpact::py
