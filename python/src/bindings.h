// The pieces of the extension module gesim._gesim, one concept per file; module.cc calls each
// Register function once. The pure-Python layer (python/gesim/__init__.py) turns keyword
// arguments into these calls and the outcomes into Python objects and exceptions.
#ifndef GESIM_PYTHON_BINDINGS_H_
#define GESIM_PYTHON_BINDINGS_H_

#include <pybind11/pybind11.h>

#include <string>
#include <utility>
#include <vector>

#include "gesim/core/diagnostic.h"
#include "gesim/model/model.h"
#include "gesim/run/model_check_sequence.h"
#include "gesim/run/settings_override.h"

namespace gesim::python {

// A model as Python holds it: the library's Model, the file it names in diagnostics and, while
// it is unedited, the text it was read from (so that diagnostics keep that text's lines).
struct PyModel {
  model::Model model;
  std::string file = "<model>";
  std::string text;  // "" once edited: the model writer's text is checked instead
  // The text the check and the run read: the original, else the model writer's.
  std::string Text() const;
};

// The diagnostics as gesim.errors.Diagnostic objects, naming `file`.
pybind11::list DiagnosticList(const Diagnostics& diagnostics, const std::string& file);

// What a check or a run changes over the model's text: parameter values (`set={"L1": 0.3}`) and
// settings by their file-format names (tEnd, tIncr, absoluteTolerance, relativeTolerance,
// residualTolerance, maxIterations, onFailure, trajectory). Throws ArgumentError naming the
// Python argument `argument` for a name that is neither, or a value of the wrong type.
run::Overrides SplitOverrides(const pybind11::dict& values, const std::string& argument);
// The model read from `m`'s text with `overrides`, checked as `gesim check` does.
run::CheckedModel CheckWithOverrides(const PyModel& m, const run::Overrides& overrides,
                                     bool numeric_check);

void RegisterErrors(pybind11::module_& m);      // errors.cc
void RegisterModel(pybind11::module_& m);       // model.cc
void RegisterCheck(pybind11::module_& m);       // check.cc
void RegisterEdit(pybind11::module_& m);        // edit.cc
void RegisterRun(pybind11::module_& m);         // run.cc
void RegisterSweep(pybind11::module_& m);       // sweep.cc (design studies)
void RegisterScenario(pybind11::module_& m);    // scenario.cc (generators, scenarios)
void RegisterReport(pybind11::module_& m);      // report.cc
void RegisterTrajectory(pybind11::module_& m);  // trajectory.cc (trajectory files)

}  // namespace gesim::python

#endif  // GESIM_PYTHON_BINDINGS_H_
