// gesim._gesim.Model's editing: an element given as the YAML flow map of its item in the file
// (the Python layer writes the keyword arguments as JSON, which is YAML), read with the file
// format's rules and messages (model::ReadElementText), then added, removed or renamed with the
// editing actions' rules (model/edit.h), which both applications share.
#include "gesim/model/edit.h"

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <utility>

#include "bindings.h"
#include "gesim/core/argument_error.h"
#include "gesim/model/model_reader.h"

namespace py = pybind11;

namespace gesim::python {

namespace {

// Refusals of the reader: the first error, with its element and hint, as the file says it.
[[noreturn]] void RaiseDiagnostics(const Diagnostics& diagnostics, const std::string& what) {
  const py::list list = DiagnosticList(diagnostics, what);
  const py::object cls = py::module_::import("gesim.errors").attr("ModelError");
  const py::object error = cls.attr("_from_diagnostics")(list);
  PyErr_SetObject(cls.ptr(), error.ptr());
  throw py::error_already_set();
}

void Apply(PyModel& self, const model::EditResult& result, const std::string& argument) {
  if (!result.ok()) throw ArgumentError(argument + ": " + result.error);
  self.model = result.model;
  self.text.clear();  // the writer's text is the model now
}

model::ElementKind Kind(const std::string& text) {
  model::ElementKind kind;
  if (!model::ElementKindFromString(text, &kind)) {
    throw ArgumentError("kind: '" + text +
                        "' is not an element kind; give parameter, point, vector, constraint, "
                        "driver, group, connection or output");
  }
  return kind;
}

// Adds the item `text` of `section` (in `group` when it owns unknowns or equations).
std::string AddElement(PyModel& self, const std::string& section, const std::string& text,
                       const std::string& group) {
  const model::ReadResult read = model::ReadElementText(self.model, section, text);
  if (!read.ok()) RaiseDiagnostics(read.diagnostics, section);
  const model::Model& e = read.model;
  model::EditResult r;
  if (section == "parameters") {
    r = model::edit::AddParameter(self.model, e.parameters.at(0));
  } else if (section == "points") {
    r = model::edit::AddPoint(self.model, e.points.at(0), group);
  } else if (section == "vectors") {
    r = model::edit::AddVector(self.model, e.vectors.at(0), group);
  } else if (section == "constraints") {
    r = model::edit::AddConstraint(self.model, e.constraints.at(0), group);
  } else if (section == "drivers") {
    r = model::edit::AddDriver(self.model, e.drivers.at(0), group);
  } else if (section == "groups") {
    r = model::edit::AddGroup(self.model, e.groups.at(0));
  } else if (section == "connections") {
    r = model::edit::AddConnection(self.model, e.connections.at(0).from, e.connections.at(0).to);
  } else if (section == "outputs") {
    r = model::edit::AddOutput(self.model, e.outputs.at(0));
  } else {
    throw ArgumentError("no section '" + section + "'");
  }
  Apply(self, r, "name");
  return r.summary;
}

// A parameter's new value (a number or an expression of the other parameters), read as the
// file's item {name: NAME, value: VALUE} would be.
void SetParameter(PyModel& self, const std::string& name, const std::string& value_yaml) {
  model::Parameter* target = nullptr;
  for (auto& p : self.model.parameters) target = p.name == name ? &p : target;
  if (target == nullptr) {
    std::string known;
    for (const auto& p : self.model.parameters) known += (known.empty() ? "" : ", ") + p.name;
    throw ArgumentError("name: the model has no parameter '" + name + "'" +
                        (known.empty() ? " (it has none)" : " (" + known + ")"));
  }
  model::Model context = self.model;
  std::erase_if(context.parameters, [&](const model::Parameter& p) { return p.name == name; });
  const model::ReadResult read = model::ReadElementText(
      context, "parameters", "{name: " + name + ", value: " + value_yaml + "}");
  if (!read.ok()) RaiseDiagnostics(read.diagnostics, "parameters");
  target->value = read.model.parameters.at(0).value;
  self.text.clear();
}

}  // namespace

void RegisterEdit(py::module_& m) {
  py::class_<PyModel> cls = py::reinterpret_borrow<py::class_<PyModel>>(m.attr("Model"));
  cls.def("add_element", &AddElement, py::arg("section"), py::arg("text"), py::arg("group") = "",
          "adds the item `text` (YAML flow map) of `section`; returns the edit's summary")
      .def("set_parameter", &SetParameter, py::arg("name"), py::arg("value"))
      .def(
          "remove",
          [](PyModel& self, const std::string& kind, const std::string& name) {
            const model::EditResult r = model::edit::RemoveElement(self.model, {Kind(kind), name});
            Apply(self, r, "name");
            return r.summary;
          },
          py::arg("kind"), py::arg("name"))
      .def(
          "rename",
          [](PyModel& self, const std::string& kind, const std::string& name,
             const std::string& new_name) {
            const model::EditResult r =
                model::edit::RenameElement(self.model, {Kind(kind), name}, new_name);
            Apply(self, r, "new_name");
            return r.summary;
          },
          py::arg("kind"), py::arg("name"), py::arg("new_name"))
      .def("users_of", [](const PyModel& self, const std::string& kind, const std::string& name) {
        return model::edit::UsersOf(self.model, {Kind(kind), name});
      });
}

}  // namespace gesim::python
