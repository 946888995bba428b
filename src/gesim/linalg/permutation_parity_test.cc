#include "gesim/linalg/permutation_parity.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

namespace gesim::linalg {
namespace {

TEST(PermutationParity, SmallClosedForms) {
  std::vector<char> scratch(4);
  const int identity[] = {0, 1, 2, 3};
  const int swap[] = {1, 0, 2, 3};
  const int three_cycle[] = {1, 2, 0, 3};
  const int two_swaps[] = {1, 0, 3, 2};
  const int four_cycle[] = {1, 2, 3, 0};
  EXPECT_EQ(PermutationParity(identity, 4, scratch.data()), 1);
  EXPECT_EQ(PermutationParity(swap, 4, scratch.data()), -1);
  EXPECT_EQ(PermutationParity(three_cycle, 4, scratch.data()), 1);
  EXPECT_EQ(PermutationParity(two_swaps, 4, scratch.data()), 1);
  EXPECT_EQ(PermutationParity(four_cycle, 4, scratch.data()), -1);
  EXPECT_EQ(PermutationParity(identity, 0, scratch.data()), 1);
}

TEST(PermutationParity, AgreesWithThePermutationMatrixDeterminant) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + trial % 9;
    std::vector<int> p(n);
    std::iota(p.begin(), p.end(), 0);
    std::shuffle(p.begin(), p.end(), rng);
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) m(i, p[i]) = 1.0;
    std::vector<char> scratch(n);
    EXPECT_EQ(PermutationParity(p.data(), n, scratch.data()), m.determinant() > 0 ? 1 : -1);
  }
}

}  // namespace
}  // namespace gesim::linalg
