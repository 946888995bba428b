#include "gesim/output/trajectory_hdf5.h"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>

#include "gesim/core/argument_error.h"
#include "gesim/core/atomic_file.h"
#include "gesim/core/error.h"
#include "gesim/output/trajectory_csv.h"

namespace gesim::output {
namespace {

// The same doubles to the last bit (memcmp, which must not see the null data() of no rows).
bool SameBits(const double* a, const double* b, std::size_t n) {
  return n == 0 || std::memcmp(a, b, n * sizeof(double)) == 0;
}

namespace fs = std::filesystem;

class TrajectoryHdf5Test : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gesim_trajectory_hdf5_test." + std::to_string(::getpid()) + "." +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::vector<std::string> Listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    return names;
  }
  fs::path dir_;
};

TrajectoryHeader Header(int columns) {
  TrajectoryHeader h;
  h.names.push_back("t");
  h.units.push_back("s");
  for (int c = 1; c < columns; ++c) {
    h.names.push_back("q:B" + std::to_string(c) + ".x");
    h.units.push_back(c % 2 == 0 ? "m" : "");
  }
  h.model_name = "slider";
  h.model_text = "name: slider\n";
  return h;
}

// Rows row after row: the special values first (every one HDF5 or CSV could get wrong), then
// numbers across the whole exponent range.
std::vector<double> Rows(std::size_t rows, std::size_t cols) {
  const double special[] = {std::numeric_limits<double>::quiet_NaN(),
                            -std::numeric_limits<double>::quiet_NaN(),
                            std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::denorm_min(),
                            -std::numeric_limits<double>::denorm_min(),
                            std::numeric_limits<double>::min() / 3.0,  // a denormal
                            -0.0,
                            0.0,
                            std::numeric_limits<double>::max(),
                            std::numeric_limits<double>::lowest(),
                            std::numeric_limits<double>::min(),
                            1.0 / 3.0,
                            std::nextafter(1.0, 2.0)};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  std::vector<double> values(rows * cols);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::size_t c = i % cols;
    if (c == 0) {
      values[i] = static_cast<double>(i / cols) * 1e-3;  // t
    } else if (i < std::size(special) * 3) {
      values[i] = special[(i / 3) % std::size(special)];
    } else {
      values[i] = uniform(rng) * std::pow(10.0, exponent(rng));
    }
  }
  return values;
}

std::string Write(const std::string& path, const TrajectoryHeader& header,
                  const std::vector<double>& values, int level = 0,
                  const std::string& summary = "{}") {
  Hdf5TrajectoryWriter writer(path, level);
  writer.Begin(header);
  const std::size_t cols = header.names.size();
  for (std::size_t r = 0; r < values.size() / cols; ++r) {
    writer.Append(std::span<const double>(values).subspan(r * cols, cols));
  }
  writer.Commit(summary);
  return path;
}

