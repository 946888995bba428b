// gesim plot reads a trajectory.h5 as it reads a trajectory.csv (docs/trajectory-files.md): the
// HDF5 file is written here with output::Hdf5TrajectoryWriter from the rows a run wrote as CSV,
// so the two charts must be the same chart.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "gesim/core/atomic_file.h"
#include "gesim/output/trajectory_csv.h"
#include "gesim/output/trajectory_hdf5.h"
#include "shell_support.h"

namespace gesim {
namespace {

namespace fs = std::filesystem;
using testing::Slurp;

class CliTrajectoryHdf5Test : public testing::CliFolderTest {};

constexpr const char* kCircle = R"(gesim: 1
name: circle
dimension: 2
parameters:
  - {name: x0, value: 0.6}
  - {name: rate, value: 0.1}
points:
  - {name: A, fixed: [0, 0]}
  - {name: B, at: [x0, 0.9]}
constraints:
  - {name: on_circle, kind: distance, points: [A, B], length: 1}
drivers:
  - {name: drive_x, kind: coordinate, point: B, axis: x, law: {type: linear, value: x0, rate: rate}}
outputs:
  - {name: height, kind: coordinate, point: B, axis: y}
settings: {tEnd: 0.2, tIncr: 0.01}
)";

// DIR/trajectory.h5 holding the rows of `csv`.
void WriteHdf5Copy(const fs::path& csv, const fs::path& h5) {
  const output::TrajectoryTable table = output::ReadTrajectoryCsv(csv.string());
  output::Hdf5TrajectoryWriter writer(h5.string());
  output::TrajectoryHeader header;
  header.names = table.names;
  header.model_name = "circle";
  writer.Begin(header);
  std::vector<double> row(table.names.size());
  for (std::size_t r = 0; r < table.rows(); ++r) {
    for (std::size_t c = 0; c < row.size(); ++c) row[c] = table.columns[c][r];
    writer.Append(row);
  }
  writer.Commit("{}");
}

TEST_F(CliTrajectoryHdf5Test, PlotReadsAFolderWithTrajectoryH5) {
  Write("circle.yaml", kCircle);
  ASSERT_EQ(Gesim({"run", "circle.yaml", "--out", "csv"}).rc, 0);
  fs::create_directories(Path("h5"));
  WriteHdf5Copy(Path("csv/trajectory.csv"), Path("h5/trajectory.h5"));
  fs::copy_file(Path("csv/summary.json"), Path("h5/summary.json"));  // the outputs to draw

  auto r = Gesim({"plot", "csv", "-o", "from_csv.svg"});
  ASSERT_EQ(r.rc, 0) << r.err;
  r = Gesim({"plot", "h5", "-o", "from_h5.svg"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("21 points each"), std::string::npos) << r.err;  // 0.2 / 0.01 + 1
  const std::string svg = Slurp(Path("from_h5.svg"));
  EXPECT_NE(svg.find("data-name=\"q:height\""), std::string::npos);
  EXPECT_EQ(svg, Slurp(Path("from_csv.svg")));  // the same numbers, the same chart

  // The file itself, under a name that does not say HDF5; and named columns.
  fs::rename(Path("h5/trajectory.h5"), Path("h5/run.dat"));
  r = Gesim({"plot", "h5/run.dat", "--y", "B.x", "--y", "v:B.x", "-o", "x.png"});
  EXPECT_EQ(r.rc, 0) << r.err;
  r = Gesim({"plot", "h5/run.dat", "--y", "nope", "-o", "x.svg"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("no column 'q:nope'"), std::string::npos) << r.err;
}

TEST_F(CliTrajectoryHdf5Test, PlotPrefersTheNewerOfTwoTrajectories) {
  Write("circle.yaml", kCircle);
  ASSERT_EQ(Gesim({"run", "circle.yaml", "--out", "out", "--set", "tEnd=0.05"}).rc, 0);
  ASSERT_EQ(Gesim({"run", "circle.yaml", "--out", "long"}).rc, 0);
  WriteHdf5Copy(Path("long/trajectory.csv"), Path("out/trajectory.h5"));  // 21 rows, newer
  const auto now = fs::file_time_type::clock::now();
  fs::last_write_time(Path("out/trajectory.csv"), now - std::chrono::minutes(5));
  auto r = Gesim({"plot", "out", "-o", "a.svg"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("21 points each"), std::string::npos) << r.err;
  fs::last_write_time(Path("out/trajectory.h5"), now - std::chrono::minutes(10));
  r = Gesim({"plot", "out", "-o", "b.svg"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("6 points each"), std::string::npos) << r.err;
}

TEST_F(CliTrajectoryHdf5Test, DamagedTrajectoryH5ExitsOneNamingIt) {
  Write("circle.yaml", kCircle);
  ASSERT_EQ(Gesim({"run", "circle.yaml", "--out", "out"}).rc, 0);
  WriteHdf5Copy(Path("out/trajectory.csv"), Path("whole.h5"));
  fs::remove(Path("out/trajectory.csv"));
  const std::string bytes = Slurp(Path("whole.h5"));
  WriteFileAtomically(Path("out/trajectory.h5").string(), bytes.substr(0, bytes.size() / 3));
  auto r = Gesim({"plot", "out", "-o", "x.svg"});
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("out/trajectory.h5: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("x.svg")));
}

}  // namespace
}  // namespace gesim
