#include "gesim/output/trajectory_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>

#include "gesim/core/atomic_file.h"
#include "gesim/core/error.h"
#include "gesim/output/trajectory_csv.h"
#include "gesim/output/trajectory_hdf5.h"

namespace gesim::output {
namespace {

namespace fs = std::filesystem;

class TrajectoryFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gesim_trajectory_file_test." + std::to_string(::getpid()) + "." +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// Two rows of t and q:x, as HDF5 at `path` (whatever its name).
void WriteHdf5(const std::string& path, double x) {
  Hdf5TrajectoryWriter writer(path);
  TrajectoryHeader header;
  header.names = {"t", "q:x"};
  writer.Begin(header);
  const double rows[2][2] = {{0.0, x}, {0.5, -x}};
  for (const auto& row : rows) writer.Append(row);
  writer.Commit("{}");
}

void WriteCsv(const std::string& path, double x) {
  TrajectoryTable table;
  table.names = {"t", "q:x"};
  table.columns = {{0.0, 0.5}, {x, -x}};
  WriteTrajectoryCsv(table, path);
}

TEST_F(TrajectoryFileTest, ReadsEachFormatByItsContent) {
  WriteHdf5(Path("binary.csv"), 1.25);  // misnamed: the signature decides
  WriteCsv(Path("text.dat"), 2.5);
  const TrajectoryTable h = ReadTrajectory(Path("binary.csv"));
  const TrajectoryTable c = ReadTrajectory(Path("text.dat"));
  EXPECT_TRUE(IsHdf5File(Path("binary.csv")));
  EXPECT_FALSE(IsHdf5File(Path("text.dat")));
  ASSERT_EQ(h.names, (std::vector<std::string>{"t", "q:x"}));
  ASSERT_EQ(c.names, h.names);
  EXPECT_EQ(h.columns[1], (std::vector<double>{1.25, -1.25}));
  EXPECT_EQ(c.columns[1], (std::vector<double>{2.5, -2.5}));
}

TEST_F(TrajectoryFileTest, ErrorsNameTheFile) {
  WriteFileAtomically(Path("trajectory.h5"), "t,q:x\n0,1\n");  // text under an HDF5 name
  try {
    ReadTrajectory(Path("trajectory.h5"));
    FAIL() << "read a text file as HDF5";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(Path("trajectory.h5") + ": not an HDF5 file"),
              std::string::npos)
        << e.what();
  }
  WriteFileAtomically(Path("bad.csv"), "x,y\n");
  try {
    ReadTrajectory(Path("bad.csv"));
    FAIL() << "read a CSV without t";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(Path("bad.csv") + ":1:", 0), 0u) << e.what();
  }
  EXPECT_THROW(ReadTrajectory(Path("missing.csv")), InputError);
}

TEST_F(TrajectoryFileTest, FindsTheNewerTrajectoryOfAFolder) {
  EXPECT_EQ(FindTrajectory(dir_.string()), "");
  WriteCsv(Path("trajectory.csv"), 1.0);
  EXPECT_EQ(FindTrajectory(dir_.string()), Path("trajectory.csv"));
  WriteHdf5(Path("trajectory.h5"), 2.0);
  const auto now = fs::file_time_type::clock::now();
  fs::last_write_time(Path("trajectory.csv"), now - std::chrono::hours(1));
  fs::last_write_time(Path("trajectory.h5"), now);
  EXPECT_EQ(FindTrajectory(dir_.string()), Path("trajectory.h5"));
  fs::last_write_time(Path("trajectory.h5"), now - std::chrono::hours(2));
  EXPECT_EQ(FindTrajectory(dir_.string()), Path("trajectory.csv"));
  fs::remove(Path("trajectory.csv"));
  EXPECT_EQ(FindTrajectory(dir_.string()), Path("trajectory.h5"));
  // A folder of that name is not a trajectory.
  fs::remove(Path("trajectory.h5"));
  fs::create_directories(Path("trajectory.h5"));
  EXPECT_EQ(FindTrajectory(dir_.string()), "");
  EXPECT_EQ(FindTrajectory(Path("no_such_folder")), "");
}

}  // namespace
}  // namespace gesim::output
