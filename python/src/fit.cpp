// hrimpact.fit / validate: parameter estimation and validation on a campaign.
#include "hrimpact/estimation/fit.hpp"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "bind.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/estimation/validate.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact::py {

namespace {

std::vector<std::string> NamesArg(const pb::handle& v) {
  if (v.is_none()) return {};
  if (pb::isinstance<pb::str>(v)) return {v.cast<std::string>()};
  return v.cast<std::vector<std::string>>();
}

pb::dict ParamsDict(const ModelParams& p) {
  pb::dict d;
  for (std::size_t i = 0; i < p.size(); ++i) d[pb::str(std::string(p.Info()[i].name))] = p.Get(i);
  return d;
}

}  // namespace

void BindIdentifiability(pb::module_& m) {
  using Id = Identifiability;
  pb::class_<Id> id(m, "Identifiability",
                    "Local identifiability of a fit, from the Jacobian of the residuals.");
  pb::class_<Id::Combination>(id, "Combination")
      .def_readonly("params", &Id::Combination::params)
      .def_readonly("direction", &Id::Combination::direction, "unit vector over `names`")
      .def_readonly("singular_value", &Id::Combination::singular_value, "relative to the largest");
  pb::class_<Id::Pair>(id, "Pair")
      .def_readonly("a", &Id::Pair::a)
      .def_readonly("b", &Id::Pair::b)
      .def_readonly("r", &Id::Pair::r, "correlation of the estimates");
  pb::class_<Id::Determined>(id, "Determined")
      .def_readonly("name", &Id::Determined::name)
      .def_readonly("unit", &Id::Determined::unit)
      .def_readonly("value", &Id::Determined::value)
      .def_readonly("ci_low", &Id::Determined::ci_low, "95 % interval")
      .def_readonly("ci_high", &Id::Determined::ci_high);
  DefReadonly(id, "names", &Id::names, "log_space", &Id::log_space, "value", &Id::value, "unit",
              &Id::unit, "at_bound", &Id::at_bound, "sensitivity", &Id::sensitivity,
              "singular_values", &Id::singular_values, "correlation", &Id::correlation,
              "unidentifiable", &Id::unidentifiable, "correlated", &Id::correlated, "flagged",
              &Id::flagged, "weak", &Id::weak, "identifiable", &Id::identifiable, "ci_high",
              &Id::ci_high, "residual_sigma", &Id::residual_sigma, "combinations",
              &Id::combinations, "note", &Id::note);
  id.def_readonly("std_error", &Id::std_error, "NaN: not determined")
      .def_readonly("ci_low", &Id::ci_low, "95 % interval (NaN: not determined)")
      .def("summary", &IdentifiabilitySummary,
           "The report as text lines, as `hrimpact fit` prints it.");
}

namespace {

// Fit results keep the bounds they were fitted within (for the parameter file).
struct PyFit {
  FitSummary result;
  ParamBounds bounds;
};

PyFit RunFit(const Campaign& c, const pb::object& train, const pb::object& fit,
             const pb::object& start, const pb::object& bounds, const std::string& method,
             const std::string& criterion, const pb::object& weights, bool log_space,
             const std::string& contact, long max_evals, unsigned seed, unsigned threads,
             bool identifiability) {
  FitOptions o;
  o.method = ParseFitMethod(method, "method");
  o.criterion = PresetCriterion(ParseCriterionKind(criterion, "criterion"));
  if (!weights.is_none()) {
    std::string w;
    for (const auto& x : weights.cast<pb::sequence>())
      w += fmt::format("{}{}", w.empty() ? "" : ",", x.cast<double>());
    o.criterion.weights = ParseWeights(w, "weights");
  }
  o.log_space = log_space;
  o.contact = ContactArg(contact);
  if (max_evals < 0) throw InputError("max_evals: must be > 0");
  o.max_evals = max_evals;
  o.seed = seed;
  o.threads = threads;
  o.identifiability = identifiability;
  o.fit_names = NamesArg(fit);
  PyFit out;
  ModelParams p(c.model);
  if (!start.is_none() && !pb::isinstance<pb::dict>(start)) {
    ParamFile pf = LoadParamFile(PathArg(start), c.model);
    p = pf.params;
    out.bounds = pf.bounds;
  } else {
    p = ParamsArg(c.model, start);
  }
  if (!bounds.is_none())
    for (const auto& [k, v] : bounds.cast<pb::dict>()) {
      const auto lh = v.cast<std::pair<double, double>>();
      out.bounds[pb::str(k)] = lh;
    }
  o.bounds = out.bounds;
  const std::vector<std::string> names = NamesArg(train);
  if (names.empty()) throw InputError("train: name at least one experiment to fit on");
  const auto idx = c.Select(names, "train");
  pb::gil_scoped_release nogil;
  out.result = Fit(c, idx, p, o);
  return out;
}

}  // namespace

