#include "gesim/mechanisms/testing/trajectory.h"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include "gesim/mechanisms/mechanisms.h"

namespace gesim::mechanisms::testing {
namespace {

// The finite-difference check must notice small errors, or it proves nothing: corrupt one
// velocity or one acceleration of a correct four-bar trajectory by a relative 1e-4.
void CheckCorrupted(bool velocity) {
  const kinematics::System system = kinematics::System::Compile(MakeMechanism("four-bar"));
  Trajectory tr = Record(system);
  const int c = system.FindCoordinate("C.x");
  (velocity ? tr.v : tr.a)[500][c] *= 1.0 + 1e-4;
  ExpectFiniteDifferencesAgree(system, tr);
}

TEST(Trajectory, FiniteDifferencesAcceptTheSolverAndCatchSmallErrors) {
  const kinematics::System system = kinematics::System::Compile(MakeMechanism("four-bar"));
  const Trajectory tr = Record(system);
  ASSERT_EQ(tr.q.size(), 1001u);
  EXPECT_LE(tr.max_residual, 1e-10);
  ExpectFiniteDifferencesAgree(system, tr);
  EXPECT_FATAL_FAILURE(CheckCorrupted(true), "C.x at t = 0.49");
  EXPECT_FATAL_FAILURE(CheckCorrupted(false), "C.x at t = 0.5");
}

}  // namespace
}  // namespace gesim::mechanisms::testing
