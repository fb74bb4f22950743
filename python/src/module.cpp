// The compiled part of the Python package `hrimpact` (imported as hrimpact._hrimpact).
#include "bind.hpp"
#include "hrimpact/core/version.hpp"

PYBIND11_MODULE(_hrimpact, m) {
  namespace py = hrimpact::py;
  m.doc() =
      "hrimpact: robot-human impact models (PMLA 1-DOF, human 2-DOF), fits to measured "
      "campaigns and ISO/TS 15066 verdicts, at C++ speed. SI units throughout unless a "
      "name says otherwise.";
  m.attr("__version__") = hrimpact::kVersion;
  py::RegisterErrors(m);
  py::RegisterSimulate(m);
  py::RegisterSweep(m);
  py::RegisterCampaign(m);
  py::RegisterSafety(m);
  py::RegisterAssess(m);
  py::RegisterRealtime(m);
  m.def("_set_default_iso_data", &py::SetDefaultIsoData,
        "Sets the ISO data file used when none is given (the package's bundled copy).");
}
