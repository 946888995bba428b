// gesim._gesim.read_trajectory: a trajectory file of either format gesim writes (trajectory.csv
// or trajectory.h5, gesim/output/trajectory_file.h), or a results folder's, as column names
// and a NumPy array of rows x columns.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "bindings.h"
#include "gesim/core/error.h"
#include "gesim/output/trajectory_file.h"
#include "gesim/output/trajectory_hdf5.h"

namespace py = pybind11;

namespace gesim::python {

namespace {

struct ReadOutcome {
  std::string path;  // the file read (a folder's trajectory)
  bool hdf5 = false;
  output::TrajectoryTable table;
  output::Hdf5TrajectoryAttributes attributes;  // HDF5 only
};

ReadOutcome Read(const std::string& path) {
  ReadOutcome r;
  std::error_code ec;
  r.path = path;
  if (std::filesystem::is_directory(path, ec)) {
    r.path = output::FindTrajectory(path);
    if (r.path.empty()) {
      throw InputError(path +
                       ": no trajectory.csv or trajectory.h5 in this folder; run the "
                       "model with out= this folder first");
    }
  }
  r.hdf5 = output::IsHdf5File(r.path);
  r.table = output::ReadTrajectory(r.path);
  if (r.hdf5) r.attributes = output::ReadTrajectoryHdf5Attributes(r.path);
  return r;
}

// The columns as one C-ordered rows x columns array, owned by a capsule.
py::array_t<double> ToArray(const output::TrajectoryTable& table) {
  const std::size_t rows = table.rows();
  const std::size_t cols = table.names.size();
  auto owned = std::make_unique<std::vector<double>>(rows * cols);
  for (std::size_t c = 0; c < cols; ++c) {
    for (std::size_t r = 0; r < rows; ++r) (*owned)[r * cols + c] = table.columns[c][r];
  }
  double* data = owned->data();
  py::capsule free(owned.get(), [](void* p) { delete static_cast<std::vector<double>*>(p); });
  owned.release();
  const auto n = static_cast<py::ssize_t>(cols);
  return py::array_t<double>(
      {static_cast<py::ssize_t>(rows), n},
      {n * static_cast<py::ssize_t>(sizeof(double)), static_cast<py::ssize_t>(sizeof(double))},
      data, free);
}

}  // namespace

void RegisterTrajectory(py::module_& m) {
  m.def(
      "read_trajectory",
      [](const std::string& path) {
        ReadOutcome r;
        {
          py::gil_scoped_release release;
          r = Read(path);
        }
        py::dict out;
        out["path"] = r.path;
        out["format"] = r.hdf5 ? "hdf5" : "csv";
        out["columns"] = r.table.names;
        out["data"] = ToArray(r.table);
        out["units"] = r.attributes.header.units;
        out["model_name"] = r.attributes.header.model_name;
        out["model"] = r.attributes.header.model_text;
        out["summary_json"] = r.attributes.summary_json;
        return out;
      },
      py::arg("path"),
      "a trajectory file (CSV or HDF5) or a results folder's: columns, rows x columns data, and "
      "what an HDF5 file says about itself");
}

}  // namespace gesim::python
