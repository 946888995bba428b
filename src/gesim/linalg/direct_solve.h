// A backend's library called without gesim, on one matrix: what `gesim bench solvers` times
// against the backend to give gesim's own overhead. Each backend that has one names it in its
// registry entry (BackendInfo::direct), so adding a backend stays one place.
#ifndef GESIM_LINALG_DIRECT_SOLVE_H_
#define GESIM_LINALG_DIRECT_SOLVE_H_

#include <memory>
#include <span>
#include <string>

#include "gesim/linalg/sparsity_pattern.h"

namespace gesim::linalg {

class DirectSolve {
 public:
  DirectSolve() = default;
  virtual ~DirectSolve() = default;
  DirectSolve(const DirectSolve&) = delete;  // each owns its library's handles
  DirectSolve& operator=(const DirectSolve&) = delete;
  // The library's own calls, as the backend's Factorise + Solve make them ("klu_refactor +
  // klu_solve").
  virtual std::string calls() const = 0;
  // Factorises the values given at creation again and solves in place: `x` holds the right-hand
  // side on entry and the solution on return.
  virtual void FactoriseAndSolve(std::span<double> x) = 0;
};

// The direct forms, each set up (analysed and factorised once) on `pattern` with `values`; they
// keep copies of both. Defined only in builds with the library; throws NumericalError when the
// library refuses the matrix.
std::unique_ptr<DirectSolve> MakeKluDirect(const SparsityPattern& pattern,
                                           std::span<const double> values);
std::unique_ptr<DirectSolve> MakeUmfpackDirect(const SparsityPattern& pattern,
                                               std::span<const double> values);
std::unique_ptr<DirectSolve> MakeMumpsDirect(const SparsityPattern& pattern,
                                             std::span<const double> values);
std::unique_ptr<DirectSolve> MakeLapackDirect(const SparsityPattern& pattern,
                                              std::span<const double> values);

}  // namespace gesim::linalg

#endif  // GESIM_LINALG_DIRECT_SOLVE_H_