void BindFit(pb::module_& m) {
  pb::class_<PyFit>(m, "FitSummary", "Outcome of fit() (`hrimpact fit`).")
      .def_property_readonly(
          "params", [](const PyFit& f) { return ParamsDict(f.result.params); },
          "all parameters, the fitted ones replaced (name -> value)")
      .def_property_readonly(
          "model", [](const PyFit& f) { return std::string(ModelName(f.result.params.kind())); })
      .def_property_readonly(
          "estimates",
          [](const PyFit& f) {
            pb::list l;
            for (const auto& e : f.result.estimates)
              l.append(pb::dict(pb::arg("name") = e.name, pb::arg("unit") = e.unit,
                                pb::arg("start") = e.start, pb::arg("value") = e.value,
                                pb::arg("lower") = e.lower, pb::arg("upper") = e.upper,
                                pb::arg("at_bound") = e.at_bound));
            return l;
          },
          "fitted parameters: name, unit, start, value, lower, upper, at_bound")
      .def_property_readonly("method", [](const PyFit& f) { return f.result.method; })
      .def_property_readonly(
          "criterion",
          [](const PyFit& f) { return std::string(CriterionName(f.result.criterion.kind)); })
      .def_property_readonly("criterion_start",
                             [](const PyFit& f) { return f.result.criterion_start; })
      .def_property_readonly("criterion_value",
                             [](const PyFit& f) { return f.result.criterion_value; })
      .def_property_readonly("iterations", [](const PyFit& f) { return f.result.iterations; })
      .def_property_readonly("evaluations", [](const PyFit& f) { return f.result.evaluations; })
      .def_property_readonly("simulations", [](const PyFit& f) { return f.result.simulations; })
      .def_property_readonly(
          "seconds", [](const PyFit& f) { return f.result.seconds; }, "[s]")
      .def_property_readonly(
          "converged",
          [](const PyFit& f) { return f.result.termination == TerminationType::kConvergence; })
      .def_property_readonly(
          "termination",
          [](const PyFit& f) { return std::string(TerminationTypeName(f.result.termination)); },
          "convergence | no_convergence | failure")
      .def_property_readonly("message", [](const PyFit& f) { return f.result.message; })
      .def_property_readonly("train", [](const PyFit& f) { return f.result.train; })
      .def_property_readonly(
          "time_shifts", [](const PyFit& f) { return f.result.time_shifts; },
          "contact time after the detected onset per training experiment [s]")
      .def_property_readonly(
          "identifiability", [](const PyFit& f) { return f.result.identifiability; },
          "an Identifiability object")
      .def(
          "brief_report", [](const PyFit& f) { return f.result.BriefReport(); },
          "One line: method, criterion start -> final, costs, termination.")
      .def(
          "full_report",
          [](const PyFit& f, const std::string& budget) { return f.result.FullReport(budget); },
          pb::arg("budget") = "max_evals", "The text `hrimpact fit` prints.")
      .def(
          "save",
          [](const PyFit& f, const pb::object& path) {
            WriteFileAtomic(PathArg(path), FormatFitSummary(f.result, f.bounds, f.result.campaign));
          },
          pb::arg("path"),
          "Writes the fitted parameter file (TOML, as `fit --output`), atomically.")
      .def("__repr__", [](const PyFit& f) {
        return fmt::format("<hrimpact.FitSummary {} criterion {:.6g} -> {:.6g}, {} evaluations>",
                           f.result.method, f.result.criterion_start, f.result.criterion_value,
                           f.result.evaluations);
      });

  m.def("fit", &RunFit, pb::arg("campaign"), pb::kw_only(), pb::arg("train"),
        pb::arg("fit") = pb::none(), pb::arg("start") = pb::none(), pb::arg("bounds") = pb::none(),
        pb::arg("method") = "robust", pb::arg("criterion") = "normalized",
        pb::arg("weights") = pb::none(), pb::arg("log_space") = true,
        pb::arg("contact") = "bilateral", pb::arg("max_evals") = 0, pb::arg("seed") = 1u,
        pb::arg("threads") = 0u, pb::arg("identifiability") = true,
        R"(Fits model parameters to training experiments (`hrimpact fit`, paper eq. 15).

  train      experiment name(s) to fit on
  fit        names of the parameters to fit (default: the model's fitted ones)
  start      start values: None (defaults), a parameter file (its [bounds] used) or a dict
  bounds     dict name -> (lower, upper) overriding the default bounds
  method     "robust" | "fminsearch" (the paper's) | "sbplx" | "mlsl"
  criterion  "normalized" | "paper";  weights: (wv, wf, wd, rho1, rho2, rho3)
  threads    0: the library's default;  seed: multi-start sampling
Returns a FitSummary. The GIL is released while it runs.)");
}

void BindValidate(pb::module_& m) {
  using VS = ValidationStats;
  pb::class_<VS> stats(m, "ValidationStats",
                       "Mean and max of |error| [%] over a group of experiments (NaN when no "
                       "experiment of the group has the channel).");
  DefReadonly(stats, "count", &VS::count, "count_vel", &VS::count_vel, "count_disp",
              &VS::count_disp);
  // The mean and max |error| of each channel.
  constexpr Field<VS, double> kErrors[] = {
      {"mean_force", &VS::mean_force, "[%]"}, {"max_force", &VS::max_force, "[%]"},
      {"mean_vel", &VS::mean_vel, "[%]"},     {"max_vel", &VS::max_vel, "[%]"},
      {"mean_disp", &VS::mean_disp, "[%]"},   {"max_disp", &VS::max_disp, "[%]"}};
  DefFields(stats, kErrors);
  pb::class_<ValidationRow>(m, "ValidationRow", "One experiment compared with the model.")
      .def_readonly("name", &ValidationRow::name)
      .def_readonly("train", &ValidationRow::train)
      .def_readonly("depth", &ValidationRow::depth, "[m]")
      .def_readonly("decel", &ValidationRow::decel, "[m/s^2]")
      .def_readonly("peak_force_meas", &ValidationRow::peak_force_meas, "[N]")
      .def_readonly("peak_force_model", &ValidationRow::peak_force_model, "[N]")
      .def_readonly("err_peak_force_pct", &ValidationRow::err_force_pct, "[%]")
      .def_readonly("has_vel", &ValidationRow::has_vel)
      .def_property_readonly(
          "vel_channel",
          [](const ValidationRow& r) { return std::string(ChannelName(r.vel_channel)); })
      .def_readonly("peak_vel_meas", &ValidationRow::peak_vel_meas, "[rad/s] (omega) or [m/s]")
      .def_readonly("peak_vel_model", &ValidationRow::peak_vel_model)
      .def_readonly("err_peak_vel_pct", &ValidationRow::err_vel_pct, "[%]")
      .def_readonly("has_disp", &ValidationRow::has_disp)
      .def_readonly("max_disp_meas", &ValidationRow::max_disp_meas, "[m]")
      .def_readonly("max_disp_model", &ValidationRow::max_disp_model, "[m]")
      .def_readonly("err_max_disp_pct", &ValidationRow::err_disp_pct, "[%]")
      .def_property_readonly(
          "rmse",
          [](const ValidationRow& r) {
            pb::dict d;
            for (int c = 0; c < kNumChannels; ++c)
              if (!std::isnan(r.rmse[c]))
                d[pb::str(std::string(ChannelName(static_cast<Channel>(c))))] = r.rmse[c];
            return d;
          },
          "RMSE per measured channel (SI)")
      .def_readonly("failure", &ValidationRow::failure, "non-empty: the simulation failed");
  pb::class_<ValidationReport>(m, "ValidationReport", "Outcome of validate().")
      .def_readonly("rows", &ValidationReport::rows)
      .def_readonly("held_out", &ValidationReport::held_out)
      .def_readonly("train", &ValidationReport::train)
      .def_readonly("all", &ValidationReport::all)
      .def_readonly("failed", &ValidationReport::failed);

  m.def(
      "validate",
      [](const Campaign& c, const pb::object& params, const pb::object& train,
         const std::string& contact) {
        std::vector<std::string> names;
        if (!train.is_none()) {
          names = NamesArg(train);
          c.Select(names, "train");
        } else if (pb::isinstance<PyFit>(params)) {
          names = params.cast<const PyFit&>().result.train;
        } else if (!params.is_none() && !pb::isinstance<pb::dict>(params)) {
          names = ReadTrainList(PathArg(params));
        }
        const ModelParams p = pb::isinstance<PyFit>(params)
                                  ? params.cast<const PyFit&>().result.params
                                  : ParamsArg(c.model, params);
        const Contact law = ContactArg(contact);
        pb::gil_scoped_release nogil;
        return Validate(c, p, names, law);
      },
      pb::arg("campaign"), pb::arg("params"), pb::kw_only(), pb::arg("train") = pb::none(),
      pb::arg("contact") = "bilateral",
      "Simulates every experiment with `params` (a FitSummary, a parameter file, a dict or "
      "None) and compares peaks and RMSE (`hrimpact validate`). `train` marks training "
      "experiments (default: the FitSummary's or the file's [meta] train).");
}

}  // namespace hrimpact::py
