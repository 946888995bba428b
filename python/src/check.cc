// gesim._gesim.Model.check: the full check of `gesim check` (run::CheckModelText: reader,
// structure, numerics) on the model's text, with parameter values and settings applied first.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <string>
#include <vector>

#include "bindings.h"
#include "gesim/core/argument_error.h"
#include "gesim/run/model_check_sequence.h"

namespace py = pybind11;

namespace gesim::python {

namespace {

const std::vector<std::string>& SettingKeys() {
  static const std::vector<std::string> keys = {
      "tEnd",          "tIncr",     "absoluteTolerance", "relativeTolerance", "residualTolerance",
      "maxIterations", "onFailure", "trajectory"};
  return keys;
}

bool IsSetting(const std::string& key) {
  const auto& keys = SettingKeys();
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

std::string Repr(const py::handle& value) { return py::repr(value).cast<std::string>(); }

double Number(const std::string& what, const py::handle& value) {
  if (py::isinstance<py::bool_>(value) ||
      !(py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value))) {
    throw ArgumentError(what + " must be a number, not " + Repr(value));
  }
  return value.cast<double>();
}

void Set(model::Scalar& scalar, double value) {
  scalar.value = value;
  scalar.text.clear();  // where it was written stays, so that a diagnostic still names the line
}

void ApplySetting(model::Settings& s, const std::string& key, const py::handle& value,
                  const std::string& argument) {
  const std::string what = argument + "[\"" + key + "\"]";
  if (key == "tEnd") {
    Set(s.t_end, Number(what, value));
  } else if (key == "tIncr") {
    Set(s.t_incr, Number(what, value));
  } else if (key == "absoluteTolerance") {
    Set(s.absolute_tolerance, Number(what, value));
  } else if (key == "relativeTolerance") {
    Set(s.relative_tolerance, Number(what, value));
  } else if (key == "residualTolerance") {
    Set(s.residual_tolerance, Number(what, value));
  } else if (key == "maxIterations") {
    if (!py::isinstance<py::int_>(value) || py::isinstance<py::bool_>(value) ||
        value.cast<long long>() < 1) {
      throw ArgumentError(what + " must be an integer >= 1, not " + Repr(value));
    }
    s.max_iterations = value.cast<int>();
  } else if (key == "onFailure") {
    const std::string v = py::isinstance<py::str>(value) ? value.cast<std::string>() : "";
    if (v != "stop" && v != "continue") {
      throw ArgumentError(what + " must be \"stop\" or \"continue\", not " + Repr(value));
    }
    s.stop_on_failure = v == "stop";
  } else if (key == "trajectory") {
    const std::string v = py::isinstance<py::str>(value) ? value.cast<std::string>() : "";
    if (v != "coordinates" && v != "outputs") {
      throw ArgumentError(what + " must be \"coordinates\" or \"outputs\", not " + Repr(value));
    }
    s.write_coordinates = v == "coordinates";
  }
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

Overrides SplitOverrides(const py::dict& values, const std::string& argument) {
  Overrides out;
  for (const auto& [k, v] : values) {
    if (!py::isinstance<py::str>(k)) {
      throw ArgumentError(argument + ": keys are names (str), not " + Repr(k));
    }
    const std::string key = k.cast<std::string>();
    if (IsSetting(key)) {
      model::Settings probe;
      ApplySetting(probe, key, v, argument);  // a bad value is refused before anything is read
      out.settings.emplace_back(key, py::reinterpret_borrow<py::object>(v));
    } else {
      out.parameters[key] = Number(argument + "[\"" + key + "\"]", v);
    }
  }
  return out;
}

run::CheckedModel CheckWithOverrides(const PyModel& m, const Overrides& overrides,
                                     bool numeric_check) {
  // Copies, taken with the GIL: another thread may edit or save the model during the check.
  const std::string text = m.Text();
  const std::string file = m.file;
  run::CheckOptions options;
  options.numeric_check = numeric_check;
  options.parameters = overrides.parameters;
  options.check_parameters = [&](const model::Model& read) {
    for (const auto& [key, value] : overrides.parameters) {
      bool found = false;
      for (const auto& p : read.parameters) found = found || p.name == key;
      if (found) continue;
      std::string known;
      for (const auto& p : read.parameters) known += (known.empty() ? "" : ", ") + p.name;
      std::string settings;
      for (const auto& s : SettingKeys()) settings += (settings.empty() ? "" : ", ") + s;
      throw ArgumentError("set: '" + key + "' is neither a setting (" + settings +
                          ") nor a parameter of " + file +
                          (known.empty() ? " (it has none)" : " (" + known + ")"));
    }
  };
  // Settings are Python objects: applied with the GIL, before the check releases it.
  options.adjust = [&](model::Model& read) {
    py::gil_scoped_acquire gil;
    for (const auto& [key, value] : overrides.settings) {
      ApplySetting(read.settings, key, value, "set");
    }
  };
  py::gil_scoped_release release;
  return run::CheckModelText(text, file, options);
}

void RegisterCheck(py::module_& m) {
  py::class_<PyModel> cls = py::reinterpret_borrow<py::class_<PyModel>>(m.attr("Model"));
  cls.def(
      "check",
      [](const PyModel& self, const py::dict& set, bool numeric) {
        const Overrides overrides = SplitOverrides(set, "set");
        const run::CheckedModel checked = CheckWithOverrides(self, overrides, numeric);
        return DiagnosticList(checked.diagnostics, self.file);
      },
      py::arg("set") = py::dict(), py::arg("numeric") = true,
      "every diagnostic of the full check (reader, structure, numerics)");
}

}  // namespace gesim::python
