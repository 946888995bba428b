// dense-qr: Householder QR with column pivoting on a dense m x n buffer (m >= n), for groups
// with more equations than unknowns (redundant constraints). It solves A x = b in the
// least-squares sense: exactly when b is consistent (velocities and accelerations of a mechanism
// whose dependent equations stay satisfied), and gives the Gauss-Newton step for positions. The
// column pivoting reveals the rank: a column rank below n (the unknowns not determined) is a
// singular matrix. No allocation after Analyse, no threads.
#ifndef GESIM_LINALG_DENSE_QR_H_
#define GESIM_LINALG_DENSE_QR_H_

#include <vector>

#include "gesim/linalg/linear_solver.h"

namespace gesim::linalg {

class DenseQr final : public LinearSolver {
 public:
  std::string name() const override { return "dense-qr"; }
  // Any pattern with rows >= cols (square ones included).
  void Analyse(const SparsityPattern& pattern) override;
  // |r_kk| <= max(m, n) * eps * |r_00| at some k < n is a column rank below n
  // (SingularMatrixError with that column).
  void Factorise(std::span<const double> values) override;
  // Each right-hand side has m entries; the least-squares solution is written into its first n,
  // and the rest holds (Q^T b)[n..m), whose norm is the residual of the least-squares problem.
  void Solve(std::span<double> rhs, int count = 1) const override;
  // The sign of det(A) for a square A; 0 (unknown) for m > n: a branch flip is not detected.
  int DeterminantSign() const override { return det_sign_; }

  int rows() const { return m_; }
  int cols() const { return n_; }
  // The ratio |r_nn| / |r_00| of the last factorisation: an estimate of 1 / cond(A).
  double rcond() const { return rcond_; }

 private:
  int m_ = 0, n_ = 0;
  SparsityPattern pattern_;
  std::vector<int> scatter_;       // dense position of each pattern entry
  std::vector<double> qr_;         // m x n column-major: R on and above the diagonal, the
                                   // Householder vectors (below the diagonal, v_k[k] = 1 implied)
  std::vector<double> tau_;        // Householder coefficients
  std::vector<int> permutation_;   // column k of QR is column permutation_[k] of A
  std::vector<double> norms_;      // remaining column norms during the factorisation
  mutable std::vector<double> x_;  // one solution, before un-permuting
  double rcond_ = 0.0;
  int det_sign_ = 0;
};

}  // namespace gesim::linalg

#endif  // GESIM_LINALG_DENSE_QR_H_
