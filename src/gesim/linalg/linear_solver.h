// One interface for every linear-algebra backend: analyse a pattern once, factorise new values
// many times, solve for one or many right-hand sides. No call after Analyse allocates.
#ifndef GESIM_LINALG_LINEAR_SOLVER_H_
#define GESIM_LINALG_LINEAR_SOLVER_H_

#include <span>
#include <string>

#include "gesim/core/error.h"
#include "gesim/linalg/sparsity_pattern.h"

namespace gesim::linalg {

// The matrix is singular to working precision: `pivot` is the 0-based column where elimination
// broke down, `rcond` an estimate of the reciprocal condition number in the 1-norm.
class SingularMatrixError : public NumericalError {
 public:
  SingularMatrixError(int pivot, double rcond);
  int pivot() const { return pivot_; }
  double rcond() const { return rcond_; }

 private:
  int pivot_;
  double rcond_;
};

// NaN or Inf in the matrix or the right-hand side.
class NonFiniteInputError : public NumericalError {
 public:
  using NumericalError::NumericalError;
};

// Sizes that do not match the analysed pattern.
class DimensionError : public Error {
 public:
  using Error::Error;
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;

  virtual std::string name() const = 0;

  // Symbolic analysis of a square pattern; allocates every buffer later calls use.
  virtual void Analyse(const SparsityPattern& pattern) = 0;

  // Numerical factorisation; `values` follows the pattern's CSC order.
  // Throws SingularMatrixError or NonFiniteInputError; never leaves a factor that "works".
  virtual void Factorise(std::span<const double> values) = 0;

  // Solves A x = b in place for `count` right-hand sides stored one after another.
  virtual void Solve(std::span<double> rhs, int count = 1) const = 0;

  // Sign of det(A) of the last factorisation (+1 or -1): a change between two time steps means
  // the solution crossed a singular configuration or jumped to another assembly branch.
  virtual int DeterminantSign() const = 0;

  // Threads the backend may use inside one call (implicit parallelism); 1 by default.
  virtual void SetThreads(int threads) { (void)threads; }
};

}  // namespace gesim::linalg

#endif  // GESIM_LINALG_LINEAR_SOLVER_H_
