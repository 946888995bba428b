// sparse-umfpack: SuiteSparse UMFPACK (multifrontal LU on BLAS), for large sparse groups (the
// paper's PARDISO role; its threads are the BLAS's, so with Debian's reference BLAS it is
// sequential). Analyse runs umfpack_di_symbolic once on the pattern; every Factorise reuses that
// symbolic analysis in umfpack_di_numeric (which allocates the numeric object: UMFPACK has no
// in-place refactorisation). Solve uses umfpack_di_wsolve with workspace allocated in Analyse,
// with UMFPACK's default iterative refinement. Singular: UMFPACK's rcond estimate
// min |u_kk| / max |u_kk| <= n eps (the same test as sparse-klu's).
#ifndef GESIM_LINALG_UMFPACK_SOLVER_H_
#define GESIM_LINALG_UMFPACK_SOLVER_H_

#include <string>
#include <vector>

#include "gesim/linalg/linear_solver.h"

namespace gesim::linalg {

class UmfpackSolver final : public LinearSolver {
 public:
  UmfpackSolver();
  ~UmfpackSolver() override;
  UmfpackSolver(const UmfpackSolver&) = delete;
  UmfpackSolver& operator=(const UmfpackSolver&) = delete;

  std::string name() const override { return "sparse-umfpack"; }
  void Analyse(const SparsityPattern& pattern) override;
  void Factorise(std::span<const double> values) override;
  void Solve(std::span<double> rhs, int count = 1) const override;
  int DeterminantSign() const override { return det_sign_; }

  // Symbolic analyses since construction (one per Analyse: Factorise never redoes it).
  long symbolic_analyses() const { return symbolic_count_; }

  // "UMFPACK 5.7.9 (SuiteSparse 5.12.0)": the SuiteSparse version is read from the library.
  static std::string LibraryVersion();

 private:
  void FreeNumeric();
  void FreeSymbolic();
  [[noreturn]] void ThrowSingular(double rcond);

  int n_ = 0;
  std::vector<int> column_starts_, row_indices_;
  std::vector<double> values_;  // the factorised values, for iterative refinement in Solve
  std::vector<double> control_, info_;
  void* symbolic_ = nullptr;
  void* numeric_ = nullptr;
  mutable std::vector<double> info_solve_, b_, w_;
  mutable std::vector<int> wi_;
  int det_sign_ = 1;
  bool factorised_ = false;
  long symbolic_count_ = 0;
};

}  // namespace gesim::linalg

#endif  // GESIM_LINALG_UMFPACK_SOLVER_H_
