// A trajectory file of any format gesim writes (trajectory.csv, trajectory.h5), read by what it
// holds rather than by its name: every reader (gesim plot, the studio, the Python module) goes
// through here, so each reads every format.
#ifndef GESIM_OUTPUT_TRAJECTORY_FILE_H_
#define GESIM_OUTPUT_TRAJECTORY_FILE_H_

#include <string>
#include <string_view>

#include "gesim/output/trajectory_table.h"

namespace gesim::output {

// The eight bytes an HDF5 file starts with (at offset 0 for the files gesim writes).
inline constexpr std::string_view kHdf5Signature{"\x89HDF\r\n\x1a\n", 8};

// True when the file at `path` starts with the HDF5 signature; false when it does not or cannot
// be read (the reader then names the problem).
bool IsHdf5File(const std::string& path);

// ReadTrajectoryHdf5 for a file with the HDF5 signature (whatever its name) or named *.h5 or
// *.hdf5, else ReadTrajectoryCsv. Throws InputError naming the path.
TrajectoryTable ReadTrajectory(const std::string& path);

// The trajectory in a results folder: FOLDER/trajectory.h5 or FOLDER/trajectory.csv, the one
// modified last when both are there; "" when neither is (a regular file, or a link to one).
std::string FindTrajectory(const std::string& results_folder);

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_TRAJECTORY_FILE_H_
