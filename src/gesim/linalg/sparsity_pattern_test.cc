#include "gesim/linalg/sparsity_pattern.h"

#include <gtest/gtest.h>

#include <vector>

#include "gesim/linalg/linear_solver.h"

namespace gesim::linalg {
namespace {

TEST(SparsityPattern, DenseHasEveryEntryInColumnOrder) {
  const SparsityPattern p = SparsityPattern::Dense(4);
  EXPECT_EQ(p.rows, 4);
  EXPECT_EQ(p.cols, 4);
  EXPECT_EQ(p.nonzeros(), 16);
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) EXPECT_EQ(p.Find(i, j), 4 * j + i);
  }
}

TEST(SparsityPattern, FindLocatesStoredEntriesAndRejectsOthers) {
  // [x . x]
  // [. x .]
  // [x x .]
  SparsityPattern p;
  p.rows = p.cols = 3;
  p.column_starts = {0, 2, 4, 5};
  p.row_indices = {0, 2, 1, 2, 0};
  EXPECT_EQ(p.nonzeros(), 5);
  EXPECT_EQ(p.Find(0, 0), 0);
  EXPECT_EQ(p.Find(2, 0), 1);
  EXPECT_EQ(p.Find(1, 1), 2);
  EXPECT_EQ(p.Find(2, 1), 3);
  EXPECT_EQ(p.Find(0, 2), 4);
  EXPECT_EQ(p.Find(1, 0), -1);
  EXPECT_EQ(p.Find(0, 1), -1);
  EXPECT_EQ(p.Find(2, 2), -1);
  EXPECT_EQ(p.Find(3, 0), -1);
  EXPECT_EQ(p.Find(0, -1), -1);
}

TEST(SparsityPattern, EmptyPatternHasNoEntries) {
  const SparsityPattern p;
  EXPECT_EQ(p.nonzeros(), 0);
  EXPECT_EQ(p.Find(0, 0), -1);
}

TEST(SparsityPatternTest, DenseOffsetsAreColumnMajorAndValidated) {
  SparsityPattern p;  // [x . ; x x]: (0,0), (1,0), (1,1)
  p.rows = p.cols = 2;
  p.column_starts = {0, 2, 3};
  p.row_indices = {0, 1, 1};
  EXPECT_EQ(p.DenseOffsets("test"), (std::vector<int>{0, 1, 3}));
  SparsityPattern wide = p;
  wide.cols = 3;
  EXPECT_THROW(wide.DenseOffsets("test"), DimensionError);
  SparsityPattern bad = p;
  bad.row_indices[2] = 5;
  EXPECT_THROW(bad.DenseOffsets("test"), DimensionError);
}

}  // namespace
}  // namespace gesim::linalg
