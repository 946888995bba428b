#include "gesim/output/trajectory_writer.h"

#include "gesim/core/argument_error.h"
#include "gesim/output/trajectory_csv_writer.h"
#include "gesim/output/trajectory_hdf5.h"

namespace gesim::output {

namespace {

[[noreturn]] void Unknown(const std::string& format) {
  throw ArgumentError("trajectory format '" + format + "' is not known; formats: csv, hdf5",
                      "trajectory-format");
}

}  // namespace

const std::vector<std::string>& TrajectoryFormats() {
  static const std::vector<std::string> formats = {"csv", "hdf5"};
  return formats;
}

std::string TrajectoryFileName(const std::string& format) {
  if (format == "csv") return "trajectory.csv";
  if (format == "hdf5") return "trajectory.h5";
  Unknown(format);
}

std::unique_ptr<TrajectorySink> MakeTrajectoryWriter(const std::string& format,
                                                     const std::string& path) {
  if (format == "csv") return std::make_unique<CsvTrajectoryWriter>(path);
  if (format == "hdf5") return MakeHdf5TrajectoryWriter(path);
  Unknown(format);
}

}  // namespace gesim::output
