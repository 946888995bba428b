#include "gesim/exec/mechanism_workload.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/kinematics/test_models.h"
#include "gesim/linalg/backend_registry.h"
#include "gesim/mechanisms/mechanisms.h"

namespace gesim::exec {
namespace {

TEST(MechanismWorkload, StewartGroupNodesDescribeTheStar) {
  const kinematics::System system =
      kinematics::System::Compile(mechanisms::MakeMechanism("stewart"));
  const std::vector<GroupNode> nodes = GroupNodes(system);
  ASSERT_EQ(nodes.size(), 7u);
  EXPECT_TRUE(nodes[0].terminal);
  EXPECT_EQ(nodes[0].level, 0);
  EXPECT_EQ(nodes[0].size, 12);  // dimT of the paper: P, u, v, w
  for (std::size_t g = 1; g < nodes.size(); ++g) {
    EXPECT_FALSE(nodes[g].terminal);
    EXPECT_EQ(nodes[g].level, 1);
    EXPECT_EQ(nodes[g].size, 15) << nodes[g].name;  // dimSG: B, D, c, n, m
    EXPECT_EQ(nodes[g].predecessors, std::vector<int>{0});
  }
  for (std::size_t g = 0; g < nodes.size(); ++g) {
    // The percentage of zeros of the Jacobian's own pattern.
    const int nnz = kinematics::JacobianPattern(system, static_cast<int>(g)).nonzeros();
    const double n = nodes[g].size;
    EXPECT_NEAR(nodes[g].sparsity, 100.0 * (n * n - nnz) / (n * n), 0.5) << nodes[g].name;
    EXPECT_GT(nodes[g].sparsity, 0);
    EXPECT_LT(nodes[g].sparsity, 100);
    EXPECT_EQ(nodes[g].name, system.groups()[g].name);
  }
}

TEST(MechanismWorkload, StepCountIsTheSimulations) {
  const kinematics::System system =
      kinematics::System::Compile(mechanisms::MakeMechanism("stewart"));
  MechanismWorkload w(system);
  const kinematics::Simulation sim(system);
  EXPECT_EQ(w.step_count(), sim.step_count());
  EXPECT_EQ(w.name(), system.name());
}

TEST(MechanismWorkload, PrepareRefusesAWrongBackendList) {
  const kinematics::System system =
      kinematics::System::Compile(mechanisms::MakeMechanism("stewart"));
  MechanismWorkload w(system);
  EXPECT_THROW(w.Prepare({"dense-small"}, 1, {}), InputError);
  EXPECT_THROW(w.Prepare(std::vector<std::string>(7, "no-such-lib"), 1, {}),
               linalg::UnknownBackendError);
  EXPECT_THROW(w.Initialise(), std::logic_error);  // nothing was prepared
  w.Prepare(std::vector<std::string>(7, "dense-small"), 1, {});
  EXPECT_EQ(w.solver_names(), std::vector<std::string>(7, "dense-small"));
}

// Driven by hand level by level (legs last to first), the workload equals Simulation::Step().
TEST(MechanismWorkload, LevelByLevelEqualsStep) {
  model::Model model = mechanisms::MakeMechanism("stewart");
  model.settings.t_end = 0.05;
  const kinematics::System system = kinematics::System::Compile(model);
  kinematics::Simulation reference(system);
  ASSERT_TRUE(reference.Initialise().ok());
  MechanismWorkload w(system);
  w.Prepare(std::vector<std::string>(7, "dense-small"), 1, {});
  ASSERT_TRUE(w.Initialise());
  EXPECT_EQ(w.State().size(), 3 * system.coordinates().size());
  RoutineTimes times;
  for (int k = 0; k < w.step_count(); ++k) {
    ASSERT_TRUE(reference.Step().ok());
    w.BeginStep();
    ASSERT_TRUE(w.SolveGroup(0, &times));
    for (int g = 6; g >= 1; --g) ASSERT_TRUE(w.SolveGroup(g, nullptr));
    ASSERT_TRUE(w.EndStep());
  }
  std::vector<double> expected(reference.positions().begin(), reference.positions().end());
  expected.insert(expected.end(), reference.velocities().begin(), reference.velocities().end());
  expected.insert(expected.end(), reference.accelerations().begin(),
                  reference.accelerations().end());
  EXPECT_EQ(w.State(), expected);
  EXPECT_EQ(times.calls[static_cast<int>(Routine::kFactorisation)] >= w.step_count(), true);
  EXPECT_TRUE(w.failure().ok());
  EXPECT_EQ(w.FailureMessage(), "");
}

TEST(MechanismWorkload, AFailedAssemblyIsReported) {
  // C on the unit circle with C.x = 1: singular at t = 0.
  const kinematics::System system = kinematics::System::Compile(kinematics::testing::CircleDriven(
      kinematics::testing::Linear(1.0, 0.0), {1.0, 0.0}, 1.0, 0.01));
  MechanismWorkload w(system);
  w.Prepare({"dense-small"}, 1, {});
  EXPECT_FALSE(w.Initialise());
  EXPECT_NE(w.FailureMessage().find("singular"), std::string::npos) << w.FailureMessage();
  EXPECT_EQ(w.failure().failure, kinematics::StepStatus::Failure::kSingularJacobian);
}

TEST(MechanismWorkload, ABranchFlipIsReportedByEndStep) {
  // C.x = cos(t + pi/4): the solution crosses y = 0 at t = 3 pi / 4, the step after (t = 2.36)
  // reports the flip. (Starting away from the dead point, where the Jacobian is singular.)
  const kinematics::System system = kinematics::System::Compile(kinematics::testing::CircleDriven(
      kinematics::testing::Harmonic(0.0, 1.0, 1.0, 3.0 * M_PI / 4.0), {0.7, 0.7}, 4.0, 0.01));
  MechanismWorkload w(system);
  w.Prepare({"dense-small"}, 1, {});
  ASSERT_TRUE(w.Initialise());
  int step = 0;
  bool ended = true;
  while (ended && step < w.step_count()) {
    ++step;
    w.BeginStep();
    ASSERT_TRUE(w.SolveGroup(0, nullptr));  // the step itself has a solution
    ended = w.EndStep();
  }
  EXPECT_FALSE(ended);
  EXPECT_EQ(step, 236);
  EXPECT_EQ(w.failure().failure, kinematics::StepStatus::Failure::kBranchFlip);
  EXPECT_NE(w.FailureMessage().find("branch"), std::string::npos) << w.FailureMessage();
  // Initialise forgets it.
  ASSERT_TRUE(w.Initialise());
  EXPECT_EQ(w.FailureMessage(), "");
}

}  // namespace
}  // namespace gesim::exec
