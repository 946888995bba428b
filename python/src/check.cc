// gesim._gesim.Model.check: the full check of `gesim check` (run::CheckModelText: reader,
// structure, numerics) on the model's text, with parameter values and settings applied first.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.h"
#include "gesim/core/argument_error.h"
#include "gesim/run/model_check_sequence.h"
#include "gesim/run/settings_override.h"

namespace py = pybind11;

namespace gesim::python {

namespace {

std::string Repr(const py::handle& value) { return py::repr(value).cast<std::string>(); }

double Number(const std::string& what, const py::handle& value) {
  if (py::isinstance<py::bool_>(value) ||
      !(py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value))) {
    throw ArgumentError(what + " must be a number, not " + Repr(value));
  }
  return value.cast<double>();
}

// A Python value as the library's setting value: numbers for the numeric settings and the
// parameters (maxIterations an int), str for the others; the type errors in Python's words.
run::SettingValue Value(const std::string& key, const py::handle& value, const std::string& what) {
  if (key == "maxIterations" &&
      (!py::isinstance<py::int_>(value) || py::isinstance<py::bool_>(value))) {
    throw ArgumentError(what + " must be an integer >= 1, not " + Repr(value));
  }
  if (run::IsNumericSetting(key) || !run::IsSettingKey(key)) return Number(what, value);
  if (!py::isinstance<py::str>(value)) {
    throw ArgumentError(what + " must be a str, not " + Repr(value));
  }
  return value.cast<std::string>();
}

}  // namespace

py::list DiagnosticList(const Diagnostics& diagnostics, const std::string& file) {
  const py::object cls = py::module_::import("gesim.errors").attr("Diagnostic");
  py::list out;
  for (const Diagnostic& d : diagnostics) {
    out.append(
        cls(py::arg("file") = file, py::arg("line") = d.line,
            py::arg("severity") = d.severity == Diagnostic::Severity::kError ? "error" : "warning",
            py::arg("element") = d.element, py::arg("message") = d.message,
            py::arg("hint") = d.hint, py::arg("column") = d.column));
  }
  return out;
}

run::Overrides SplitOverrides(const py::dict& values, const std::string& argument) {
  run::Overrides out;
  for (const auto& [k, v] : values) {
    if (!py::isinstance<py::str>(k)) {
      throw ArgumentError(argument + ": keys are names (str), not " + Repr(k));
    }
    const std::string key = k.cast<std::string>();
    const run::SettingValue value = Value(key, v, argument + "[\"" + key + "\"]");
    try {
      run::AddOverride(out, key, value);  // a bad value is refused before anything is read
    } catch (const ArgumentError& e) {
      throw ArgumentError(argument + ": " + e.what(), e.reason());
    }
  }
  return out;
}

run::CheckedModel CheckWithOverrides(const PyModel& m, const run::Overrides& overrides,
                                     bool numeric_check) {
  // Copies, taken with the GIL: another thread may edit or save the model during the check.
  const std::string text = m.Text();
  const std::string file = m.file;
  run::CheckOptions options = run::OverrideCheckOptions(overrides, file);
  options.numeric_check = numeric_check;
  py::gil_scoped_release release;
  try {
    return run::CheckModelText(text, file, options);
  } catch (const ArgumentError& e) {
    if (e.reason() != "unknown-override") throw;
    throw ArgumentError("set: " + std::string(e.what()), e.reason());
  }
}

void RegisterCheck(py::module_& m) {
  py::class_<PyModel> cls = py::reinterpret_borrow<py::class_<PyModel>>(m.attr("Model"));
  cls.def(
      "check",
      [](const PyModel& self, const py::dict& set, bool numeric) {
        const run::Overrides overrides = SplitOverrides(set, "set");
        const run::CheckedModel checked = CheckWithOverrides(self, overrides, numeric);
        return DiagnosticList(checked.diagnostics, self.file);
      },
      py::arg("set") = py::dict(), py::arg("numeric") = true,
      "every diagnostic of the full check (reader, structure, numerics)");
}

}  // namespace gesim::python
