// gesim._gesim.report: the source paper's Tables 2, 3 and 5 from a results database, as
// `gesim report` makes them (gesim/tuning/report.h), as plain cells.
#include "gesim/tuning/report.h"

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.h"
#include "gesim/core/argument_error.h"
#include "gesim/store/database.h"
#include "gesim/tuning/machine_fingerprint.h"
#include "gesim/tuning/table.h"

namespace py = pybind11;

namespace gesim::python {

void RegisterReport(py::module_& m) {
  m.def(
      "report",
      [](const std::string& path, int table, const std::string& model, bool all_machines) {
        if (table != 2 && table != 3 && table != 5) {
          throw ArgumentError("table must be 2, 3 or 5, not " + std::to_string(table));
        }
        tuning::Table t;
        {
          py::gil_scoped_release release;
          // A report writes nothing: a read-only database reads too.
          const store::Database db =
              store::Database::OpenForReading(path, tuning::ThisMachineFingerprint());
          store::RunFilter filter;
          filter.this_machine_only = !all_machines;
          const std::vector<store::RunRecord> runs = tuning::RunsOfModel(db.Runs(filter), model);
          if (table == 2) t = tuning::BestBackendTable(db.TrainingSamples(all_machines));
          if (table == 3) t = tuning::LowestTimeTable(runs);
          if (table == 5) t = tuning::AutotunedTable(runs);
        }
        py::dict out;
        out["name"] = t.name;
        out["title"] = t.title;
        out["columns"] = t.columns;
        out["rows"] = t.rows;
        out["notes"] = t.notes;
        return out;
      },
      py::arg("db"), py::arg("table"), py::arg("model") = "", py::arg("all_machines") = false,
      "a report table as columns and rows of text cells");
}

}  // namespace gesim::python
