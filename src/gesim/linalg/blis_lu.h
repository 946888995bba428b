// dense-blis: blocked right-looking LU with partial pivoting written on BLIS's typed API
// (bli_dtrsm_ex, bli_dgemm_ex), for large dense groups. Every BLIS call gets this solver's own
// runtime object (rntm_t) with SetThreads threads, so the threads of one call are real even when
// the call is made from inside an OpenMP parallel region (nested parallelism: E explicit threads
// each running a call with I implicit threads). Reference LAPACK over a BLAS, and OpenBLAS's
// OpenMP build, run such nested calls on one thread; this backend exists to avoid that trap.
// Singular: a pivot with |u_kk| <= n eps ||A||_1 (as dense-small and dense-lapack); the error
// carries a Hager/Higham estimate of rcond in the 1-norm (0 for an exact zero pivot).
#ifndef GESIM_LINALG_BLIS_LU_H_
#define GESIM_LINALG_BLIS_LU_H_

#include <string>
#include <vector>

#include "gesim/linalg/linear_solver.h"

namespace gesim::linalg {

class BlisLu final : public LinearSolver {
 public:
  std::string name() const override { return "dense-blis"; }
  void Analyse(const SparsityPattern& pattern) override;
  void Factorise(std::span<const double> values) override;
  void Solve(std::span<double> rhs, int count = 1) const override;
  int DeterminantSign() const override { return det_sign_; }
  // Threads inside each Factorise and Solve (values < 1 mean 1).
  void SetThreads(int threads) override { threads_ = threads < 1 ? 1 : threads; }
  int threads() const { return threads_; }

  // "BLIS 0.9.0 (OpenMP)".
  static std::string LibraryVersion();

  // Column block of the right-looking factorisation; panels narrower than this are factorised
  // recursively (left half, swaps, trsm, gemm, right half) down to kBaseWidth columns.
  static constexpr int kBlock = 128;
  static constexpr int kBaseWidth = 8;

 private:
  void FactorPanel(int k, int width);  // rows k..n-1, columns k..k+width-1
  void SwapRows(int col_begin, int col_end, int k_begin, int k_end);
  void SolveInPlace(double* x, bool transpose) const;  // sequential, for the rcond estimate
  double EstimateRcond(double norm1);

  int n_ = 0;
  int threads_ = 1;
  bool dense_ = false;
  std::vector<int> scatter_;
  std::vector<double> lu_;    // n x n column-major: L (unit, below) and U
  std::vector<int> ipiv_;     // 0-based: row k was swapped with row ipiv_[k] >= k
  std::vector<double> work_;  // 2n: the rcond estimate
  int det_sign_ = 1;
  int zero_pivot_ = -1;  // first column whose candidate pivots were all exactly zero
  bool factorised_ = false;
};

}  // namespace gesim::linalg

#endif  // GESIM_LINALG_BLIS_LU_H_
