// gesim._gesim's model generators: the built-in mechanisms (gesim/mechanisms' registry, with the
// option names `gesim new` documents) and the source paper's synthetic scenario
// (synthetic::MakeScenarioModel), each as a Model ready to check, edit, save or run.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "bindings.h"
#include "gesim/core/argument_error.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/model/model_writer.h"
#include "gesim/synthetic/synthetic_system.h"

namespace py = pybind11;

namespace gesim::python {

namespace {

PyModel FromGenerated(model::Model m) {
  PyModel out;
  out.file = "<" + (m.name.empty() ? std::string("model") : m.name) + ">";
  out.model = std::move(m);
  return out;
}

std::string Repr(const py::handle& v) { return py::repr(v).cast<std::string>(); }

int Integer(const std::string& key, const py::handle& v, long long low, long long high) {
  if (!py::isinstance<py::int_>(v) || py::isinstance<py::bool_>(v)) {
    throw ArgumentError(key + " must be an integer, not " + Repr(v));
  }
  const long long value = v.cast<long long>();
  if (value < low || value > high) {
    throw ArgumentError(key + " must be in " + std::to_string(low) + ".." + std::to_string(high) +
                        ", not " + std::to_string(value));
  }
  return static_cast<int>(value);
}

double Number(const std::string& key, const py::handle& v) {
  if (py::isinstance<py::bool_>(v) ||
      !(py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v))) {
    throw ArgumentError(key + " must be a number, not " + Repr(v));
  }
  return v.cast<double>();
}

std::string Text(const std::string& key, const py::handle& v) {
  if (!py::isinstance<py::str>(v)) throw ArgumentError(key + " must be a str, not " + Repr(v));
  return v.cast<std::string>();
}

const char* const kScenarioKeys =
    "numSG, dimT, dimSG, sparsity, nIntIter, pattern, routines, tEnd, tIncr, seed, name";

// The scenario of gesim.scenario(**options): the defaults of synthetic::ScenarioParameters, the
// ranges of `gesim new scenario`, errors naming the keyword argument.
PyModel MakeScenario(const py::dict& options) {
  synthetic::ScenarioParameters p;
  model::Scenario& s = p.scenario;
  for (const auto& [k, v] : options) {
    const std::string key = k.cast<std::string>();
    if (key == "numSG") {
      s.num_sg = Integer(key, v, 0, 100000);
    } else if (key == "dimT") {
      s.dim_t = Integer(key, v, 1, 20000);
    } else if (key == "dimSG") {
      s.dim_sg = Integer(key, v, 1, 20000);
    } else if (key == "sparsity") {
      s.sparsity = Integer(key, v, 0, 99);
    } else if (key == "nIntIter") {
      s.n_int_iter = Integer(key, v, 1, 1000000);
    } else if (key == "pattern") {
      const std::string text = Text(key, v);
      if (!synthetic::ParsePattern(text, &s.pattern)) {
        throw ArgumentError("pattern: '" + text +
                            "' is not a pattern; give random, banded or block");
      }
    } else if (key == "routines") {
      std::vector<std::string> routines;
      if (py::isinstance<py::str>(v)) {
        const std::string text = v.cast<std::string>();
        std::size_t start = 0;
        while (start <= text.size()) {
          const std::size_t comma = std::min(text.find(',', start), text.size());
          routines.push_back(text.substr(start, comma - start));
          start = comma + 1;
        }
      } else {
        for (const auto& r : v) routines.push_back(Text("routines", r));
      }
      for (const auto& r : routines) {
        if (r != "solve" && r != "multiply" && r != "add") {
          throw ArgumentError(
              "routines: '" + r +
              "' is not a routine; give a list of \"solve\", \"multiply\", \"add\"");
        }
      }
      s.routines = routines;
    } else if (key == "tEnd" || key == "t_end") {
      p.t_end = Number(key, v);
    } else if (key == "tIncr" || key == "t_incr") {
      p.t_incr = Number(key, v);
    } else if (key == "seed") {
      s.seed = static_cast<unsigned>(Integer(key, v, 0, 2147483647));
    } else if (key == "name") {
      p.name = Text(key, v);
      if (p.name.empty()) throw ArgumentError("name: give a name");
    } else {
      throw ArgumentError("scenario() got an unknown argument '" + key + "'; the arguments are " +
                          kScenarioKeys);
    }
  }
  if (!(p.t_end > 0.0)) throw ArgumentError("tEnd must be positive");
  if (!(p.t_incr > 0.0) || p.t_incr > p.t_end) {
    throw ArgumentError("tIncr must be positive and at most tEnd");
  }
  return FromGenerated(synthetic::MakeScenarioModel(p));
}

}  // namespace

void RegisterScenario(py::module_& m) {
  m.def(
      "mechanisms",
      [] {
        // (name, description, [(option, default, description)]) in the registry's order.
        std::vector<std::tuple<std::string, std::string,
                               std::vector<std::tuple<std::string, std::string, std::string>>>>
            out;
        for (const auto& info : mechanisms::BuiltInMechanisms()) {
          std::vector<std::tuple<std::string, std::string, std::string>> options;
          for (const auto& p : info.parameters) {
            options.emplace_back(p.name, p.default_value, p.description);
          }
          out.emplace_back(info.name, info.description, options);
        }
        return out;
      },
      "the built-in mechanisms and their options");
  m.def(
      "make_mechanism",
      [](const std::string& name, const std::map<std::string, std::string>& options) {
        model::Model made;
        {
          py::gil_scoped_release release;
          made = mechanisms::MakeMechanism(name, options);
        }
        return FromGenerated(std::move(made));
      },
      py::arg("name"), py::arg("options"), "a built-in mechanism; options as `gesim new` texts");
  m.def("make_scenario", &MakeScenario, py::arg("options"), "the synthetic scenario");
}

}  // namespace gesim::python
