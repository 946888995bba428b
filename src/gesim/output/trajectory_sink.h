// Where a run's trajectory rows go while the run goes. A file writer (CSV, HDF5) streams them
// into a temporary file beside its final path and renames it into place on Commit, so a run's
// memory does not depend on its number of steps and an interrupted or failed run leaves no file
// that looks like its result (docs/reliability.md). The run loop calls Append once per kept
// step; everything that allocates happens in Begin.
#ifndef GESIM_OUTPUT_TRAJECTORY_SINK_H_
#define GESIM_OUTPUT_TRAJECTORY_SINK_H_

#include <span>
#include <string>
#include <vector>

namespace gesim::output {

// What a trajectory file says about itself besides its numbers.
struct TrajectoryHeader {
  std::vector<std::string> names;  // "t", "q:B.x", "v:leg1_length", ... (the columns, in order)
  std::vector<std::string> units;  // one per name; "" where the model gives none
  std::string model_name;
  std::string model_text;  // the model file's text, so the result carries its model
};

class TrajectorySink {
 public:
  virtual ~TrajectorySink() = default;

  // Once, before the first row: opens the temporary file and sizes every buffer. Throws
  // InputError naming the path when it cannot be created.
  virtual void Begin(const TrajectoryHeader& header) = 0;

  // One row of header.names.size() numbers. Called inside the time-step loop: never allocates;
  // throws InputError naming the path when a write fails (a full disk, a file size limit).
  virtual void Append(std::span<const double> row) = 0;

  // The run finished: writes what is buffered, keeps `summary_json` where the format can (an
  // HDF5 attribute), syncs and renames the file into place. Throws InputError; on a throw the
  // temporary file is gone and nothing is at the final path.
  virtual void Commit(const std::string& summary_json) = 0;

  // The run failed or was cancelled: removes the temporary file. Never throws.
  virtual void Abandon() noexcept = 0;

  // The final path ("" for a sink that writes no file).
  virtual const std::string& path() const = 0;
};

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_TRAJECTORY_SINK_H_
