#include "gesim/output/trajectory_csv_writer.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "gesim/core/atomic_file.h"
#include "gesim/core/error.h"
#include "gesim/output/trajectory_csv.h"

namespace gesim::output {
namespace {

std::filesystem::path FreshFolder() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gesim_csv_writer_test." + std::to_string(::getpid()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// The files in `dir` (names only).
std::vector<std::string> Files(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  return names;
}

TrajectoryHeader Header(std::vector<std::string> names) {
  TrajectoryHeader h;
  h.names = std::move(names);
  h.units.assign(h.names.size(), "");
  return h;
}

// Doubles of every kind: tiny, huge, negative zero, subnormal, one ulp above 1, random.
std::vector<double> HardRows(int rows, int cols) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> values;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const int kind = (r * cols + c) % 7;
      values.push_back(kind == 0   ? r * 1e-3
                       : kind == 1 ? uniform(rng) * std::pow(10.0, r % 600 - 300)
                       : kind == 2 ? -0.0
                       : kind == 3 ? std::numeric_limits<double>::denorm_min() * (r + 1)
                       : kind == 4 ? std::nextafter(1.0, 2.0)
                       : kind == 5 ? -std::numeric_limits<double>::max()
                                   : uniform(rng));
    }
  }
  return values;
}

// The streamed file is, byte for byte, what FormatCsv writes for the same rows (one formatter),
// and reads back to the same doubles bit for bit; the rows span several buffers.
TEST(CsvTrajectoryWriterTest, StreamsWhatFormatCsvWritesAndReadsBackBitForBit) {
  const auto dir = FreshFolder();
  const std::vector<std::string> names = {"t", "q:B.x", "v:\"odd, name\"", "a:B.x"};
  const int rows = 40000;  // ~3 MB: three buffers and more
  const std::vector<double> values = HardRows(rows, 4);
  const std::string path = (dir / "trajectory.csv").string();
  CsvTrajectoryWriter writer(path);
  writer.Begin(Header(names));
  EXPECT_FALSE(std::filesystem::exists(path));  // nothing at the final path while it runs
  for (int r = 0; r < rows; ++r) {
    writer.Append(std::span<const double>(values.data() + 4 * r, 4));
  }
  writer.Commit("{}");
  EXPECT_EQ(Files(dir), std::vector<std::string>{"trajectory.csv"});  // no temporary file left
  const std::string text = ReadFile(path);
  EXPECT_EQ(text, FormatCsv(names, values));
  const TrajectoryTable back = ParseTrajectoryCsv(text, path);
  ASSERT_EQ(back.rows(), static_cast<std::size_t>(rows));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < 4; ++c) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(back.columns[c][r]),
                std::bit_cast<std::uint64_t>(values[4 * r + c]))
          << "row " << r << " column " << c;
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(CsvTrajectoryWriterTest, ShortestTextIsShorterThanSeventeenDigits) {
  char buffer[kMaxCsvNumberChars];
  EXPECT_EQ(std::string(buffer, AppendCsvNumber(buffer, 0.1)), "0.1");
  EXPECT_EQ(std::string(buffer, AppendCsvNumber(buffer, -0.0)), "-0");
  EXPECT_EQ(std::string(buffer, AppendCsvNumber(buffer, 1e-300)), "1e-300");
  const double widest = -std::numeric_limits<double>::min();  // -2.2250738585072014e-308
  EXPECT_EQ(AppendCsvNumber(buffer, widest) - buffer, static_cast<long>(kMaxCsvNumberChars));
}

TEST(CsvTrajectoryWriterTest, AbandonLeavesNothingAndKeepsAnEarlierResultUntouched) {
  const auto dir = FreshFolder();
  const std::string path = (dir / "trajectory.csv").string();
  WriteFileAtomically(path, "t\n0\n");
  {
    CsvTrajectoryWriter writer(path);
    writer.Begin(Header({"t", "q:x"}));
    EXPECT_EQ(Files(dir).size(), 2u);  // the earlier result and the temporary file
    EXPECT_EQ(writer.temporary_path().rfind(path + ".tmp.", 0), 0u) << writer.temporary_path();
    writer.Append(std::vector<double>{0.0, 1.0});
    writer.Abandon();
    EXPECT_TRUE(writer.temporary_path().empty());
  }
  EXPECT_EQ(Files(dir), std::vector<std::string>{"trajectory.csv"});
  EXPECT_EQ(ReadFile(path), "t\n0\n");
  {
    CsvTrajectoryWriter forgotten(path);  // destroyed without Commit: abandoned
    forgotten.Begin(Header({"t"}));
  }
  EXPECT_EQ(Files(dir), std::vector<std::string>{"trajectory.csv"});
  std::filesystem::remove_all(dir);
}

TEST(CsvTrajectoryWriterTest, AMissingFolderIsAnInputErrorNamingThePath) {
  const auto dir = FreshFolder();
  const std::string path = (dir / "no" / "trajectory.csv").string();
  CsvTrajectoryWriter writer(path);
  try {
    writer.Begin(Header({"t"}));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(CsvTrajectoryWriterTest, NewFilesGetTheUmasksPermissions) {
  const auto dir = FreshFolder();
  const std::string path = (dir / "trajectory.csv").string();
  CsvTrajectoryWriter writer(path);
  writer.Begin(Header({"t"}));
  writer.Append(std::vector<double>{0.0});
  writer.Commit("");
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  const mode_t mask = ::umask(022);
  ::umask(mask);
  EXPECT_EQ(st.st_mode & 0777, 0666 & ~mask);
  std::filesystem::remove_all(dir);
}

// Past the file size limit the write fails with EFBIG (SIGXFSZ ignored while the writer is
// open, else it would end the process): an InputError naming the path, and no file at all.
// In a child process, whose limit does not bind the test runner.
TEST(CsvTrajectoryWriterTest, AFileSizeLimitIsAnErrorNamingThePathAndLeavesNoFile) {
  const auto dir = FreshFolder();
  const std::string path = (dir / "trajectory.csv").string();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const rlimit limit{200000, 200000};
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(10);
    CsvTrajectoryWriter writer(path);
    try {
      writer.Begin(Header({"t", "q:x", "q:y"}));
      const std::vector<double> row = {0.123456789, 1.0 / 3.0, -2.0 / 7.0};
      for (int r = 0; r < 100000; ++r) writer.Append(row);  // ~5 MB
      writer.Commit("");
    } catch (const InputError& e) {
      const std::string what = e.what();
      ::_exit(what.find(path) != std::string::npos &&
                      what.find("file size limit") != std::string::npos
                  ? 0
                  : 11);
    }
    ::_exit(12);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_TRUE(Files(dir).empty());
  std::filesystem::remove_all(dir);
}

TEST(CsvTrajectoryWriterTest, ARowOfTheWrongWidthIsRefused) {
  const auto dir = FreshFolder();
  CsvTrajectoryWriter writer((dir / "trajectory.csv").string());
  writer.Begin(Header({"t", "q:x"}));
  EXPECT_THROW(writer.Append(std::vector<double>{1.0}), Error);
  writer.Abandon();
  EXPECT_TRUE(Files(dir).empty());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gesim::output
