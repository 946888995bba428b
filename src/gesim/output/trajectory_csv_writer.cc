#include "gesim/output/trajectory_csv_writer.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <utility>

#include "gesim/core/atomic_file.h"
#include "gesim/core/error.h"
#include "gesim/output/trajectory_csv.h"

namespace gesim::output {

namespace {

// Past RLIMIT_FSIZE a write raises SIGXFSZ, whose default action ends the process with a core
// dump; ignored, the write fails with EFBIG instead and the writer reports it. Process-wide, so
// counted: the first writer open ignores it, the last one closed restores what was there.
std::mutex sigxfsz_mutex;
int sigxfsz_users = 0;
struct sigaction sigxfsz_before {};

void IgnoreSigxfsz() {
  const std::lock_guard<std::mutex> lock(sigxfsz_mutex);
  if (sigxfsz_users++ > 0) return;
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  ::sigaction(SIGXFSZ, &ignore, &sigxfsz_before);
}

void RestoreSigxfsz() {
  const std::lock_guard<std::mutex> lock(sigxfsz_mutex);
  if (--sigxfsz_users > 0) return;
  ::sigaction(SIGXFSZ, &sigxfsz_before, nullptr);
}

}  // namespace

CsvTrajectoryWriter::CsvTrajectoryWriter(std::string path) : path_(std::move(path)) {}

CsvTrajectoryWriter::~CsvTrajectoryWriter() { Abandon(); }

void CsvTrajectoryWriter::Begin(const TrajectoryHeader& header) {
  Abandon();  // a second Begin starts over
  RequireWritableFilePath(path_);
  target_ = ResolveOutputPath(path_);
  columns_ = header.names.size();
  // A row: every number, its separator or line break.
  row_room_ = std::max<std::size_t>(1, columns_) * (kMaxCsvNumberChars + 1);
  const std::string head = CsvHeaderLine(header.names);
  buffer_.assign(std::max({kCsvWriterBufferBytes, 2 * row_room_, head.size()}), '\0');

  std::string tmp = target_ + ".tmp.XXXXXX";
  const int fd = ::mkostemp(tmp.data(), O_CLOEXEC);
  if (fd < 0) {
    throw InputError(path_ + ": cannot write: " + std::strerror(errno) +
                     "; check that the folder exists and is writable");
  }
  fd_ = fd;
  tmp_ = std::move(tmp);
  IgnoreSigxfsz();
  ignoring_sigxfsz_ = true;
  // mkstemp makes the file 0600; the result gets what a file written at the path would.
  if (::fchmod(fd_, static_cast<mode_t>(ResultFileMode(target_))) != 0) Fail(errno);
  std::memcpy(buffer_.data(), head.data(), head.size());
  used_ = head.size();
}

void CsvTrajectoryWriter::Append(std::span<const double> row) {
  if (fd_ < 0) throw Error(path_ + ": CsvTrajectoryWriter::Append before Begin");
  if (row.size() != columns_) {
    throw Error(path_ + ": a row of " + std::to_string(row.size()) + " numbers, expected " +
                std::to_string(columns_));
  }
  if (buffer_.size() - used_ < row_room_) Flush();
  char* out = buffer_.data() + used_;
  for (std::size_t c = 0; c < columns_; ++c) {
    if (c > 0) *out++ = ',';
    out = AppendCsvNumber(out, row[c]);
  }
  *out++ = '\n';
  used_ = static_cast<std::size_t>(out - buffer_.data());
}

void CsvTrajectoryWriter::Flush() {
  std::size_t done = 0;
  while (done < used_) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, used_ - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) Fail(n < 0 ? errno : ENOSPC);
    done += static_cast<std::size_t>(n);
  }
  used_ = 0;
}

void CsvTrajectoryWriter::Commit(const std::string& /*summary_json*/) {
  if (fd_ < 0) throw Error(path_ + ": CsvTrajectoryWriter::Commit before Begin");
  Flush();
  // On the disk before it gets the name: a crash then leaves the old file or the new, whole.
  if (::fsync(fd_) != 0) Fail(errno);
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) Fail(errno);
  if (std::rename(tmp_.c_str(), target_.c_str()) != 0) Fail(errno);
  tmp_.clear();
  SyncFolderOf(target_);
  if (ignoring_sigxfsz_) {
    ignoring_sigxfsz_ = false;
    RestoreSigxfsz();
  }
  buffer_ = {};
}

void CsvTrajectoryWriter::Fail(int error) {
  Abandon();
  const std::string reason = error == EFBIG ? "the file size limit (ulimit -f) is reached"
                             : error == ENOSPC
                                 ? "no space left on the device; free some or choose another "
                                   "results folder"
                                 : std::string(std::strerror(error));
  throw InputError(path_ + ": cannot write: " + reason + "; no trajectory was written");
}

void CsvTrajectoryWriter::Abandon() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (!tmp_.empty()) {
    ::unlink(tmp_.c_str());
    tmp_.clear();
  }
  if (ignoring_sigxfsz_) {
    ignoring_sigxfsz_ = false;
    RestoreSigxfsz();
  }
  used_ = 0;
}

}  // namespace gesim::output
