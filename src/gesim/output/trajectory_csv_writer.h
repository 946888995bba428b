// trajectory.csv written while the run goes (a TrajectorySink): rows are formatted into a buffer
// sized in Begin and written to a temporary file beside the final path whenever the buffer
// fills; Commit flushes, syncs and renames it into place, Abandon unlinks it. Memory does not
// depend on the number of rows, and no file at the final path is ever half written. The text is
// what FormatCsv writes for the same rows (one formatter, trajectory_csv.h).
#ifndef GESIM_OUTPUT_TRAJECTORY_CSV_WRITER_H_
#define GESIM_OUTPUT_TRAJECTORY_CSV_WRITER_H_

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "gesim/output/trajectory_sink.h"

namespace gesim::output {

// The buffer a writer keeps at least (more when one row would not fit): the memory a
// streamed trajectory takes, whatever the number of steps.
inline constexpr std::size_t kCsvWriterBufferBytes = std::size_t{1} << 20;

class CsvTrajectoryWriter final : public TrajectorySink {
 public:
  explicit CsvTrajectoryWriter(std::string path);
  ~CsvTrajectoryWriter() override;  // an uncommitted file is abandoned
  CsvTrajectoryWriter(const CsvTrajectoryWriter&) = delete;
  CsvTrajectoryWriter& operator=(const CsvTrajectoryWriter&) = delete;

  // Refuses a path that is not a regular file (RequireWritableFilePath), creates the temporary
  // file (mkostemp, PATH.tmp.XXXXXX beside the final target) and writes the header line.
  void Begin(const TrajectoryHeader& header) override;
  void Append(std::span<const double> row) override;
  // The summary is not kept: a CSV has no place for it (summary.json beside it has it).
  void Commit(const std::string& summary_json) override;
  void Abandon() noexcept override;
  const std::string& path() const override { return path_; }

  // The temporary file while one is open ("" before Begin and after Commit or Abandon).
  const std::string& temporary_path() const { return tmp_; }

 private:
  void Flush();  // writes the buffer; throws InputError naming path_ on a failed write
  [[noreturn]] void Fail(int error);

  std::string path_;
  std::string target_;  // path_, or the file its symbolic links end at
  std::string tmp_;
  int fd_ = -1;
  std::size_t columns_ = 0;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
  std::size_t row_room_ = 0;  // the most one row can take
  bool ignoring_sigxfsz_ = false;
};

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_TRAJECTORY_CSV_WRITER_H_
