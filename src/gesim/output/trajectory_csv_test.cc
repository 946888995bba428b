#include "gesim/output/trajectory_csv.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <random>

#include "gesim/core/atomic_file.h"
#include "gesim/core/error.h"

namespace gesim::output {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseTrajectoryCsv(text, "traj.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TrajectoryCsvTest, FormatsHeaderAndRows) {
  const std::vector<double> values = {0.0, 1.5, -2.0, 0.001, 0.1, 3.0};
  EXPECT_EQ(FormatCsv({"t", "q:B.x", "v:B.x"}, values), "t,q:B.x,v:B.x\n0,1.5,-2\n0.001,0.1,3\n");
}

TEST(TrajectoryCsvTest, RoundTripIsBitExact) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  TrajectoryTable table;
  table.names = {"t", "q:B.x", "q:leg1_length", "a:B.x"};
  table.columns.resize(4);
  for (int r = 0; r < 200; ++r) {
    table.columns[0].push_back(r * 1e-3);
    table.columns[1].push_back(uniform(rng) * std::pow(10.0, r % 40 - 20));
    table.columns[2].push_back(std::nextafter(1.0, 2.0) + r);
    table.columns[3].push_back(r == 0   ? std::numeric_limits<double>::denorm_min()
                               : r == 1 ? -0.0
                                        : uniform(rng));
  }
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gesim_trajectory_csv_test." + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "trajectory.csv").string();
  WriteTrajectoryCsv(table, path);
  const TrajectoryTable back = ReadTrajectoryCsv(path);
  ASSERT_EQ(back.names, table.names);
  ASSERT_EQ(back.rows(), table.rows());
  for (std::size_t c = 0; c < table.names.size(); ++c) {
    for (std::size_t r = 0; r < table.rows(); ++r) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(back.columns[c][r]),
                std::bit_cast<std::uint64_t>(table.columns[c][r]))
          << table.names[c] << " row " << r;
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(TrajectoryCsvTest, NonFiniteValuesRoundTrip) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> values = {0.0, inf, -inf, std::nan("")};
  const auto table = ParseTrajectoryCsv(FormatCsv({"t", "q:a", "q:b", "q:c"}, values), "x.csv");
  EXPECT_EQ(table.columns[1][0], inf);
  EXPECT_EQ(table.columns[2][0], -inf);
  EXPECT_TRUE(std::isnan(table.columns[3][0]));
}

TEST(TrajectoryCsvTest, QuotedNamesRoundTrip) {
  const auto text = FormatCsv({"t", "q:a,b", "q:say \"hi\""}, std::vector<double>{1.0, 2.0, 3.0});
  EXPECT_EQ(text.substr(0, text.find('\n')), "t,\"q:a,b\",\"q:say \"\"hi\"\"\"");
  const auto table = ParseTrajectoryCsv(text, "x.csv");
  ASSERT_EQ(table.names.size(), 3u);
  EXPECT_EQ(table.names[1], "q:a,b");
  EXPECT_EQ(table.names[2], "q:say \"hi\"");
  EXPECT_EQ(table.columns[2][0], 3.0);
}

TEST(TrajectoryCsvTest, AcceptsCrLfAndNoFinalNewline) {
  const auto table = ParseTrajectoryCsv("t,q:x\r\n0,1\r\n0.5,2", "x.csv");
  ASSERT_EQ(table.rows(), 2u);
  EXPECT_EQ(table.columns[1][1], 2.0);
}

TEST(TrajectoryCsvTest, MalformedInputNamesFileAndLine) {
  EXPECT_NE(ErrorOf("").find("traj.csv:1: empty file"), std::string::npos);
  EXPECT_NE(ErrorOf("x,q:a\n1,2\n").find("traj.csv:1: the first column is 'x'"), std::string::npos);
  EXPECT_NE(ErrorOf("t,q:a,q:a\n").find("traj.csv:1: column 'q:a' appears twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf("t,q:a\n0,1\n0.1\n").find("traj.csv:3: 1 fields, expected 2"),
            std::string::npos);
  EXPECT_NE(ErrorOf("t,q:a\n0,1\n0.1,2,3\n").find("traj.csv:3: more than the header's 2"),
            std::string::npos);
  EXPECT_NE(ErrorOf("t,q:a\n0,1\n0.1,abc\n").find("traj.csv:3: field 2 ('q:a') is 'abc'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("t,q:a\n0,1\n\n0.1,2\n").find("traj.csv:3: empty line"), std::string::npos);
  EXPECT_NE(ErrorOf("t,q:a\n0,\n").find("traj.csv:2: field 2"), std::string::npos);
  EXPECT_NE(ErrorOf("t,\"q:a\n").find("unterminated quote"), std::string::npos);
}

TEST(TrajectoryCsvTest, MissingFileIsAnInputErrorNamingIt) {
  try {
    ReadTrajectoryCsv("/nonexistent-gesim/trajectory.csv");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-gesim/trajectory.csv"), std::string::npos);
  }
}

}  // namespace
}  // namespace gesim::output
