#include "gesim/output/column_extremes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace gesim::output {
namespace {

// Row by row, the same numbers as the minimum and maximum over the whole column at the end.
TEST(ColumnExtremesTest, EqualsTheExtremesOfTheWholeColumn) {
  const std::vector<std::string> names = {"t", "q:a", "q:b", "v:a"};
  ColumnExtremes extremes(names, {"q:b", "q:a"});
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 3.0);
  std::vector<double> a, b;
  for (int r = 0; r < 500; ++r) {
    const std::vector<double> row = {r * 0.01, normal(rng), normal(rng), normal(rng)};
    a.push_back(row[1]);
    b.push_back(row[2]);
    extremes.Observe(row);
  }
  ASSERT_EQ(extremes.extremes().size(), 2u);
  EXPECT_EQ(extremes.extremes()[0].min, *std::min_element(b.begin(), b.end()));
  EXPECT_EQ(extremes.extremes()[0].max, *std::max_element(b.begin(), b.end()));
  EXPECT_EQ(extremes.extremes()[0].final, b.back());
  EXPECT_EQ(extremes.extremes()[1].min, *std::min_element(a.begin(), a.end()));
  EXPECT_EQ(extremes.extremes()[1].max, *std::max_element(a.begin(), a.end()));
  EXPECT_EQ(extremes.extremes()[1].final, a.back());
  EXPECT_EQ(extremes.rows(), 500);
}

TEST(ColumnExtremesTest, AColumnTheTrajectoryLacksStaysNotAvailable) {
  ColumnExtremes extremes({"t", "q:a"}, {"q:missing", "q:a"});
  extremes.Observe(std::vector<double>{0.0, 2.0});
  extremes.Observe(std::vector<double>{0.1, -1.0});
  EXPECT_TRUE(std::isnan(extremes.extremes()[0].min));
  EXPECT_TRUE(std::isnan(extremes.extremes()[0].final));
  EXPECT_EQ(extremes.extremes()[1].min, -1.0);
  EXPECT_EQ(extremes.extremes()[1].max, 2.0);
}

TEST(ColumnExtremesTest, BeforeTheFirstRowNothingIsAvailable) {
  const ColumnExtremes extremes({"t", "q:a"}, {"q:a"});
  EXPECT_TRUE(std::isnan(extremes.extremes()[0].max));
  EXPECT_EQ(extremes.rows(), 0);
}

}  // namespace
}  // namespace gesim::output
