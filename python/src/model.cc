// gesim._gesim.Model: reading (a file or text, format v1), writing (YAML, atomically) and the
// model's names, over gesim/model's reader and writer. Reading never throws for a model's
// problems: the diagnostics come back and the Python layer raises ModelError.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "gesim/model/edit.h"
#include "gesim/model/model_reader.h"
#include "gesim/model/model_writer.h"

namespace py = pybind11;

namespace gesim::python {

std::string PyModel::Text() const { return text.empty() ? model::WriteModelText(model) : text; }

namespace {

// (model or None, diagnostics): None when the text has errors.
py::tuple Read(const std::string& text, const std::string& file) {
  model::ReadResult read;
  {
    py::gil_scoped_release release;
    read = model::ReadModelText(text, file);
  }
  py::list diagnostics = DiagnosticList(read.diagnostics, file);
  if (!read.ok()) return py::make_tuple(py::none(), diagnostics);
  PyModel m;
  m.model = std::move(read.model);
  m.file = file;
  m.text = text;
  return py::make_tuple(py::cast(std::move(m)), diagnostics);
}

// The names of one element section, in the file's order.
std::vector<std::string> Names(const model::Model& m, const std::string& kind_text) {
  model::ElementKind kind;
  if (!model::ElementKindFromString(kind_text, &kind)) {
    throw py::value_error("no element kind '" + kind_text + "'");
  }
  std::vector<std::string> out;
  auto add = [&](const auto& list) {
    for (const auto& e : list) out.push_back(e.name);
  };
  switch (kind) {
    case model::ElementKind::kParameter:
      add(m.parameters);
      break;
    case model::ElementKind::kPoint:
      add(m.points);
      break;
    case model::ElementKind::kVector:
      add(m.vectors);
      break;
    case model::ElementKind::kConstraint:
      add(m.constraints);
      break;
    case model::ElementKind::kDriver:
      add(m.drivers);
      break;
    case model::ElementKind::kGroup:
      add(m.groups);
      break;
    case model::ElementKind::kOutput:
      add(m.outputs);
      break;
    case model::ElementKind::kConnection:
      for (const auto& c : m.connections) out.push_back(model::ConnectionName(c.from, c.to));
      break;
  }
  return out;
}

}  // namespace

void RegisterModel(py::module_& m) {
  py::class_<PyModel>(m, "Model", "A gesim model (use gesim.load, gesim.loads or gesim.new)")
      .def(py::init<>())
      .def_static("read_text", &Read, py::arg("text"), py::arg("file") = "<text>",
                  "(Model or None, diagnostics) of YAML text; None when it has errors")
      .def_static(
          "read_file",
          [](const std::string& path) {
            std::string text;
            {
              py::gil_scoped_release release;
              text = model::ReadModelFileText(path);  // InputError naming the path
            }
            return Read(text, path);
          },
          py::arg("path"), "(Model or None, diagnostics) of a model file")
      .def("to_yaml", [](const PyModel& self) { return model::WriteModelText(self.model); })
      .def(
          "save",
          [](PyModel& self, const std::string& path) {
            const model::Model copy = self.model;  // another thread may edit it meanwhile
            {
              py::gil_scoped_release release;
              model::SaveModel(copy, path);
            }
            self.file = path;
            self.text.clear();
          },
          py::arg("path"))
      .def("copy", [](const PyModel& self) { return self; })
      .def("same_as",
           [](const PyModel& a, const PyModel& b) { return model::SameModel(a.model, b.model); })
      .def_readwrite("file", &PyModel::file)
      .def_property_readonly("name", [](const PyModel& self) { return self.model.name; })
      .def_property_readonly("description",
                             [](const PyModel& self) { return self.model.description; })
      .def_property_readonly("dimension", [](const PyModel& self) { return self.model.dimension; })
      .def_property_readonly("synthetic",
                             [](const PyModel& self) { return self.model.scenario.has_value(); })
      .def_property_readonly("output_names",
                             [](const PyModel& self) { return Names(self.model, "output"); })
      .def("names",
           [](const PyModel& self, const std::string& kind) { return Names(self.model, kind); })
      .def_property_readonly("parameters", [](const PyModel& self) {
        py::dict out;
        for (const auto& p : self.model.parameters) out[py::str(p.name)] = p.value.value;
        return out;
      });
}

}  // namespace gesim::python
