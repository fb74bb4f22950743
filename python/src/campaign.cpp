// hrimpact.Campaign / Experiment: measured campaigns, their arrays as zero-copy views.
#include "hrimpact/data/campaign.hpp"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "bind.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact::py {

namespace {

// A read-only numpy view of a vector owned by `owner` (no copy; owner kept alive).
pb::array View(const std::vector<double>& v, const pb::handle& owner) {
  pb::array_t<double> a({static_cast<pb::ssize_t>(v.size())}, {sizeof(double)}, v.data(), owner);
  pb::detail::array_proxy(a.ptr())->flags &= ~pb::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

}  // namespace

void BindExperiment(pb::module_& m) {
  pb::class_<Experiment>(m, "Experiment", "One aligned experiment (contact at t = 0).")
      .def_readonly("name", &Experiment::name)
      .def_readonly("file", &Experiment::file)
      .def_readonly("subject", &Experiment::subject)
      .def_property_readonly(
          "depth", [](const Experiment& e) { return e.robot.depth; }, "stop depth h [m]")
      .def_property_readonly(
          "decel", [](const Experiment& e) { return e.robot.decel; }, "deceleration a [m/s^2]")
      .def_property_readonly(
          "t", [](pb::object self) { return View(self.cast<const Experiment&>().t, self); },
          "aligned time [s] (read-only view, no copy); negative before the onset")
      .def_property_readonly(
          "channels",
          [](pb::object self) {
            const Experiment& e = self.cast<const Experiment&>();
            pb::dict d;
            for (int c = 0; c < kNumChannels; ++c)
              if (e.Has(static_cast<Channel>(c)))
                d[pb::str(std::string(ChannelName(static_cast<Channel>(c))))] = View(e.q[c], self);
            return d;
          },
          "measured channels present: force [N], omega [rad/s], vel [m/s], disp [m] "
          "(read-only views, no copy)")
      .def_readonly("onset", &Experiment::onset, "index of the onset sample")
      .def_readonly("dt", &Experiment::dt, "median sample spacing [s]")
      .def("__repr__", [](const Experiment& e) {
        return fmt::format("<hrimpact.Experiment {} h={:g} m a={:g} m/s^2, {} samples>", e.name,
                           e.robot.depth, e.robot.decel, e.t.size());
      });
}

void BindCampaign(pb::module_& m) {
  pb::class_<Campaign>(m, "Campaign", "A measurement campaign: campaign.toml + one CSV each.")
      .def_static(
          "load",
          [](const pb::object& dir, double filter_hz, double onset_threshold, bool zero_baseline) {
            CampaignOptions o;
            o.filter_hz = filter_hz;
            o.onset_threshold = onset_threshold;
            o.zero_baseline = zero_baseline;
            const std::string path = PathArg(dir);
            pb::gil_scoped_release nogil;
            return LoadCampaign(path, o);
          },
          pb::arg("dir"), pb::kw_only(), pb::arg("filter_hz") = 0.0,
          pb::arg("onset_threshold") = 0.0, pb::arg("zero_baseline") = true,
          "Loads DIR/campaign.toml and its CSVs, aligned on each force onset. filter_hz: "
          "zero-phase low-pass cut-off [Hz] (0: off); onset_threshold [N] (0: automatic). "
          "Raises InputError 'FILE:LINE:COL: reason' for bad files.")
      .def_readonly("dir", &Campaign::dir)
      .def_property_readonly("model",
                             [](const Campaign& c) { return std::string(ModelName(c.model)); })
      .def_readonly("synthetic", &Campaign::synthetic)
      .def_property_readonly(
          "experiments",
          [](pb::object self) {
            pb::list out;
            for (const Experiment& e : self.cast<const Campaign&>().experiments)
              out.append(pb::cast(&e, pb::return_value_policy::reference_internal, self));
            return out;
          },
          "the experiments, in the file's order")
      .def_property_readonly("names",
                             [](const Campaign& c) {
                               std::vector<std::string> n;
                               for (const auto& e : c.experiments) n.push_back(e.name);
                               return n;
                             })
      .def("__len__", [](const Campaign& c) { return c.experiments.size(); })
      .def(
          "__getitem__",
          [](const Campaign& c, const std::string& name) {
            return &c.experiments[c.Select({name}, "experiment")[0]];
          },
          pb::return_value_policy::reference_internal, "The experiment of that name.");
}

}  // namespace hrimpact::py
