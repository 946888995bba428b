#include "gesim/output/trajectory_table.h"

#include <gtest/gtest.h>

namespace gesim::output {
namespace {

TEST(TrajectoryTableTest, FindsColumnsByName) {
  TrajectoryTable table;
  table.names = {"t", "q:B.x", "v:B.x"};
  table.columns = {{0.0, 1.0}, {2.0, 3.0}, {4.0, 5.0}};
  EXPECT_EQ(table.Find("t"), 0);
  EXPECT_EQ(table.Find("v:B.x"), 2);
  EXPECT_EQ(table.Find("B.x"), -1);
  EXPECT_EQ(table.rows(), 2u);
  EXPECT_EQ(TrajectoryTable{}.rows(), 0u);
}

}  // namespace
}  // namespace gesim::output
