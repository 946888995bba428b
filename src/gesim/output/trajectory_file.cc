#include "gesim/output/trajectory_file.h"

#include <filesystem>
#include <fstream>
#include <system_error>

#include "gesim/output/trajectory_csv.h"
#include "gesim/output/trajectory_hdf5.h"

namespace gesim::output {

bool IsHdf5File(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[kHdf5Signature.size()] = {};
  if (!in.read(head, sizeof head)) return false;
  return std::string_view(head, sizeof head) == kHdf5Signature;
}

TrajectoryTable ReadTrajectory(const std::string& path) {
  // A file named as HDF5 without its signature goes to the HDF5 reader too: its error ("not an
  // HDF5 file") says more than the CSV parser's would about a binary file.
  const std::string extension = std::filesystem::path(path).extension().string();
  const bool named_hdf5 = extension == ".h5" || extension == ".hdf5";
  return IsHdf5File(path) || named_hdf5 ? ReadTrajectoryHdf5(path) : ReadTrajectoryCsv(path);
}

std::string FindTrajectory(const std::string& results_folder) {
  namespace fs = std::filesystem;
  std::string found;
  fs::file_time_type found_time{};
  for (const char* name : {"trajectory.h5", "trajectory.csv"}) {
    const fs::path candidate = fs::path(results_folder) / name;
    std::error_code ec;
    if (!fs::is_regular_file(candidate, ec)) continue;
    const fs::file_time_type time = fs::last_write_time(candidate, ec);
    if (ec) continue;
    // Strictly newer: on a tie (a coarse clock) the HDF5 file, listed first, stays.
    if (found.empty() || time > found_time) {
      found = candidate.string();
      found_time = time;
    }
  }
  return found;
}

}  // namespace gesim::output
