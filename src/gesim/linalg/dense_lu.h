// dense-small: LU with partial pivoting on a dense column-major buffer, for the small groups of
// mechanism models (n up to a few tens). No allocation after Analyse, no threads.
//
// Mechanism Jacobians are very sparse (a Stewart leg: 53 of 225 entries) and their pivot order
// rarely changes from one time step to the next. So for a sparse (or tiny) pattern with
// n <= kMaxReplay,
// a factorisation by the dense path (partial pivoting) also chooses row and column orders P, Q
// for the current values (Markowitz among pivots within 0.8 of their column's largest, for
// little fill-in) and records the elimination of P A Q as a straight-line program over the
// structural nonzeros of L and U. Later factorisations replay that program, checking at each
// column that the recorded pivot is still acceptable (|pivot| >= kReplayThreshold * max
// |candidate in its column|: threshold partial pivoting) and not singular. When a check fails,
// that factorisation falls back to the dense path, which records new orders.
#ifndef GESIM_LINALG_DENSE_LU_H_
#define GESIM_LINALG_DENSE_LU_H_

#include <vector>

#include "gesim/linalg/linear_solver.h"

namespace gesim::linalg {

class DenseLu final : public LinearSolver {
 public:
  static constexpr int kMaxReplay = 64;
  static constexpr double kReplayThreshold = 0.5;

  std::string name() const override { return "dense-small"; }
  void Analyse(const SparsityPattern& pattern) override;
  // A pivot with |u_kk| <= n * eps * ||A||_1 is singular (SingularMatrixError).
  void Factorise(std::span<const double> values) override;
  void Solve(std::span<double> rhs, int count = 1) const override;
  int DeterminantSign() const override { return det_sign_; }

  int size() const { return n_; }
  // 1-norm of the last factorised matrix.
  double norm1() const { return norm1_; }
  // Factorisations done by replaying a recorded pivot sequence / by the dense path (counters
  // since Analyse, for tests and benchmarks).
  long replayed_factorisations() const { return replayed_; }
  long dense_factorisations() const { return dense_count_; }
  // Pivot sequences recorded since Analyse (each costs more than a dense factorisation).
  long recordings() const { return recordings_; }
  // Turns the replay off (every factorisation takes the dense path).
  void set_replay(bool enabled) { replay_enabled_ = enabled; }

 private:
  void FactoriseDense(std::span<const double> values, double tol);
  bool FactoriseReplay(std::span<const double> values, double tol);
  bool ChooseOrder(std::span<const double> values, double tol);
  void Record(std::span<const double> values, double tol);
  void SolveDense(double* x) const;
  void SolveReplay(double* x) const;

  int n_ = 0;
  bool dense_ = false;  // the pattern is full: values are already column-major
  SparsityPattern pattern_;
  std::vector<int> scatter_;      // dense position of each pattern entry
  std::vector<double> lu_;        // n x n column-major; L below the diagonal (unit), U on and above
  std::vector<double> inv_diag_;  // 1 / u_kk
  std::vector<int> pivots_;       // row swapped with at each step
  double norm1_ = 0.0;            // 1-norm of the last matrix, for rcond
  int det_sign_ = 1;
  bool factorised_ = false;
  bool replay_enabled_ = true;
  bool replay_possible_ = false;  // n <= kMaxReplay
  bool replayed_last_ = false;    // the last factorisation is in the replay storage
  long replayed_ = 0;
  long dense_count_ = 0;
  long recordings_ = 0;
  // Recordings in a row that gave no program worth replaying (a pattern too dense, or no
  // acceptable pivot order); after kMaxFailedRecordings the pattern stays on the dense path
  // instead of paying for a recording at every factorisation.
  static constexpr int kMaxFailedRecordings = 2;
  int failed_recordings_ = 0;

  // The recorded elimination program (valid when program_valid_), in the permuted order.
  bool program_valid_ = false;
  int perm_sign_ = 1;
  std::vector<int> perm_;                      // position k holds original row perm_[k]
  std::vector<int> colperm_;                   // ... and original column colperm_[k]
  std::vector<int> row_count_, col_count_;     // scratch
  std::vector<int> value_slot_;                // pattern entry -> slot of f_
  std::vector<int> diag_slot_;                 // per column k
  std::vector<int> l_start_, l_slot_, l_row_;  // L entries below the diagonal, by column
  std::vector<int> u_start_, u_slot_;          // U entries right of the diagonal, by row
  struct Update {
    int target, l, u;  // f[target] -= f[l] * f[u]
  };
  std::vector<int> update_start_;  // per k: range of its updates
  std::vector<Update> updates_;
  std::vector<int> fill_slots_;   // slots no pattern entry lands on (fill-in), zeroed first
  std::vector<int> forward_src_;  // per L entry: its column (the source position of the solve)
  std::vector<int> back_row_, back_src_, back_slot_;  // U above the diagonal, columns descending
  std::vector<double> f_;                             // factor values by slot
  int slots_ = 0;                                     // entries of f_ in use
  std::vector<int> slot_of_;   // n x n scratch: slot of (row, col) in the permuted structure
  std::vector<int> position_;  // scratch: permuted position of each original row
  mutable std::vector<double> work_;
};

}  // namespace gesim::linalg

#endif  // GESIM_LINALG_DENSE_LU_H_
