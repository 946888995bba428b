// The one place a run's trajectory format becomes a file and its writer: the model's
// `trajectoryFormat` setting (csv | hdf5) and `gesim run --trajectory-format` name a format,
// and every front end gets the file name and the TrajectorySink from here.
#ifndef GESIM_OUTPUT_TRAJECTORY_WRITER_H_
#define GESIM_OUTPUT_TRAJECTORY_WRITER_H_

#include <memory>
#include <string>
#include <vector>

#include "gesim/output/trajectory_sink.h"

namespace gesim::output {

// The formats by name ("csv", "hdf5"), the default first.
const std::vector<std::string>& TrajectoryFormats();

// "trajectory.csv" for csv, "trajectory.h5" for hdf5. Throws ArgumentError (reason
// "trajectory-format") for another name.
std::string TrajectoryFileName(const std::string& format);

// The writer of `format` for the file at `path` (nothing is created before its Begin). Throws
// ArgumentError (reason "trajectory-format") for a format this gesim cannot write.
std::unique_ptr<TrajectorySink> MakeTrajectoryWriter(const std::string& format,
                                                     const std::string& path);

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_TRAJECTORY_WRITER_H_
