// gesim._gesim: the library's application layer (gesim/run, gesim/model, gesim/mechanisms,
// gesim/synthetic, gesim/store) for Python. Users import `gesim`, whose pure-Python layer wraps
// this module.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "gesim/core/version.h"

PYBIND11_MODULE(_gesim, m) {
  m.doc() = "gesim's library layer (use the gesim package, not this module directly)";
  m.attr("__version__") = gesim::kVersion;
  gesim::python::RegisterErrors(m);
  gesim::python::RegisterModel(m);
  gesim::python::RegisterCheck(m);
  gesim::python::RegisterEdit(m);
  gesim::python::RegisterRun(m);
  gesim::python::RegisterSweep(m);
  gesim::python::RegisterScenario(m);
  gesim::python::RegisterReport(m);
  gesim::python::RegisterTrajectory(m);
}
