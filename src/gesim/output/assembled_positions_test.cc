#include "gesim/output/assembled_positions.h"

#include <gtest/gtest.h>

#include <cmath>

#include "gesim/output/testing_models.h"

namespace gesim::output {
namespace {

TEST(AssembledPositionsTest, TheGuessMovesOntoTheCircle) {
  // B guessed at (0.6, 0.9); |B| = 1 with B.x = 0.6 at t = 0 puts it at (0.6, 0.8).
  std::string error;
  const auto p = AssembledPositions(testing::SlidingCircle(), &error);
  ASSERT_TRUE(p.has_value()) << error;
  ASSERT_EQ(p->points.size(), 2u);
  EXPECT_EQ(p->points[0], (model::Vec3{0, 0, 0}));
  EXPECT_NEAR(p->points[1][0], 0.6, 1e-12);
  EXPECT_NEAR(p->points[1][1], 0.8, 1e-12);
  EXPECT_EQ(p->points[1][2], 0.0);
}

TEST(AssembledPositionsTest, AnAssemblyThatCannotSucceedSaysWhere) {
  // B.x = 1.5 at t = 0 is off the unit circle: no configuration exists.
  std::string error;
  EXPECT_FALSE(AssembledPositions(testing::SlidingCircle(1.5), &error).has_value());
  EXPECT_NE(error.find("assembly"), std::string::npos) << error;
}

TEST(AssembledPositionsTest, AModelThatDoesNotCompileGivesItsError) {
  model::Model m = testing::SlidingCircle();
  m.constraints[0].points = {"A", "Z"};  // no point Z
  std::string error;
  EXPECT_FALSE(AssembledPositions(m, &error).has_value());
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace gesim::output
