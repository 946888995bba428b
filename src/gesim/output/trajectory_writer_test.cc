#include "gesim/output/trajectory_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "gesim/core/argument_error.h"
#include "gesim/core/atomic_file.h"
#include "gesim/output/trajectory_csv.h"

namespace gesim::output {
namespace {

TEST(TrajectoryWriterTest, EachFormatHasItsFile) {
  EXPECT_EQ(TrajectoryFileName("csv"), "trajectory.csv");
  EXPECT_EQ(TrajectoryFileName("hdf5"), "trajectory.h5");
  EXPECT_THROW(TrajectoryFileName("parquet"), ArgumentError);
  EXPECT_EQ(TrajectoryFormats().front(), "csv");
}

TEST(TrajectoryWriterTest, TheCsvWriterWritesACsvTheReaderReads) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gesim_trajectory_writer_test." + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / TrajectoryFileName("csv")).string();
  const auto writer = MakeTrajectoryWriter("csv", path);
  EXPECT_EQ(writer->path(), path);
  TrajectoryHeader header;
  header.names = {"t", "q:x"};
  header.units = {"s", ""};
  writer->Begin(header);
  writer->Append(std::vector<double>{0.0, 0.25});
  writer->Append(std::vector<double>{0.5, -1.5});
  writer->Commit("{}");
  const TrajectoryTable table = ReadTrajectoryCsv(path);
  EXPECT_EQ(table.names, header.names);
  EXPECT_EQ(table.columns[1], (std::vector<double>{0.25, -1.5}));
  std::filesystem::remove_all(dir);
}

TEST(TrajectoryWriterTest, AFormatItCannotWriteIsAnArgumentError) {
  try {
    MakeTrajectoryWriter("hdf5", "/nonexistent/trajectory.h5");
    // A build with the HDF5 writer gets one here; without, the error says so.
  } catch (const ArgumentError& e) {
    EXPECT_EQ(std::string(e.what()), "trajectory.h5: this gesim has no HDF5 writer");
  }
  EXPECT_THROW(MakeTrajectoryWriter("xlsx", "t.xlsx"), ArgumentError);
}

}  // namespace
}  // namespace gesim::output
