// trajectory.h5: a run's trajectory as one HDF5 file (docs/trajectory-files.md). One 2-D float64
// dataset /trajectory (rows x columns, row k the k-th kept step), chunked along the rows and
// extensible, optionally shuffled and deflate-compressed, with the attributes that make it
// self-describing: columns and units (string arrays), model_name, model (the model file's text),
// summary (summary.json's text) and format_version. h5py, pandas (through h5py), HDFView and
// ParaView-style tools read it; the numbers are the doubles the run computed, bit for bit.
//
// Threads: Debian's libhdf5 is built without its thread-safety option, so no two threads may be
// inside the library at once. Every HDF5 call gesim makes (these writers and readers) takes one
// process-wide mutex; a writer takes it in Begin, Commit and Abandon and, in the step loop, once
// per chunk of rows it hands to HDF5 (never per row). Code outside gesim that calls HDF5 in the
// same process while a writer runs must not. gesim also turns off HDF5's exit-time cleanup
// (H5dont_atexit, before HDF5 first initialises): HDF5 1.10 crashes in it on a file it could not
// close after a write error, and gesim closes every file it opens before it returns.
#ifndef GESIM_OUTPUT_TRAJECTORY_HDF5_H_
#define GESIM_OUTPUT_TRAJECTORY_HDF5_H_

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "gesim/output/trajectory_sink.h"
#include "gesim/output/trajectory_table.h"

namespace gesim::output {

// The layout version written in the format_version attribute; a reader refuses a newer one.
inline constexpr int kTrajectoryHdf5FormatVersion = 1;

class Hdf5TrajectoryWriter final : public TrajectorySink {
 public:
  // At most this many rows per chunk (fewer when a row is wide: a chunk stays near 1 MiB, as
  // HDF5 advises, since a reader of a few rows reads, and decompresses, whole chunks).
  static constexpr int kMaxChunkRows = 1024;

  // `compression_level` 0 writes the rows as they are; 1..9 is deflate's level (with HDF5's
  // byte shuffle before it, which makes doubles compress far better). Throws ArgumentError for
  // another level. Nothing is created before Begin.
  explicit Hdf5TrajectoryWriter(std::string path, int compression_level = 0);
  ~Hdf5TrajectoryWriter() override;  // Abandons a file that was begun but not committed
  Hdf5TrajectoryWriter(const Hdf5TrajectoryWriter&) = delete;
  Hdf5TrajectoryWriter& operator=(const Hdf5TrajectoryWriter&) = delete;

  void Begin(const TrajectoryHeader& header) override;
  void Append(std::span<const double> row) override;
  void Commit(const std::string& summary_json) override;
  void Abandon() noexcept override;
  const std::string& path() const override { return path_; }

  std::int64_t rows() const { return written_ + buffered_; }  // appended so far
  int chunk_rows() const { return chunk_rows_; }              // set by Begin

 private:
  void WriteBuffered();  // hands the buffered rows to HDF5 (takes the mutex)
  void CloseHandles() noexcept;

  std::string path_;       // as given (named in errors)
  std::string target_;     // path_ with its symbolic links resolved: what Commit replaces
  std::string temporary_;  // beside target_, renamed onto it by Commit
  int compression_level_;
  std::int64_t file_ = -1;  // hid_t of the file and the dataset; -1 when not open
  std::int64_t dataset_ = -1;
  std::int64_t chunk_space_ = -1;  // the memory dataspace of a full chunk
  std::size_t columns_ = 0;
  int chunk_rows_ = 0;
  std::vector<double> buffer_;  // chunk_rows_ x columns_, row after row
  int buffered_ = 0;
  std::int64_t written_ = 0;
  bool begun_ = false;
};

// The writer as a TrajectorySink, for output::MakeTrajectoryWriter.
std::unique_ptr<TrajectorySink> MakeHdf5TrajectoryWriter(const std::string& path,
                                                         int compression_level = 0);

// Reads the /trajectory dataset and its column names. Throws InputError naming the path for a
// file that is missing, not HDF5, truncated or damaged, has no /trajectory of 2-D float64 with a
// `columns` attribute of one name per column ('t' first, distinct, non-empty), or was written
// by a newer format_version.
TrajectoryTable ReadTrajectoryHdf5(const std::string& path);

// Everything a trajectory.h5 says about itself besides its numbers.
struct Hdf5TrajectoryAttributes {
  TrajectoryHeader header;   // names, units, model_name, model_text
  std::string summary_json;  // "" when the file has none
  int format_version = 0;
  std::int64_t rows = 0;
};

// Reads the attributes (not the numbers); throws InputError as ReadTrajectoryHdf5 does.
Hdf5TrajectoryAttributes ReadTrajectoryHdf5Attributes(const std::string& path);

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_TRAJECTORY_HDF5_H_
