// The library's exceptions as gesim.errors' Python classes (python/gesim/errors.py): the
// translator builds the Python exception from the C++ one's fields, so that a ModelError carries
// its diagnostic and an ArgumentError its reason and the quantity it is about.
#include <pybind11/pybind11.h>

#include <exception>

#include "bindings.h"
#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/run/run_memory.h"
#include "gesim/run/simple_run.h"

namespace py = pybind11;

namespace gesim::python {

namespace {

void Raise(const char* name, const py::object& exception) {
  const py::object cls = py::module_::import("gesim.errors").attr(name);
  PyErr_SetObject(cls.ptr(), exception.ptr());
}

py::object ErrorClass(const char* name) { return py::module_::import("gesim.errors").attr(name); }

}  // namespace

void RegisterErrors(py::module_& m) {
  (void)m;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ModelError& e) {
      Raise("ModelError",
            ErrorClass("ModelError")
                .attr("_from_library")(e.file(), e.line(), e.element(), std::string(e.what())));
    } catch (const ArgumentError& e) {
      Raise("ArgumentError",
            py::module_::import("gesim.errors")
                .attr("_argument_error")(std::string(e.what()), e.reason(), e.argument()));
    } catch (const InputError& e) {
      std::string text = e.what();
      const std::string advice = run::kOutFolderAdvice;
      if (text.size() >= advice.size() &&
          text.compare(text.size() - advice.size(), advice.size(), advice) == 0) {
        text = text.substr(0, text.size() - advice.size()) + "choose another with out=";
      }
      Raise("InputError", ErrorClass("InputError")(text));
    } catch (const NumericalError& e) {
      Raise("SolveError", ErrorClass("SolveError")(std::string(e.what())));
    } catch (const run::MemoryRefusalError& e) {
      Raise("GesimError",
            ErrorClass("GesimError")(std::string(e.what()) + " (allow_large=True runs it anyway)"));
    } catch (const Error& e) {
      // The simple mode's advice in this module's arguments.
      std::string text = e.what();
      const std::string advice = run::kTrajectoryAdvice;
      if (text.size() >= advice.size() &&
          text.compare(text.size() - advice.size(), advice.size(), advice) == 0) {
        text = text.substr(0, text.size() - advice.size()) +
               "write only the outputs (set={\"trajectory\": \"outputs\"}), or fewer steps "
               "(a larger t_incr)";
      }
      Raise("GesimError", ErrorClass("GesimError")(text));
    }
  });
}

}  // namespace gesim::python
