// dense-lapack: LAPACK dgetrf/dgetrs (LU with partial pivoting, blocked on level-3 BLAS) on the
// system BLAS, for large dense groups (the paper's LAPACK role). The Fortran symbols are declared
// here, so any LAPACK (Debian's reference liblapack, OpenBLAS, BLIS's) links. Singular: a pivot
// with |u_kk| <= n eps ||A||_1 (as dense-small); the error carries dgecon's rcond estimate.
#ifndef GESIM_LINALG_LAPACK_LU_H_
#define GESIM_LINALG_LAPACK_LU_H_

#include <string>
#include <vector>

#include "gesim/linalg/linear_solver.h"

namespace gesim::linalg {

class LapackLu final : public LinearSolver {
 public:
  std::string name() const override { return "dense-lapack"; }
  void Analyse(const SparsityPattern& pattern) override;
  void Factorise(std::span<const double> values) override;
  void Solve(std::span<double> rhs, int count = 1) const override;
  int DeterminantSign() const override { return det_sign_; }

  // "LAPACK 3.11.0, BLAS: OpenBLAS 0.3.21 ...": LAPACK's version from ilaver, the BLAS vendor
  // from the symbols the loaded BLAS exports (reference BLAS exports none).
  static std::string LibraryVersion();

 private:
  int n_ = 0;
  bool dense_ = false;        // the pattern is full: values are already column-major
  std::vector<int> scatter_;  // dense position of each pattern entry
  std::vector<double> lu_;    // n x n column-major, dgetrf's output
  std::vector<int> ipiv_;     // 1-based row interchanges
  std::vector<double> work_;  // dgecon: 4n
  std::vector<int> iwork_;    // dgecon: n
  int det_sign_ = 1;
  bool factorised_ = false;
};

}  // namespace gesim::linalg

#endif  // GESIM_LINALG_LAPACK_LU_H_
