// Every registered linear-algebra backend against dense-small on the built-in mechanisms: the
// backend only changes how each group's Newton and rate systems are solved, so positions,
// velocities and accelerations must agree to rounding over a run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"
#include "gesim/linalg/backend_registry.h"
#include "gesim/mechanisms/mechanisms.h"

namespace gesim::kinematics {
namespace {

constexpr int kSteps = 100;
constexpr double kRelative = 1e-12;

// The backends that can run here: those on the CPU (a GPU backend needs a device).
std::vector<std::string> CpuBackends() {
  std::vector<std::string> names;
  for (const auto& b : linalg::BackendRegistry::Instance().backends()) {
    if (std::find(b.devices.begin(), b.devices.end(), "cpu") != b.devices.end()) {
      names.push_back(b.name);
    }
  }
  return names;
}

// Every group on `backend`; records the solver name each group got.
SolverFactory Every(const std::string& backend, std::vector<std::string>* made = nullptr) {
  return [backend, made](const GroupInfo&, const linalg::SparsityPattern&) {
    auto solver = linalg::BackendRegistry::Instance().Create(backend);
    if (made != nullptr) made->push_back(solver->name());
    return solver;
  };
}

// ||x - ref||_inf <= kRelative * ||ref||_inf (norm-wise: entries that are zero in exact
// arithmetic carry rounding of the size of the others).
void ExpectClose(std::span<const double> x, std::span<const double> ref, const char* what,
                 int step) {
  ASSERT_EQ(x.size(), ref.size());
  double scale = 0.0, diff = 0.0;
  std::size_t worst = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    scale = std::max(scale, std::abs(ref[i]));
    if (std::abs(x[i] - ref[i]) > diff) {
      diff = std::abs(x[i] - ref[i]);
      worst = i;
    }
  }
  ASSERT_LE(diff, kRelative * scale)
      << what << " at step " << step << ", coordinate " << worst << ": " << x[worst] << " vs "
      << ref[worst] << " (scale " << scale << ")";
}

void ExpectSameAsDenseSmall(const std::string& mechanism,
                            const std::map<std::string, std::string>& parameters) {
  const System system = System::Compile(mechanisms::MakeMechanism(mechanism, parameters));
  Simulation reference(system, Every("dense-small"));
  ASSERT_TRUE(reference.Initialise().ok());
  std::vector<std::vector<double>> q, v, a;
  for (int k = 0; k <= kSteps; ++k) {
    if (k > 0) {
      const StepStatus st = reference.Step();
      ASSERT_TRUE(st.ok()) << st.Describe(system);
    }
    q.emplace_back(reference.positions().begin(), reference.positions().end());
    v.emplace_back(reference.velocities().begin(), reference.velocities().end());
    a.emplace_back(reference.accelerations().begin(), reference.accelerations().end());
  }
  // The motion really moves: a comparison of constants would prove little.
  double moved = 0.0;
  for (std::size_t i = 0; i < q.front().size(); ++i) {
    moved = std::max(moved,
                     std::abs(q.back()[i] - q.front()[i]) + std::abs(a.back()[i] - a.front()[i]));
  }
  ASSERT_GT(moved, 1e-3);

  const std::vector<std::string> backends = CpuBackends();
  ASSERT_GE(backends.size(), 1u);
  for (const auto& backend : backends) {
    SCOPED_TRACE(mechanism + " on " + backend);
    std::vector<std::string> made;
    Simulation sim(system, Every(backend, &made));
    ASSERT_EQ(made, std::vector<std::string>(system.groups().size(), backend));
    StepStatus st = sim.Initialise();
    ASSERT_TRUE(st.ok()) << st.Describe(system);
    for (int k = 0; k <= kSteps; ++k) {
      if (k > 0) {
        st = sim.Step();
        ASSERT_TRUE(st.ok()) << st.Describe(system);
      }
      const auto i = static_cast<std::size_t>(k);
      ExpectClose(sim.positions(), q[i], "positions", k);
      ExpectClose(sim.velocities(), v[i], "velocities", k);
      ExpectClose(sim.accelerations(), a[i], "accelerations", k);
    }
    for (const auto& gs : sim.group_stats()) EXPECT_EQ(gs.failures, 0);
  }
}

TEST(SimulationBackends, StewartPoseAgreesWithDenseSmall) { ExpectSameAsDenseSmall("stewart", {}); }

TEST(SimulationBackends, StewartDriveLegsAgreesWithDenseSmall) {
  ExpectSameAsDenseSmall("stewart", {{"drive", "legs"}});
}

TEST(SimulationBackends, FourBarAgreesWithDenseSmall) { ExpectSameAsDenseSmall("four-bar", {}); }

// The coupled Stewart group (forward kinematics: one group of 102 unknowns) on each sparse
// backend, whatever executor later drives it: the pattern it gets is the group's own and sparse,
// and the run keeps the constraints satisfied.
TEST(SimulationBackends, SparseBackendSolvesTheCoupledStewartGroup) {
  const System system = System::Compile(mechanisms::MakeMechanism("stewart", {{"drive", "legs"}}));
  ASSERT_EQ(system.groups().size(), 1u);
  ASSERT_EQ(system.groups()[0].unknowns.size(), 102u);
  int sparse = 0;
  for (const auto& b : linalg::BackendRegistry::Instance().backends()) {
    if (b.kind != linalg::BackendKind::kSparse) continue;
    if (std::find(b.devices.begin(), b.devices.end(), "cpu") == b.devices.end()) continue;
    SCOPED_TRACE(b.name);
    ++sparse;
    int n = 0, nonzeros = 0;
    std::string made;
    Simulation sim(system, [&](const GroupInfo&, const linalg::SparsityPattern& pattern) {
      n = pattern.cols;
      nonzeros = pattern.nonzeros();
      auto solver = linalg::BackendRegistry::Instance().Create(b.name);
      made = solver->name();
      return solver;
    });
    EXPECT_EQ(made, b.name);
    EXPECT_EQ(n, 102);
    EXPECT_LT(nonzeros, 102 * 102 / 10);  // a sparse Jacobian: under 10 % filled
    StepStatus st = sim.Initialise();
    ASSERT_TRUE(st.ok()) << st.Describe(system);
    for (int k = 1; k <= kSteps; ++k) {
      st = sim.Step();
      ASSERT_TRUE(st.ok()) << st.Describe(system);
      ASSERT_LE(sim.ConstraintResidual(), 1e-8);
    }
    EXPECT_LE(sim.group_stats()[0].max_residual, 1e-8);
  }
#if defined(GESIM_HAVE_KLU) || defined(GESIM_HAVE_UMFPACK)
  EXPECT_GE(sparse, 1);
#else
  if (sparse == 0) GTEST_SKIP() << "no sparse backend in this build";
#endif
}

}  // namespace
}  // namespace gesim::kinematics