// Row after row again, from a table's columns.
std::vector<double> Flatten(const TrajectoryTable& table) {
  std::vector<double> values;
  for (std::size_t r = 0; r < table.rows(); ++r) {
    for (const auto& column : table.columns) values.push_back(column[r]);
  }
  return values;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

struct Shape {
  std::size_t rows;
  int level;
};

class TrajectoryHdf5RoundTrip : public TrajectoryHdf5Test,
                                public ::testing::WithParamInterface<Shape> {};

// The same rows through HDF5 and through CSV read back to the same doubles, memcmp-equal; the
// HDF5 file keeps even what CSV's text cannot (a NaN's sign and payload), so it is also
// compared with the rows as they were.
TEST_P(TrajectoryHdf5RoundTrip, EqualsTheCsvBitForBit) {
  const TrajectoryHeader header = Header(5);
  const std::vector<double> values = Rows(GetParam().rows, header.names.size());
  const TrajectoryTable hdf5 =
      ReadTrajectoryHdf5(Write(Path("trajectory.h5"), header, values, GetParam().level));
  TrajectoryTable as_table;
  as_table.names = header.names;
  as_table.columns.assign(header.names.size(), {});
  for (std::size_t i = 0; i < values.size(); ++i) {
    as_table.columns[i % header.names.size()].push_back(values[i]);
  }
  WriteTrajectoryCsv(as_table, Path("trajectory.csv"));
  const TrajectoryTable csv = ReadTrajectoryCsv(Path("trajectory.csv"));

  EXPECT_EQ(hdf5.names, header.names);
  ASSERT_EQ(hdf5.rows(), GetParam().rows);
  ASSERT_EQ(csv.rows(), GetParam().rows);
  ASSERT_EQ(hdf5.columns.size(), csv.columns.size());
  for (std::size_t c = 0; c < csv.columns.size(); ++c) {
    EXPECT_TRUE(SameBits(hdf5.columns[c].data(), csv.columns[c].data(), csv.rows()))
        << "column " << header.names[c];
  }
  const std::vector<double> back = Flatten(hdf5);
  ASSERT_EQ(back.size(), values.size());
  EXPECT_TRUE(SameBits(back.data(), values.data(), values.size()));
}

constexpr std::size_t kChunk = Hdf5TrajectoryWriter::kMaxChunkRows;
INSTANTIATE_TEST_SUITE_P(Shapes, TrajectoryHdf5RoundTrip,
                         ::testing::Values(Shape{0, 0}, Shape{1, 0}, Shape{kChunk - 1, 0},
                                           Shape{kChunk, 0}, Shape{kChunk + 1, 0},
                                           Shape{2 * kChunk + 517, 0}, Shape{0, 1},
                                           Shape{2 * kChunk + 517, 1}, Shape{3001, 9}),
                         [](const ::testing::TestParamInfo<Shape>& shape) {
                           return "rows" + std::to_string(shape.param.rows) + "_deflate" +
                                  std::to_string(shape.param.level);
                         });

TEST_F(TrajectoryHdf5Test, AttributesRoundTrip) {
  TrajectoryHeader header = Header(4);
  header.names[2] = "q:a \"quoted\", name";  // what CSV must quote, HDF5 keeps as it is
  header.model_name = "stewart ünïcode";
  // Longer than an object header's 64 KiB: needs the dense attribute storage.
  header.model_text = "# a long model\n" + std::string(200000, 'x') + "\n";
  const std::string summary = R"({"status":"ok","outputs":["leg1_length"]})";
  Write(Path("trajectory.h5"), header, Rows(10, 4), 0, summary);
  const Hdf5TrajectoryAttributes a = ReadTrajectoryHdf5Attributes(Path("trajectory.h5"));
  EXPECT_EQ(a.header.names, header.names);
  EXPECT_EQ(a.header.units, header.units);
  EXPECT_EQ(a.header.model_name, header.model_name);
  EXPECT_EQ(a.header.model_text, header.model_text);
  EXPECT_EQ(a.summary_json, summary);
  EXPECT_EQ(a.format_version, kTrajectoryHdf5FormatVersion);
  EXPECT_EQ(a.rows, 10);
}

TEST_F(TrajectoryHdf5Test, ThousandsOfColumnsFitTheAttributes) {
  const TrajectoryHeader header = Header(6000);  // 6000 names: well over 64 KiB
  const std::vector<double> values = Rows(3, 6000);
  const TrajectoryTable back = ReadTrajectoryHdf5(Write(Path("wide.h5"), header, values));
  EXPECT_EQ(back.names, header.names);
  const std::vector<double> flat = Flatten(back);
  EXPECT_EQ(std::memcmp(flat.data(), values.data(), values.size() * sizeof(double)), 0);
}

// The layout docs/trajectory-files.md promises, seen through HDF5's own API.
TEST_F(TrajectoryHdf5Test, LayoutIsChunkedExtensibleAndCompressedWhenAsked) {
  const TrajectoryHeader header = Header(3);
  Write(Path("plain.h5"), header, Rows(2500, 3), 0);
  Write(Path("deflate.h5"), header, Rows(2500, 3), 1);
  for (const char* name : {"plain.h5", "deflate.h5"}) {
    const hid_t file = H5Fopen(Path(name).c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const hid_t dataset = H5Dopen2(file, "/trajectory", H5P_DEFAULT);
    ASSERT_GE(dataset, 0);
    const hid_t space = H5Dget_space(dataset);
    hsize_t dims[2] = {0, 0};
    hsize_t max[2] = {0, 0};
    ASSERT_EQ(H5Sget_simple_extent_dims(space, dims, max), 2);
    EXPECT_EQ(dims[0], 2500u);
    EXPECT_EQ(dims[1], 3u);
    EXPECT_EQ(max[0], H5S_UNLIMITED);
    EXPECT_EQ(max[1], 3u);
    const hid_t type = H5Dget_type(dataset);
    EXPECT_GT(H5Tequal(type, H5T_IEEE_F64LE), 0);
    const hid_t dcpl = H5Dget_create_plist(dataset);
    hsize_t chunk[2] = {0, 0};
    ASSERT_EQ(H5Pget_chunk(dcpl, 2, chunk), 2);
    EXPECT_EQ(chunk[0], static_cast<hsize_t>(Hdf5TrajectoryWriter::kMaxChunkRows));
    EXPECT_EQ(chunk[1], 3u);
    const bool deflate = std::string(name) == "deflate.h5";
    EXPECT_EQ(H5Pget_nfilters(dcpl), deflate ? 2 : 0);  // shuffle, deflate
    H5Pclose(dcpl);
    H5Tclose(type);
    H5Sclose(space);
    H5Dclose(dataset);
    H5Fclose(file);
  }
  // Shuffled and deflated, smooth trajectories shrink; t in 1e-3 steps certainly does.
  const TrajectoryHeader t_only = Header(1);
  std::vector<double> t(5000);
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i) * 1e-3;
  Write(Path("t_plain.h5"), t_only, t, 0);
  Write(Path("t_deflate.h5"), t_only, t, 1);
  EXPECT_LT(fs::file_size(Path("t_deflate.h5")) * 2, fs::file_size(Path("t_plain.h5")));
}

TEST_F(TrajectoryHdf5Test, WideRowsGetSmallerChunks) {
  Hdf5TrajectoryWriter writer(Path("wide.h5"));
  writer.Begin(Header(1000));  // 8000 bytes a row: 131 rows make 1 MiB
  EXPECT_EQ(writer.chunk_rows(), (1 << 20) / 8000);
  writer.Abandon();
}

TEST_F(TrajectoryHdf5Test, AbandonLeavesNothing) {
  {
    Hdf5TrajectoryWriter writer(Path("trajectory.h5"));
    writer.Begin(Header(3));
    const std::vector<double> values = Rows(3000, 3);
    for (std::size_t r = 0; r < 3000; ++r) {
      writer.Append(std::span<const double>(values).subspan(r * 3, 3));
    }
    EXPECT_EQ(Listing().size(), 1u);  // the temporary file, not yet the result
    EXPECT_FALSE(fs::exists(Path("trajectory.h5")));
    writer.Abandon();
    EXPECT_TRUE(Listing().empty());
    writer.Abandon();  // twice is harmless
  }
  {
    Hdf5TrajectoryWriter writer(Path("trajectory.h5"));
    writer.Begin(Header(3));
    // Destroyed without Commit: an exception unwinding through the run.
  }
  EXPECT_TRUE(Listing().empty());
}

TEST_F(TrajectoryHdf5Test, CommitReplacesAnEarlierResult) {
  Write(Path("trajectory.h5"), Header(2), Rows(50, 2));
  Write(Path("trajectory.h5"), Header(3), Rows(7, 3));
  EXPECT_EQ(ReadTrajectoryHdf5(Path("trajectory.h5")).rows(), 7u);
  EXPECT_EQ(Listing(), std::vector<std::string>{"trajectory.h5"});
}

TEST_F(TrajectoryHdf5Test, UnwritableFolderIsAnInputErrorNamingThePath) {
  const std::string missing = Path("no/such/folder/trajectory.h5");
  Hdf5TrajectoryWriter writer(missing);
  const std::string error = ErrorOf([&] { writer.Begin(Header(2)); });
  EXPECT_NE(error.find(missing), std::string::npos) << error;
  EXPECT_NE(error.find("No such file"), std::string::npos) << error;
  // Under a regular file (root ignores permission bits, not this).
  WriteFileAtomically(Path("file"), "x");
  Hdf5TrajectoryWriter under_file(Path("file/trajectory.h5"));
  EXPECT_NE(ErrorOf([&] { under_file.Begin(Header(2)); }).find(Path("file/trajectory.h5")),
            std::string::npos);
  // A folder where the file should be is the user's, never replaced.
  fs::create_directories(Path("folder.h5"));
  Hdf5TrajectoryWriter onto_folder(Path("folder.h5"));
  EXPECT_NE(ErrorOf([&] { onto_folder.Begin(Header(2)); }).find("a folder"), std::string::npos);
  EXPECT_EQ(Listing().size(), 2u);  // file and folder.h5: no temporary left
}

// A full disk, as a file size limit: the write that crosses it fails with a clear error naming
// the file, and Abandon leaves nothing (no partial result, no temporary file).
TEST_F(TrajectoryHdf5Test, AFullDiskIsAClearErrorAndLeavesNothing) {
  struct rlimit old {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  void (*old_handler)(int) = std::signal(SIGXFSZ, SIG_IGN);  // EFBIG instead of the signal
  struct rlimit small = old;
  small.rlim_cur = 200 * 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string error;
  std::size_t appended = 0;
  const TrajectoryHeader header = Header(10);
  const std::vector<double> values = Rows(10000, 10);  // 800 kB of numbers
  {
    Hdf5TrajectoryWriter writer(Path("trajectory.h5"));
    error = ErrorOf([&] {
      writer.Begin(header);
      for (; appended < 10000; ++appended) {
        writer.Append(std::span<const double>(values).subspan(appended * 10, 10));
      }
      writer.Commit("{}");
    });
    writer.Abandon();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(error.rfind(Path("trajectory.h5") + ": cannot write", 0), 0u) << error;
  EXPECT_NE(error.find("File too large"), std::string::npos) << error;
  EXPECT_LT(appended, 10000u);  // the Append that crossed the limit said so, not the Commit
  EXPECT_TRUE(Listing().empty());
  // HDF5 is still usable in this process (the studio's case), and the process's exit is
  // clean (HDF5's own exit-time cleanup would crash on the file it could not close).
  const TrajectoryTable back = ReadTrajectoryHdf5(Write(Path("after.h5"), header, values));
  EXPECT_EQ(back.rows(), 10000u);
}

TEST_F(TrajectoryHdf5Test, TruncatedFileIsAClearError) {
  Write(Path("whole.h5"), Header(4), Rows(5000, 4));
  const std::string bytes = ReadFile(Path("whole.h5"));
  for (std::size_t keep : {bytes.size() / 2, std::size_t{100}, std::size_t{8}}) {
    WriteFileAtomically(Path("cut.h5"), std::string_view(bytes).substr(0, keep));
    const std::string error = ErrorOf([&] { ReadTrajectoryHdf5(Path("cut.h5")); });
    EXPECT_EQ(error.rfind(Path("cut.h5") + ": ", 0), 0u) << error;
    EXPECT_NE(error.find("truncated"), std::string::npos) << keep << ": " << error;
  }
}

TEST_F(TrajectoryHdf5Test, FilesThatAreNotGesimTrajectoriesAreClearErrors) {
  WriteFileAtomically(Path("text.h5"), "t,q:x\n0,1\n");
  EXPECT_NE(ErrorOf([&] { ReadTrajectoryHdf5(Path("text.h5")); }).find("not an HDF5 file"),
            std::string::npos);
  WriteFileAtomically(Path("empty.h5"), "");
  EXPECT_NE(ErrorOf([&] { ReadTrajectoryHdf5(Path("empty.h5")); }).find("not an HDF5 file"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ReadTrajectoryHdf5(Path("missing.h5")); }).find("cannot open"),
            std::string::npos);
  // An HDF5 file of someone else's layout.
  const hid_t file = H5Fcreate(Path("other.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hsize_t n = 4;
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t dataset =
      H5Dcreate2(file, "trajectory", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dclose(dataset);
  H5Sclose(space);
  H5Fclose(file);
  EXPECT_NE(ErrorOf([&] { ReadTrajectoryHdf5(Path("other.h5")); }).find("not a 2-D dataset"),
            std::string::npos);
}

TEST_F(TrajectoryHdf5Test, BadArgumentsAreRefused) {
  EXPECT_THROW(Hdf5TrajectoryWriter(Path("a.h5"), 10), ArgumentError);
  EXPECT_THROW(Hdf5TrajectoryWriter(Path("a.h5"), -1), ArgumentError);
  Hdf5TrajectoryWriter writer(Path("a.h5"));
  EXPECT_THROW(writer.Begin(TrajectoryHeader{}), InputError);  // no columns at all
  writer.Begin(Header(3));
  const double two[2] = {0.0, 1.0};
  EXPECT_THROW(writer.Append(two), ArgumentError);
  writer.Abandon();
  EXPECT_TRUE(Listing().empty());
}

TEST_F(TrajectoryHdf5Test, FactoryMakesTheWriter) {
  const auto sink = MakeHdf5TrajectoryWriter(Path("trajectory.h5"), 1);
  EXPECT_EQ(sink->path(), Path("trajectory.h5"));
  sink->Begin(Header(2));
  const double row[2] = {0.5, -0.0};
  sink->Append(row);
  sink->Commit("{}");
  const TrajectoryTable back = ReadTrajectoryHdf5(Path("trajectory.h5"));
  ASSERT_EQ(back.rows(), 1u);
  EXPECT_TRUE(std::signbit(back.columns[1][0]));
}

}  // namespace
}  // namespace gesim::output
