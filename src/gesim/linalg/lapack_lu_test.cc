// LAPACK-specific behaviour; what every backend must do is in backend_conformance_test.cc.
#include "gesim/linalg/lapack_lu.h"

#include <gtest/gtest.h>

#include <vector>

namespace gesim::linalg {
namespace {

TEST(LapackLu, ReportsLapackAndBlasVersions) {
  const std::string version = LapackLu::LibraryVersion();
  EXPECT_EQ(version.rfind("LAPACK 3.", 0), 0u) << version;
  EXPECT_NE(version.find("BLAS: "), std::string::npos) << version;
}

// [[0, 2], [3, 1]] needs a row interchange: det = -6, and x = (1, 1) for b = (2, 4).
TEST(LapackLu, PivotsAndGivesTheDeterminantSign) {
  LapackLu lu;
  lu.Analyse(SparsityPattern::Dense(2));
  lu.Factorise(std::vector<double>{0.0, 3.0, 2.0, 1.0});
  EXPECT_EQ(lu.DeterminantSign(), -1);
  std::vector<double> b{2.0, 4.0};
  lu.Solve(b);
  EXPECT_DOUBLE_EQ(b[0], 1.0);
  EXPECT_DOUBLE_EQ(b[1], 1.0);
}

// The rcond of a nearly singular diagonal matrix diag(1, 1e-20) is 1e-20 in the 1-norm; the
// singularity test fires and reports dgecon's estimate (exact for a diagonal matrix).
TEST(LapackLu, SingularErrorCarriesTheRcondEstimate) {
  LapackLu lu;
  SparsityPattern p;
  p.rows = p.cols = 2;
  p.column_starts = {0, 1, 2};
  p.row_indices = {0, 1};
  lu.Analyse(p);
  try {
    lu.Factorise(std::vector<double>{1.0, 1e-20});
    FAIL() << "no SingularMatrixError";
  } catch (const SingularMatrixError& e) {
    EXPECT_EQ(e.pivot(), 1);
    EXPECT_NEAR(e.rcond(), 1e-20, 1e-30);
  }
}

}  // namespace
}  // namespace gesim::linalg
