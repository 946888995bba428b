#include "gesim/output/trajectory_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "gesim/core/argument_error.h"
#include "gesim/output/trajectory_file.h"

namespace gesim::output {
namespace {

TEST(TrajectoryWriterTest, EachFormatHasItsFile) {
  EXPECT_EQ(TrajectoryFileName("csv"), "trajectory.csv");
  EXPECT_EQ(TrajectoryFileName("hdf5"), "trajectory.h5");
  EXPECT_THROW(TrajectoryFileName("parquet"), ArgumentError);
  EXPECT_EQ(TrajectoryFormats().front(), "csv");
}

// Each format's writer, made by name, writes a file that the one reader (ReadTrajectory, which
// tells the formats apart by their bytes) gives back with the same names and the same doubles.
TEST(TrajectoryWriterTest, EveryFormatsWriterWritesWhatTheReaderReads) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gesim_trajectory_writer_test." + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const std::string& format : TrajectoryFormats()) {
    SCOPED_TRACE(format);
    const std::string path = (dir / TrajectoryFileName(format)).string();
    const auto writer = MakeTrajectoryWriter(format, path);
    EXPECT_EQ(writer->path(), path);
    TrajectoryHeader header;
    header.names = {"t", "q:x"};
    header.units = {"s", ""};
    writer->Begin(header);
    writer->Append(std::vector<double>{0.0, 0.1});
    writer->Append(std::vector<double>{0.5, -1.5e-300});
    writer->Commit("{}");
    const TrajectoryTable table = ReadTrajectory(path);
    EXPECT_EQ(table.names, header.names);
    EXPECT_EQ(table.columns[1], (std::vector<double>{0.1, -1.5e-300}));
  }
  std::filesystem::remove_all(dir);
}

TEST(TrajectoryWriterTest, AnUnknownFormatIsAnArgumentError) {
  EXPECT_THROW(MakeTrajectoryWriter("xlsx", "t.xlsx"), ArgumentError);
}

}  // namespace
}  // namespace gesim::output
