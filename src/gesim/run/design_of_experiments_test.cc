#include "gesim/run/design_of_experiments.h"

#include <gtest/gtest.h>

#include <set>

#include "gesim/core/argument_error.h"

namespace gesim::run {
namespace {

TEST(ParseVariation, ReadsNameRangeAndCount) {
  const Variation v = ParseVariation("l=0.05:0.2:16");
  EXPECT_EQ(v.name, "l");
  EXPECT_EQ(v.from, 0.05);
  EXPECT_EQ(v.to, 0.2);
  EXPECT_EQ(v.count, 16);
  const Variation w = ParseVariation("tEnd=-1e-3:2");
  EXPECT_EQ(w.from, -1e-3);
  EXPECT_EQ(w.count, 0);
}

TEST(ParseVariation, RefusesMalformedTextNamingIt) {
  for (const char* bad : {"l", "=1:2:3", "l=1", "l=1:2:3:4", "l=a:2:3", "l=1:b:3", "l=1:2:0",
                          "l=1:2:2.5", "l=1:2:-1", "l=1:1:3", "l=1:inf:3", "l=:2:3"}) {
    try {
      ParseVariation(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const ArgumentError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(std::string("variation '") + bad + "': ", 0), 0u)
          << e.what();
      EXPECT_EQ(e.reason(), "variation");
    }
  }
  EXPECT_NO_THROW(ParseVariation("l=1:1:1"));  // one value may repeat FROM
}

TEST(GridPoints, EveryCombinationWithTheLastVaryingFastest) {
  const auto points = GridPoints({{"a", 0.0, 1.0, 3}, {"b", 10.0, 20.0, 2}});
  ASSERT_EQ(points.size(), 6u);
  const std::vector<std::vector<double>> expected = {{0, 10},   {0, 20}, {0.5, 10},
                                                     {0.5, 20}, {1, 10}, {1, 20}};
  EXPECT_EQ(points, expected);
}

TEST(GridPoints, EndsAreExactAndOneValueIsFrom) {
  const auto points = GridPoints({{"a", 0.1, 0.7, 7}});
  ASSERT_EQ(points.size(), 7u);
  EXPECT_EQ(points.front()[0], 0.1);
  EXPECT_EQ(points.back()[0], 0.7);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(points[i][0], 0.1 + 0.1 * i, 1e-15);
  EXPECT_EQ(GridPoints({{"a", 3.0, 5.0, 1}}), (std::vector<std::vector<double>>{{3.0}}));
}

TEST(GridPoints, RefusesMissingCountsRepeatsAndHugeGrids) {
  EXPECT_THROW(GridPoints({{"a", 0, 1, 0}}), ArgumentError);
  EXPECT_THROW(GridPoints({{"a", 0, 1, 2}, {"a", 0, 1, 2}}), ArgumentError);
  EXPECT_THROW(GridPoints({{"a", 0, 1, 1000}, {"b", 0, 1, 1000}, {"c", 0, 1, 2}}), ArgumentError);
}

TEST(LatinHypercube, EachStratumOfEachQuantityIsHitExactlyOnce) {
  const std::vector<Variation> vs = {{"a", 0.0, 1.0, 0}, {"b", -5.0, 5.0, 0}, {"c", 2.0, 3.0, 0}};
  for (int n : {1, 2, 7, 50}) {
    const auto points = LatinHypercubePoints(vs, n, 42);
    ASSERT_EQ(points.size(), static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < vs.size(); ++i) {
      std::set<int> strata;
      for (const auto& p : points) {
        EXPECT_GE(p[i], vs[i].from);
        EXPECT_LT(p[i], vs[i].to);
        strata.insert(Stratum(vs[i], n, p[i]));
      }
      EXPECT_EQ(strata.size(), static_cast<std::size_t>(n)) << vs[i].name << " n=" << n;
    }
  }
}

TEST(LatinHypercube, TheSameSeedGivesTheSameSamplesAnotherSeedOthers) {
  const std::vector<Variation> vs = {{"a", 0.0, 1.0, 0}, {"b", 0.0, 1.0, 0}};
  EXPECT_EQ(LatinHypercubePoints(vs, 20, 7), LatinHypercubePoints(vs, 20, 7));
  EXPECT_NE(LatinHypercubePoints(vs, 20, 7), LatinHypercubePoints(vs, 20, 8));
  // The quantities are not permuted alike (else every point would lie on the diagonal).
  const auto points = LatinHypercubePoints(vs, 20, 7);
  int same = 0;
  for (const auto& p : points) same += Stratum(vs[0], 20, p[0]) == Stratum(vs[1], 20, p[1]);
  EXPECT_LT(same, 20);
}

TEST(LatinHypercube, RefusesNoSamplesAndTooMany) {
  EXPECT_THROW(LatinHypercubePoints({{"a", 0, 1, 0}}, 0, 1), ArgumentError);
  // Above a grid's limit too: refused before anything is allocated, not std::bad_alloc.
  EXPECT_THROW(LatinHypercubePoints({{"a", 0, 1, 0}}, static_cast<int>(kMaxDesignPoints) + 1, 1),
               ArgumentError);
  EXPECT_THROW(LatinHypercubePoints({{"a", 0, 1, 0}}, 2147483647, 1), ArgumentError);
}

TEST(Design, ParsesItsNames) {
  EXPECT_EQ(ParseDesign("grid"), Design::kGrid);
  EXPECT_EQ(ParseDesign("lhs"), Design::kLatinHypercube);
  EXPECT_FALSE(ParseDesign("random"));
  EXPECT_STREQ(ToString(Design::kLatinHypercube), "lhs");
}

}  // namespace
}  // namespace gesim::run
