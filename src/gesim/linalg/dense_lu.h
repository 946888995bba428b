// dense-small: LU with partial pivoting on a dense column-major buffer, for the small groups of
// mechanism models (n up to a few tens). No allocation after Analyse, no threads.
#ifndef GESIM_LINALG_DENSE_LU_H_
#define GESIM_LINALG_DENSE_LU_H_

#include <vector>

#include "gesim/linalg/linear_solver.h"

namespace gesim::linalg {

class DenseLu final : public LinearSolver {
 public:
  std::string name() const override { return "dense-small"; }
  void Analyse(const SparsityPattern& pattern) override;
  void Factorise(std::span<const double> values) override;
  void Solve(std::span<double> rhs, int count = 1) const override;
  int DeterminantSign() const override { return det_sign_; }

 private:
  int n_ = 0;
  SparsityPattern pattern_;
  std::vector<double> lu_;      // n x n column-major
  std::vector<int> pivots_;     // row swapped with at each step
  double norm1_ = 0.0;          // 1-norm of the last matrix, for rcond
  int det_sign_ = 1;
  mutable std::vector<double> work_;
};

}  // namespace gesim::linalg

#endif  // GESIM_LINALG_DENSE_LU_H_
