// hrimpact.iso: ISO/TS 15066 body data and permissible speeds.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include "bind.hpp"
#include "hrimpact/safety/iso.hpp"
#include "hrimpact/util/error.hpp"

namespace hrimpact::py {

namespace {

ContactType ContactTypeArg(const std::string& s) {
  if (auto c = ParseContactType(s)) return *c;
  throw InputError(
      fmt::format("contact: unknown contact type '{}' (expected transient or quasi-static)", s));
}

std::string IsoPath(const std::optional<std::string>& p) { return p ? *p : DefaultIsoData(); }

}  // namespace

void RegisterSafety(pb::module_& m) {
  pb::module_ iso = m.def_submodule("iso", "ISO/TS 15066:2016 Annex A body model and limits.");
  pb::class_<PermissibleSpeed>(iso, "PermissibleSpeed",
                               "Permissible speed of a transient contact (`hrimpact iso speed`).")
      .def_property_readonly(
          "contact",
          [](const PermissibleSpeed& v) { return std::string(ContactTypeName(v.contact)); })
      .def_readonly("site", &PermissibleSpeed::site, "the site whose pressure was used")
      .def_readonly("robot_effective_mass", &PermissibleSpeed::robot_effective_mass, "m_R [kg]")
      .def_readonly("reduced_mass", &PermissibleSpeed::reduced_mass, "mu [kg]")
      .def_readonly("force_limit", &PermissibleSpeed::force_limit, "F_max [N]")
      .def_readonly("pressure_limit", &PermissibleSpeed::pressure_limit, "p_max [N/cm^2]")
      .def_readonly("area", &PermissibleSpeed::area, "contact area [cm^2] or None")
      .def_readonly("speed_force", &PermissibleSpeed::speed_force, "F_max / sqrt(mu k) [m/s]")
      .def_readonly("speed_pressure", &PermissibleSpeed::speed_pressure,
                    "p_max A / sqrt(mu k) [m/s] or None")
      .def_readonly("speed", &PermissibleSpeed::speed, "the permissible speed [m/s]")
      .def_readonly("governing", &PermissibleSpeed::governing, "'force' or 'pressure'")
      .def_readonly("energy_force", &PermissibleSpeed::energy_force, "[J]")
      .def_readonly("energy_pressure", &PermissibleSpeed::energy_pressure, "[J] or None")
      .def_readonly("energy", &PermissibleSpeed::energy, "energy limit of the governing case [J]")
      .def("__repr__", [](const PermissibleSpeed& v) {
        return fmt::format("<hrimpact.iso.PermissibleSpeed {:.4f} m/s ({} governs)>", v.speed,
                           v.governing);
      });

  iso.def(
      "speed",
      [](const std::string& region, double robot_mass, double payload, std::optional<double> area,
         const std::string& site, const std::string& contact, std::optional<std::string> iso_data) {
        const ContactType c = ContactTypeArg(contact);
        const IsoData data = LoadIsoData(IsoPath(iso_data));
        return IsoSpeed(data.Region(region), site, c, robot_mass, payload, area);
      },
      pb::arg("region"), pb::kw_only(), pb::arg("robot_mass"), pb::arg("payload") = 0.0,
      pb::arg("area") = pb::none(), pb::arg("site") = "", pb::arg("contact") = "transient",
      pb::arg("iso_data") = pb::none(),
      "Permissible speed [m/s] for a robot of moving mass robot_mass [kg] with payload [kg] "
      "hitting `region` (e.g. 'lower-arm') at `site` (default: lowest pressure) with "
      "contact area [cm^2] (`hrimpact iso speed`).");
  iso.def(
      "regions",
      [](std::optional<std::string> iso_data) {
        std::vector<std::string> ids;
        for (const BodyRegion& r : LoadIsoData(IsoPath(iso_data)).regions) ids.push_back(r.id);
        return ids;
      },
      pb::arg("iso_data") = pb::none(), "The ids of the body regions in the data file.");
}

}  // namespace hrimpact::py
