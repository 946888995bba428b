// sparse-klu: SuiteSparse KLU, for sequential sparse LU of small and medium groups (the paper's
// MA27 role). Analyse runs klu_analyze once (BTF + AMD ordering). The first Factorise runs
// klu_factor, which chooses the pivot order; later ones run klu_refactor with that order, which
// neither searches nor allocates, and check it: when the refactorisation hits a zero pivot, its
// reciprocal pivot growth (klu_rgrowth) falls below kRefactorGrowthRatio times that of the last
// full factorisation, or its crude rcond (klu_rcond) says singular, the values are factorised
// again with klu_factor (new pivot order). Singular: min |u_kk| <= n eps max |u_kk| of the row
// scaled matrix (as dense-small's n eps ||A||).
#ifndef GESIM_LINALG_KLU_SOLVER_H_
#define GESIM_LINALG_KLU_SOLVER_H_

#include <string>
#include <vector>

#include "gesim/linalg/linear_solver.h"

namespace gesim::linalg {

class KluSolver final : public LinearSolver {
 public:
  static constexpr double kRefactorGrowthRatio = 1e-3;

  KluSolver();
  ~KluSolver() override;
  KluSolver(const KluSolver&) = delete;
  KluSolver& operator=(const KluSolver&) = delete;

  std::string name() const override { return "sparse-klu"; }
  void Analyse(const SparsityPattern& pattern) override;
  void Factorise(std::span<const double> values) override;
  void Solve(std::span<double> rhs, int count = 1) const override;
  int DeterminantSign() const override { return det_sign_; }

  // Counters since Analyse, for tests and benchmarks: full factorisations (klu_factor),
  // accepted refactorisations (klu_refactor), and refactorisations rejected as unstable.
  long full_factorisations() const { return full_; }
  long refactorisations() const { return refactored_; }
  long refactor_fallbacks() const { return fallbacks_; }

  // "KLU 1.3.9 (SuiteSparse 5.12.0)": the SuiteSparse version is read from the library.
  static std::string LibraryVersion();

 private:
  struct Impl;
  void FreeNumeric();
  void FactoriseFull(double* values);  // throws when singular
  bool Refactor(double* values);       // false: unstable, factorise from scratch
  bool Singular(int* pivot) const;     // tiny pivot test on U's diagonal
  [[noreturn]] void ThrowSingular(int pivot);
  void ComputeDeterminantSign();

  Impl* impl_;
  int n_ = 0;
  std::vector<int> column_starts_, row_indices_;  // KLU takes non-const int*
  std::vector<char> visited_;                     // scratch for permutation parities
  double full_rgrowth_ = 0.0;                     // rgrowth of the last full factorisation
  int det_sign_ = 1;
  bool factorised_ = false;
  long full_ = 0, refactored_ = 0, fallbacks_ = 0;
};

}  // namespace gesim::linalg

#endif  // GESIM_LINALG_KLU_SOLVER_H_
