// trajectory_to_hdf5 CSV H5 [MODEL_FILE] [SUMMARY_FILE]: writes the rows of a trajectory.csv
// into a trajectory.h5 with output::Hdf5TrajectoryWriter, the model's text and the summary as
// its attributes. For python/tests/test_trajectory_files.py: a file gesim wrote, for h5py to
// open, whatever run settings the run module offers.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "gesim/core/atomic_file.h"
#include "gesim/output/trajectory_csv.h"
#include "gesim/output/trajectory_hdf5.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: trajectory_to_hdf5 CSV H5 [MODEL_FILE] [SUMMARY_FILE]\n");
    return 2;
  }
  try {
    const gesim::output::TrajectoryTable table = gesim::output::ReadTrajectoryCsv(argv[1]);
    gesim::output::TrajectoryHeader header;
    header.names = table.names;
    for (const auto& name : table.names) header.units.push_back(name == "t" ? "s" : "");
    if (argc > 3) header.model_text = gesim::ReadFile(argv[3]);
    header.model_name = "converted";
    const std::string summary = argc > 4 ? gesim::ReadFile(argv[4]) : "{}";
    gesim::output::Hdf5TrajectoryWriter writer(argv[2], 1);
    writer.Begin(header);
    std::vector<double> row(table.names.size());
    for (std::size_t r = 0; r < table.rows(); ++r) {
      for (std::size_t c = 0; c < row.size(); ++c) row[c] = table.columns[c][r];
      writer.Append(row);
    }
    writer.Commit(summary);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trajectory_to_hdf5: %s\n", e.what());
    return 1;
  }
  return 0;
}
