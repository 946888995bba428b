#include "gesim/linalg/auto_solver.h"

#include <gtest/gtest.h>

#include <chrono>
#include <set>
#include <thread>
#include <vector>

#include "gesim/linalg/backend_registry.h"
#include "gesim/linalg/dense_lu.h"
#include "gesim/linalg/linalg_test_support.h"

namespace gesim::linalg {
namespace {

using testing::FromColumns;
using testing::Multiply;
using testing::ToDense;

// dense-small that takes `delay` longer per factorisation, or refuses every matrix.
class SlowLu final : public LinearSolver {
 public:
  SlowLu(std::string name, std::chrono::microseconds delay, bool refuse = false)
      : name_(std::move(name)), delay_(delay), refuse_(refuse) {}
  std::string name() const override { return name_; }
  void Analyse(const SparsityPattern& p) override { lu_.Analyse(p); }
  void Factorise(std::span<const double> v) override {
    if (refuse_) throw SingularMatrixError(0, 0.0);
    std::this_thread::sleep_for(delay_);
    lu_.Factorise(v);
  }
  void Solve(std::span<double> rhs, int count) const override { lu_.Solve(rhs, count); }
  int DeterminantSign() const override { return lu_.DeterminantSign(); }

 private:
  std::string name_;
  std::chrono::microseconds delay_;
  bool refuse_;
  DenseLu lu_;
};

AutoCandidate Slow(const std::string& name, int delay_us, bool refuse = false) {
  return {name, [=] {
            return std::make_unique<SlowLu>(name, std::chrono::microseconds(delay_us), refuse);
          }};
}
AutoCandidate DenseSmall() {
  return {"dense-small", [] { return std::make_unique<DenseLu>(); }};
}

// A tridiagonal n x n pattern with a diagonally dominant matrix (values in CSC order).
SparsityPattern Tridiagonal(int n, std::vector<double>* values) {
  std::vector<std::set<int>> columns(n);
  for (int j = 0; j < n; ++j) {
    for (int i = std::max(0, j - 1); i <= std::min(n - 1, j + 1); ++i) columns[j].insert(i);
  }
  SparsityPattern p = FromColumns(n, columns);
  values->clear();
  for (int j = 0; j < n; ++j) {
    for (int k = p.column_starts[j]; k < p.column_starts[j + 1]; ++k) {
      values->push_back(p.row_indices[k] == j ? 4.0 + 0.01 * j : -1.0 - 0.001 * k);
    }
  }
  return p;
}

TEST(AutoSolver, SmallGroupTakesDenseSmallWithoutCalibration) {
  // [[2, 1], [1, 3]] x = [3, 5]: x = (4/5, 7/5).
  const SparsityPattern p = FromColumns(2, {{0, 1}, {0, 1}});
  AutoSolver solver({DenseSmall(), Slow("never", 0, /*refuse=*/true)});
  solver.Analyse(p);
  EXPECT_EQ(solver.decision().reason, "small");
  EXPECT_EQ(solver.decision().backend, "dense-small");
  EXPECT_TRUE(solver.decision().candidates.empty());
  const std::vector<double> v = {2.0, 1.0, 1.0, 3.0};
  solver.Factorise(v);  // the refusing candidate is never asked
  std::vector<double> b = {3.0, 5.0};
  solver.Solve(b);
  EXPECT_NEAR(b[0], 0.8, 1e-15);
  EXPECT_NEAR(b[1], 1.4, 1e-15);
  EXPECT_EQ(solver.DeterminantSign(), 1);
}

TEST(AutoSolver, CalibrationKeepsTheFastestAndSkipsARefusingCandidate) {
  std::vector<double> v;
  const SparsityPattern p = Tridiagonal(AutoSolver::kSmallSize + 8, &v);
  AutoSolver solver({Slow("dense-small", 3000), Slow("refuses", 0, true), Slow("quick", 0)});
  solver.Analyse(p);
  EXPECT_EQ(solver.name(), "auto");  // nothing chosen before the first values
  solver.Factorise(v);
  const BackendDecision& d = solver.decision();
  EXPECT_EQ(d.reason, "calibrated");
  EXPECT_EQ(d.backend, "quick");
  EXPECT_EQ(solver.name(), "quick");
  ASSERT_EQ(d.candidates.size(), 3u);
  EXPECT_FALSE(d.candidates[0].failed);
  EXPECT_GE(d.candidates[0].solve_seconds, 3e-3);
  EXPECT_GE(d.candidates[0].repetitions, 1);
  EXPECT_TRUE(d.candidates[1].failed);
  EXPECT_LT(d.candidates[2].solve_seconds, d.candidates[0].solve_seconds);
  EXPECT_GE(d.calibration_seconds, d.candidates[0].solve_seconds);
  // The budget bounds the calibration: the slow candidate stops repeating once its share is
  // spent (3 ms x 5 repetitions would be 15 ms against a share of budget / 3).
  EXPECT_LT(d.candidates[0].repetitions, AutoSolver::kRepetitions);

  // The chosen backend solves: A x = A 1 gives x = 1.
  const std::vector<double> ones(p.rows, 1.0);
  std::vector<double> b = Multiply(p, v, ones.data());
  solver.Solve(b);
  for (double x : b) EXPECT_NEAR(x, 1.0, 1e-13);
}

TEST(AutoSolver, SingularFirstJacobianThrowsAndDenseSmallStays) {
  std::vector<double> v;
  const SparsityPattern p = Tridiagonal(AutoSolver::kSmallSize + 4, &v);
  AutoSolver solver({DenseSmall(), Slow("other", 0)});
  solver.Analyse(p);
  const std::vector<double> zero(v.size(), 0.0);
  EXPECT_THROW(solver.Factorise(zero), SingularMatrixError);
  EXPECT_EQ(solver.name(), "dense-small");
  EXPECT_EQ(solver.decision().reason, "fallback");
  ASSERT_EQ(solver.decision().candidates.size(), 2u);
  EXPECT_TRUE(solver.decision().candidates[0].failed && solver.decision().candidates[1].failed);
  solver.Factorise(v);  // no second calibration: the decision stays
  EXPECT_EQ(solver.decision().reason, "fallback");
  const std::vector<double> ones(p.rows, 1.0);
  std::vector<double> b = Multiply(p, v, ones.data());
  solver.Solve(b);
  for (double x : b) EXPECT_NEAR(x, 1.0, 1e-13);
}

TEST(AutoSolver, RegistryAutoPicksASparseBackendForALargeSparseGroup) {
  const BackendRegistry& registry = BackendRegistry::Instance();
  bool sparse = false;
  for (const auto& b : registry.backends()) sparse = sparse || b.kind == BackendKind::kSparse;
  if (!sparse) GTEST_SKIP() << "no sparse backend in this build";
  // "auto" is found by name but not listed among the backends (not swept, not in `backends`).
  ASSERT_NE(registry.Find(kAutoBackend), nullptr);
  for (const auto& b : registry.backends()) EXPECT_NE(b.name, kAutoBackend);

  // 102 unknowns, 3 per column: dense LU costs ~n^3/3 flops, a sparse one ~n.
  std::vector<double> v;
  const SparsityPattern p = Tridiagonal(102, &v);
  const std::unique_ptr<LinearSolver> solver = registry.Create(kAutoBackend);
  solver->Analyse(p);
  solver->Factorise(v);
  const auto* chosen = dynamic_cast<const AutoSolver*>(solver.get());
  ASSERT_NE(chosen, nullptr);
  EXPECT_EQ(chosen->decision().reason, "calibrated");
  EXPECT_EQ(registry.Get(chosen->decision().backend).kind, BackendKind::kSparse)
      << chosen->decision().backend;
  EXPECT_GE(chosen->decision().candidates.size(), 2u);
  EXPECT_EQ(chosen->decision().candidates.front().backend, "dense-small");

  // Against Eigen's dense LU on the same matrix.
  std::vector<double> b(p.rows);
  for (int i = 0; i < p.rows; ++i) b[i] = 1.0 + i % 5;
  const Eigen::VectorXd expected =
      ToDense(p, v).partialPivLu().solve(Eigen::Map<Eigen::VectorXd>(b.data(), p.rows));
  solver->Solve(b);
  for (int i = 0; i < p.rows; ++i) EXPECT_NEAR(b[i], expected[i], 1e-12);
}

TEST(AutoSolver, RefusesNoCandidates) { EXPECT_THROW(AutoSolver({}), InputError); }

}  // namespace
}  // namespace gesim::linalg
