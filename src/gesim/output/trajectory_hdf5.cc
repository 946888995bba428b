#include "gesim/output/trajectory_hdf5.h"

#include <fcntl.h>
#include <hdf5.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <set>
#include <utility>

#include "gesim/core/argument_error.h"
#include "gesim/core/atomic_file.h"
#include "gesim/core/error.h"

namespace gesim::output {

namespace {

constexpr std::size_t kTargetChunkBytes = std::size_t{1} << 20;

// Debian's libhdf5 is not thread-safe: every call into it holds this (see the header).
std::mutex& Hdf5Mutex() {
  static std::mutex mutex;
  return mutex;
}

// The first failure's reason since the entry point began (guarded by the mutex). HDF5 clears its
// error stack on entry to every call, so the reason is taken when the failing call returns, by
// the handler HDF5 calls then, before a later close can wipe it.
std::string& FirstReason() {
  static std::string reason;
  return reason;
}

herr_t KeepFirstReason(hid_t stack, void*) {
  if (!FirstReason().empty()) return 0;
  H5Ewalk2(
      stack, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* e, void* data) -> herr_t {
        auto* out = static_cast<std::string*>(data);
        if (n == 0 && e->desc != nullptr) *out = e->desc;
        return 0;
      },
      &FirstReason());
  return 0;
}

// Called with the mutex held before the first HDF5 call of every entry point. HDF5 prints its
// error stack to stderr by default; gesim keeps the reason and reports it itself. And HDF5 1.10
// crashes in its exit-time cleanup on a file whose close failed after a write error (a full
// disk): it is told, before it first initialises, not to run that cleanup. gesim closes every
// file it opens before it returns, so the cleanup has nothing to do otherwise.
void SilenceHdf5() {
  static const bool once = [] {
    H5dont_atexit();
    return true;
  }();
  (void)once;
  H5Eset_auto2(H5E_DEFAULT, KeepFirstReason, nullptr);
  FirstReason().clear();
}

// The innermost message of the first failure ("unable to open file", "file write failed: ...
// errno = 28, error message = 'No space left on device'"), then forgotten.
std::string Hdf5Reason() {
  std::string reason;
  reason.swap(FirstReason());
  // A failed system call's message carries a time stamp, a buffer address and byte counts: of
  // those only what failed and the system's words for it help a user.
  const std::string marker = "error message = '";
  const std::size_t at = reason.find(marker);
  if (at != std::string::npos) {
    const std::size_t from = at + marker.size();
    const std::size_t to = reason.find('\'', from);
    const std::size_t colon = reason.find(':');
    reason = (colon != std::string::npos && colon < at ? reason.substr(0, colon) + ": " : "") +
             reason.substr(from, to == std::string::npos ? std::string::npos : to - from);
  }
  H5Eclear2(H5E_DEFAULT);
  return reason.empty() ? "HDF5 reports an error" : "HDF5: " + reason;
}

// After a failure that is expected (an attribute a file need not have): nothing to report.
void ForgetHdf5Errors() {
  FirstReason().clear();
  H5Eclear2(H5E_DEFAULT);
}

// An HDF5 identifier closed by the given function when it goes out of scope.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// A variable-length UTF-8 string type (h5py reads it as str).
hid_t StringType() {
  const hid_t type = H5Tcopy(H5T_C_S1);
  if (type < 0) return type;
  if (H5Tset_size(type, H5T_VARIABLE) < 0 || H5Tset_cset(type, H5T_CSET_UTF8) < 0) {
    H5Tclose(type);
    return -1;
  }
  return type;
}

bool WriteStringAttribute(hid_t object, const char* name, const std::string& value) {
  Handle type(StringType(), H5Tclose);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  if (!type.ok() || !space.ok()) return false;
  Handle attribute(H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  const char* text = value.c_str();
  return attribute.ok() && H5Awrite(attribute.get(), type.get(), &text) >= 0;
}

bool WriteStringArrayAttribute(hid_t object, const char* name,
                               const std::vector<std::string>& values) {
  std::vector<const char*> texts;
  texts.reserve(values.size());
  for (const auto& v : values) texts.push_back(v.c_str());
  Handle type(StringType(), H5Tclose);
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  if (!type.ok() || !space.ok()) return false;
  Handle attribute(H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  return attribute.ok() && H5Awrite(attribute.get(), type.get(), texts.data()) >= 0;
}

bool WriteIntAttribute(hid_t object, const char* name, int value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  if (!space.ok()) return false;
  Handle attribute(H5Acreate2(object, name, H5T_STD_I32LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  return attribute.ok() && H5Awrite(attribute.get(), H5T_NATIVE_INT, &value) >= 0;
}

[[noreturn]] void FailWrite(const std::string& path, const std::string& what) {
  throw InputError(path + ": cannot write the HDF5 trajectory: " + what);
}

}  // namespace

Hdf5TrajectoryWriter::Hdf5TrajectoryWriter(std::string path, int compression_level)
    : path_(std::move(path)), compression_level_(compression_level) {
  if (compression_level < 0 || compression_level > 9) {
    throw ArgumentError("the HDF5 compression level is " + std::to_string(compression_level) +
                        "; give 0 (none) to 9 (deflate's strongest)");
  }
}

Hdf5TrajectoryWriter::~Hdf5TrajectoryWriter() {
  if (begun_) Abandon();
}

void Hdf5TrajectoryWriter::Begin(const TrajectoryHeader& header) {
  if (begun_) throw InputError(path_ + ": the HDF5 trajectory was begun twice");
  if (header.names.empty()) FailWrite(path_, "a trajectory needs at least the column 't'");
  if (header.units.size() != header.names.size() && !header.units.empty()) {
    FailWrite(path_, std::to_string(header.units.size()) + " units for " +
                         std::to_string(header.names.size()) + " columns");
  }
  RequireWritableFilePath(path_);
  target_ = ResolveOutputPath(path_);
  columns_ = header.names.size();
  chunk_rows_ = static_cast<int>(
      std::clamp<std::size_t>(kTargetChunkBytes / (columns_ * sizeof(double)), 1, kMaxChunkRows));
  buffer_.assign(static_cast<std::size_t>(chunk_rows_) * columns_, 0.0);
  buffered_ = 0;
  written_ = 0;

  // A unique name beside the target (same file system, so the rename is atomic).
  temporary_ = target_ + ".tmp.XXXXXX";
  const int fd = ::mkostemp(temporary_.data(), O_CLOEXEC);
  if (fd < 0) {
    const std::string reason = std::strerror(errno);
    temporary_.clear();
    FailWrite(path_, reason + "; check that the folder exists and is writable");
  }
  ::fchmod(fd, static_cast<mode_t>(ResultFileMode(target_)));
  ::close(fd);
  begun_ = true;

  std::string failure;
  {
    std::lock_guard lock(Hdf5Mutex());
    SilenceHdf5();
    // The 1.8 file format: readable by every HDF5 since 2008 (ParaView, netCDF-4, h5py), and
    // the first with dense attribute storage, which lifts the 64 KiB limit of an object header
    // (a long model text, thousands of column names).
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    Handle dapl(H5Pcreate(H5P_DATASET_ACCESS), H5Pclose);
    const hsize_t chunk[2] = {static_cast<hsize_t>(chunk_rows_), columns_};
    const hsize_t start[2] = {0, columns_};
    const hsize_t max[2] = {H5S_UNLIMITED, columns_};
    // No chunk cache: every chunk is whole when it is written, so keeping it gains nothing, and
    // written at once a failed write (a full disk) is reported by the Append that wrote it.
    bool ok = fapl.ok() && dcpl.ok() && dapl.ok() &&
              H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18) >= 0 &&
              H5Pset_chunk_cache(dapl.get(), 0, 0, 1.0) >= 0 &&
              H5Pset_chunk(dcpl.get(), 2, chunk) >= 0 &&
              H5Pset_attr_phase_change(dcpl.get(), 0, 0) >= 0;
    if (ok && compression_level_ > 0) {
      ok = H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0 && H5Pset_shuffle(dcpl.get()) >= 0 &&
           H5Pset_deflate(dcpl.get(), static_cast<unsigned>(compression_level_)) >= 0;
      if (!ok) failure = "this HDF5 library has no deflate filter; write it uncompressed";
    }
    if (ok) {
      file_ = H5Fcreate(temporary_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
      ok = file_ >= 0;
    }
    if (ok) {
      Handle space(H5Screate_simple(2, start, max), H5Sclose);
      ok = space.ok();
      if (ok) {
        dataset_ = H5Dcreate2(file_, "trajectory", H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                              dcpl.get(), dapl.get());
        ok = dataset_ >= 0;
      }
    }
    if (ok) {
      chunk_space_ = H5Screate_simple(2, chunk, nullptr);
      ok = chunk_space_ >= 0;
    }
    std::vector<std::string> units = header.units;
    units.resize(columns_);
    ok = ok && WriteStringArrayAttribute(dataset_, "columns", header.names) &&
         WriteStringArrayAttribute(dataset_, "units", units) &&
         WriteStringAttribute(dataset_, "model_name", header.model_name) &&
         WriteStringAttribute(dataset_, "model", header.model_text) &&
         WriteIntAttribute(dataset_, "format_version", kTrajectoryHdf5FormatVersion);
    if (!ok && failure.empty()) failure = Hdf5Reason();
  }
  if (!failure.empty()) {
    Abandon();
    FailWrite(path_, failure);
  }
}

void Hdf5TrajectoryWriter::Append(std::span<const double> row) {
  if (row.size() != columns_) {
    throw ArgumentError(path_ + ": a row of " + std::to_string(row.size()) + " numbers for " +
                        std::to_string(columns_) + " columns");
  }
  std::copy(row.begin(), row.end(),
            buffer_.begin() +
                static_cast<std::ptrdiff_t>(static_cast<std::size_t>(buffered_) * columns_));
  if (++buffered_ == chunk_rows_) WriteBuffered();
}

void Hdf5TrajectoryWriter::WriteBuffered() {
  if (buffered_ == 0) return;
  bool ok = false;
  {
    std::lock_guard lock(Hdf5Mutex());
    SilenceHdf5();
    const hsize_t extent[2] = {static_cast<hsize_t>(written_ + buffered_), columns_};
    const hsize_t start[2] = {static_cast<hsize_t>(written_), 0};
    const hsize_t count[2] = {static_cast<hsize_t>(buffered_), columns_};
    if (H5Dset_extent(dataset_, extent) >= 0) {
      Handle file_space(H5Dget_space(dataset_), H5Sclose);
      // A full chunk uses the dataspace made in Begin; only the last, partial one makes its own.
      Handle partial(buffered_ == chunk_rows_ ? -1 : H5Screate_simple(2, count, nullptr), H5Sclose);
      const hid_t memory = buffered_ == chunk_rows_ ? chunk_space_ : partial.get();
      ok = file_space.ok() && memory >= 0 &&
           H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) >=
               0 &&
           H5Dwrite(dataset_, H5T_NATIVE_DOUBLE, memory, file_space.get(), H5P_DEFAULT,
                    buffer_.data()) >= 0;
    }
    if (!ok) {
      const std::string reason = Hdf5Reason();
      buffered_ = 0;
      throw InputError(path_ + ": cannot write the HDF5 trajectory: " + reason);
    }
  }
  written_ += buffered_;
  buffered_ = 0;
}

void Hdf5TrajectoryWriter::Commit(const std::string& summary_json) {
  if (!begun_) throw InputError(path_ + ": the HDF5 trajectory was committed before Begin");
  try {
    WriteBuffered();
  } catch (...) {
    Abandon();
    throw;
  }
  std::string failure;
  {
    std::lock_guard lock(Hdf5Mutex());
    SilenceHdf5();
    if (!WriteStringAttribute(dataset_, "summary", summary_json) ||
        H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0) {
      failure = Hdf5Reason();
    } else {
      // Closed before the rename: the file is whole on the disk only once HDF5 lets go of it.
      const herr_t closed_space = H5Sclose(chunk_space_);
      const herr_t closed_dataset = H5Dclose(dataset_);
      const herr_t closed_file = H5Fclose(file_);
      chunk_space_ = dataset_ = file_ = -1;
      if (closed_space < 0 || closed_dataset < 0 || closed_file < 0) failure = Hdf5Reason();
    }
  }
  if (failure.empty()) {
    // On the disk before it gets the name: a crash leaves the old result or the new, whole.
    const int fd = ::open(temporary_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 || ::fsync(fd) != 0) failure = std::strerror(errno);
    if (fd >= 0) ::close(fd);
  }
  if (failure.empty() && std::rename(temporary_.c_str(), target_.c_str()) != 0) {
    failure = std::strerror(errno);
  }
  if (!failure.empty()) {
    Abandon();
    FailWrite(path_, failure);
  }
  begun_ = false;
  temporary_.clear();
  SyncFolderOf(target_);
}

void Hdf5TrajectoryWriter::CloseHandles() noexcept {
  if (chunk_space_ < 0 && dataset_ < 0 && file_ < 0) return;
  std::lock_guard lock(Hdf5Mutex());
  SilenceHdf5();
  // What is abandoned is never read: emptied first, the file gives its disk space back even when
  // HDF5, after a failed write, cannot close it and keeps its descriptor; and the close has
  // less to fail on.
  void* handle = nullptr;
  if (file_ >= 0 && H5Fget_vfd_handle(file_, H5P_DEFAULT, &handle) >= 0 && handle != nullptr) {
    if (::ftruncate(*static_cast<int*>(handle), 0) != 0) {
      // Best effort: the file is unlinked next in any case.
    }
  }
  if (chunk_space_ >= 0) H5Sclose(chunk_space_);
  if (dataset_ >= 0) H5Dclose(dataset_);
  if (file_ >= 0) H5Fclose(file_);
  ForgetHdf5Errors();
  chunk_space_ = dataset_ = file_ = -1;
}

void Hdf5TrajectoryWriter::Abandon() noexcept {
  CloseHandles();
  if (!temporary_.empty()) ::unlink(temporary_.c_str());
  temporary_.clear();
  begun_ = false;
  buffered_ = 0;
}

std::unique_ptr<TrajectorySink> MakeHdf5TrajectoryWriter(const std::string& path,
                                                         int compression_level) {
  return std::make_unique<Hdf5TrajectoryWriter>(path, compression_level);
}

// ---- Reading ----------------------------------------------------------------------------

namespace {

[[noreturn]] void FailRead(const std::string& path, const std::string& what) {
  throw InputError(path + ": " + what);
}

// Opens `path` read-only; the mutex must be held.
hid_t OpenForReading(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    FailRead(path, std::string("cannot open: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) FailRead(path, "not a regular file");
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 == 0) {
    ForgetHdf5Errors();
    FailRead(path, "not an HDF5 file (no HDF5 signature); is this a trajectory.h5 a run wrote?");
  }
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) {
    FailRead(path,
             "cannot read this HDF5 file; it may be truncated or damaged (" + Hdf5Reason() + ")");
  }
  return file;
}

// The attribute `name` of `object` as strings (a scalar gives one), fixed or variable length.
// Returns false when there is no such attribute or it holds no strings.
bool ReadStrings(hid_t object, const char* name, std::vector<std::string>* out) {
  if (H5Aexists(object, name) <= 0) return false;
  Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  if (!attribute.ok()) return false;
  Handle type(H5Aget_type(attribute.get()), H5Tclose);
  Handle space(H5Aget_space(attribute.get()), H5Sclose);
  if (!type.ok() || !space.ok() || H5Tget_class(type.get()) != H5T_STRING) return false;
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  if (count < 0) return false;
  out->clear();
  const auto n = static_cast<std::size_t>(count);
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle memory(StringType(), H5Tclose);
    std::vector<char*> texts(n, nullptr);
    if (!memory.ok() || H5Aread(attribute.get(), memory.get(), texts.data()) < 0) return false;
    for (char* t : texts) out->push_back(t != nullptr ? t : "");
    H5Dvlen_reclaim(memory.get(), space.get(), H5P_DEFAULT, texts.data());
    return true;
  }
  const std::size_t size = H5Tget_size(type.get());
  Handle memory(H5Tcopy(type.get()), H5Tclose);
  std::vector<char> text(n * size);
  if (!memory.ok() || H5Aread(attribute.get(), memory.get(), text.data()) < 0) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const char* begin = text.data() + i * size;
    out->emplace_back(begin, strnlen(begin, size));
  }
  return true;
}

// The dataset /trajectory, checked, with its shape.
struct OpenTrajectory {
  hid_t dataset = -1;
  hsize_t rows = 0;
  hsize_t columns = 0;
};

OpenTrajectory OpenDataset(hid_t file, const std::string& path) {
  if (H5Lexists(file, "trajectory", H5P_DEFAULT) <= 0) {
    ForgetHdf5Errors();
    FailRead(path, "no dataset /trajectory; is this a trajectory.h5 a run wrote?");
  }
  OpenTrajectory t;
  t.dataset = H5Dopen2(file, "trajectory", H5P_DEFAULT);
  if (t.dataset < 0) FailRead(path, "cannot open /trajectory (" + Hdf5Reason() + ")");
  Handle type(H5Dget_type(t.dataset), H5Tclose);
  Handle space(H5Dget_space(t.dataset), H5Sclose);
  hsize_t dims[2] = {0, 0};
  if (!type.ok() || !space.ok() || H5Tget_class(type.get()) != H5T_FLOAT ||
      H5Sget_simple_extent_ndims(space.get()) != 2 ||
      H5Sget_simple_extent_dims(space.get(), dims, nullptr) != 2) {
    H5Dclose(t.dataset);
    ForgetHdf5Errors();
    FailRead(path, "/trajectory is not a 2-D dataset of floating-point numbers (rows x columns)");
  }
  t.rows = dims[0];
  t.columns = dims[1];
  return t;
}

// Reads and checks the attributes; the mutex must be held.
Hdf5TrajectoryAttributes ReadAttributes(hid_t dataset, hsize_t columns, const std::string& path) {
  Hdf5TrajectoryAttributes a;
  int version = 0;
  if (H5Aexists(dataset, "format_version") > 0) {
    Handle attribute(H5Aopen(dataset, "format_version", H5P_DEFAULT), H5Aclose);
    if (!attribute.ok() || H5Aread(attribute.get(), H5T_NATIVE_INT, &version) < 0) {
      FailRead(path, "cannot read the attribute format_version (" + Hdf5Reason() + ")");
    }
  }
  if (version > kTrajectoryHdf5FormatVersion) {
    FailRead(path, "format_version " + std::to_string(version) + ", newer than this gesim reads (" +
                       std::to_string(kTrajectoryHdf5FormatVersion) + "); update gesim");
  }
  a.format_version = version;
  if (!ReadStrings(dataset, "columns", &a.header.names)) {
    ForgetHdf5Errors();
    FailRead(path, "/trajectory has no string attribute 'columns' naming its columns");
  }
  if (a.header.names.size() != columns) {
    FailRead(path, "the attribute 'columns' has " + std::to_string(a.header.names.size()) +
                       " names for " + std::to_string(columns) + " columns of /trajectory");
  }
  if (a.header.names.empty() || a.header.names.front() != "t") {
    FailRead(path, "the first column is '" +
                       (a.header.names.empty() ? std::string() : a.header.names.front()) +
                       "', expected 't'; is this a trajectory.h5 a run wrote?");
  }
  std::set<std::string> seen;
  for (std::size_t c = 0; c < a.header.names.size(); ++c) {
    if (a.header.names[c].empty()) {
      FailRead(path, "column " + std::to_string(c + 1) + " has no name");
    }
    if (!seen.insert(a.header.names[c]).second) {
      FailRead(path, "column '" + a.header.names[c] +
                         "' appears twice; every column needs a distinct name");
    }
  }
  if (!ReadStrings(dataset, "units", &a.header.units) || a.header.units.size() != columns) {
    a.header.units.assign(columns, "");
  }
  std::vector<std::string> one;
  if (ReadStrings(dataset, "model_name", &one) && !one.empty()) a.header.model_name = one.front();
  if (ReadStrings(dataset, "model", &one) && !one.empty()) a.header.model_text = one.front();
  if (ReadStrings(dataset, "summary", &one) && !one.empty()) a.summary_json = one.front();
  ForgetHdf5Errors();
  return a;
}

}  // namespace

Hdf5TrajectoryAttributes ReadTrajectoryHdf5Attributes(const std::string& path) {
  std::lock_guard lock(Hdf5Mutex());
  SilenceHdf5();
  Handle file(OpenForReading(path), H5Fclose);
  const OpenTrajectory t = OpenDataset(file.get(), path);
  Handle dataset(t.dataset, H5Dclose);
  Hdf5TrajectoryAttributes a = ReadAttributes(dataset.get(), t.columns, path);
  a.rows = static_cast<std::int64_t>(t.rows);
  return a;
}

TrajectoryTable ReadTrajectoryHdf5(const std::string& path) {
  std::lock_guard lock(Hdf5Mutex());
  SilenceHdf5();
  Handle file(OpenForReading(path), H5Fclose);
  const OpenTrajectory t = OpenDataset(file.get(), path);
  Handle dataset(t.dataset, H5Dclose);
  Hdf5TrajectoryAttributes a = ReadAttributes(dataset.get(), t.columns, path);
  const auto rows = static_cast<std::size_t>(t.rows);
  const auto cols = static_cast<std::size_t>(t.columns);
  std::vector<double> values(rows * cols);
  if (rows > 0 &&
      H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    FailRead(path, "cannot read /trajectory; the file may be truncated or damaged (" +
                       Hdf5Reason() + ")");
  }
  TrajectoryTable table;
  table.names = std::move(a.header.names);
  table.columns.assign(cols, std::vector<double>(rows));
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) table.columns[c][r] = values[r * cols + c];
  }
  return table;
}

}  // namespace gesim::output
