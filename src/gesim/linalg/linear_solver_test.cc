#include "gesim/linalg/linear_solver.h"

#include <gtest/gtest.h>

#include <string>

namespace gesim::linalg {
namespace {

TEST(SingularMatrixError, CarriesPivotAndRcondAndSaysSo) {
  const SingularMatrixError e(3, 1.5e-17);
  EXPECT_EQ(e.pivot(), 3);
  EXPECT_DOUBLE_EQ(e.rcond(), 1.5e-17);
  const std::string what = e.what();
  EXPECT_NE(what.find("column 3"), std::string::npos) << what;
  EXPECT_NE(what.find("1.5e-17"), std::string::npos) << what;
  // It is a numerical error (exit code 1 in the applications).
  const NumericalError& base = e;
  EXPECT_STREQ(base.what(), e.what());
}

}  // namespace
}  // namespace gesim::linalg
