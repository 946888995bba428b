#include "gesim/linalg/klu_solver.h"

#include <klu.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <string>

#include "gesim/linalg/permutation_parity.h"

namespace gesim::linalg {

struct KluSolver::Impl {
  klu_common common;
  klu_symbolic* symbolic = nullptr;
  klu_numeric* numeric = nullptr;
};

namespace {

[[noreturn]] void ThrowStatus(const char* call, int status) {
  if (status == KLU_OUT_OF_MEMORY) throw std::bad_alloc();
  throw NumericalError(std::string("sparse-klu: ") + call + " failed with KLU status " +
                       std::to_string(status));
}

}  // namespace

KluSolver::KluSolver() : impl_(new Impl) { klu_defaults(&impl_->common); }

KluSolver::~KluSolver() {
  FreeNumeric();
  if (impl_->symbolic != nullptr) klu_free_symbolic(&impl_->symbolic, &impl_->common);
  delete impl_;
}

std::string KluSolver::LibraryVersion() {
  int v[3] = {0, 0, 0};
  SuiteSparse_version(v);  // from the shared library, not the headers
  return "KLU " + std::to_string(KLU_MAIN_VERSION) + "." + std::to_string(KLU_SUB_VERSION) + "." +
         std::to_string(KLU_SUBSUB_VERSION) + " (SuiteSparse " + std::to_string(v[0]) + "." +
         std::to_string(v[1]) + "." + std::to_string(v[2]) + ")";
}

void KluSolver::FreeNumeric() {
  if (impl_->numeric != nullptr) klu_free_numeric(&impl_->numeric, &impl_->common);
}

void KluSolver::Analyse(const SparsityPattern& pattern) {
  if (pattern.rows != pattern.cols) {
    throw DimensionError("sparse-klu: the matrix must be square, got " +
                         std::to_string(pattern.rows) + " x " + std::to_string(pattern.cols));
  }
  if (static_cast<int>(pattern.column_starts.size()) != pattern.cols + 1) {
    throw DimensionError("sparse-klu: the pattern needs cols + 1 column starts");
  }
  for (int i : pattern.row_indices) {
    if (i < 0 || i >= pattern.rows) throw DimensionError("sparse-klu: row index out of range");
  }
  FreeNumeric();
  if (impl_->symbolic != nullptr) klu_free_symbolic(&impl_->symbolic, &impl_->common);
  n_ = pattern.rows;
  column_starts_ = pattern.column_starts;
  row_indices_ = pattern.row_indices;
  visited_.assign(n_, 0);
  factorised_ = false;
  det_sign_ = 1;
  full_ = refactored_ = fallbacks_ = 0;
  if (n_ == 0) return;
  impl_->symbolic = klu_analyze(n_, column_starts_.data(), row_indices_.data(), &impl_->common);
  if (impl_->symbolic == nullptr) ThrowStatus("klu_analyze", impl_->common.status);
}

void KluSolver::Factorise(std::span<const double> values) {
  if (static_cast<int>(values.size()) != static_cast<int>(row_indices_.size())) {
    throw DimensionError("sparse-klu: " + std::to_string(values.size()) +
                         " values for a pattern of " + std::to_string(row_indices_.size()));
  }
  const bool had_factor = factorised_;
  factorised_ = false;
  for (double v : values) {
    if (!std::isfinite(v)) throw NonFiniteInputError("sparse-klu: NaN or Inf in the matrix");
  }
  if (n_ == 0) {
    det_sign_ = 1;
    factorised_ = true;
    return;
  }
  // KLU reads Ax through a non-const pointer but does not write it.
  double* ax = const_cast<double*>(values.data());
  if (had_factor && impl_->numeric != nullptr && Refactor(ax)) {
    ++refactored_;
  } else {
    if (had_factor) ++fallbacks_;
    FactoriseFull(ax);
    ++full_;
  }
  ComputeDeterminantSign();
  factorised_ = true;
}

bool KluSolver::Refactor(double* values) {
  klu_common& c = impl_->common;
  if (!klu_refactor(column_starts_.data(), row_indices_.data(), values, impl_->symbolic,
                    impl_->numeric, &c)) {
    return false;  // a zero pivot in the old order (the values are partly defined)
  }
  if (!klu_rgrowth(column_starts_.data(), row_indices_.data(), values, impl_->symbolic,
                   impl_->numeric, &c)) {
    return false;
  }
  // The negated comparison also rejects a NaN growth (overflow in the old order).
  if (!(c.rgrowth >= kRefactorGrowthRatio * full_rgrowth_)) return false;
  int pivot = 0;
  return !Singular(&pivot);
}

void KluSolver::FactoriseFull(double* values) {
  klu_common& c = impl_->common;
  FreeNumeric();
  impl_->numeric =
      klu_factor(column_starts_.data(), row_indices_.data(), values, impl_->symbolic, &c);
  if (impl_->numeric == nullptr) {
    if (c.status == KLU_SINGULAR) throw SingularMatrixError(c.singular_col, 0.0);
    ThrowStatus("klu_factor", c.status);
  }
  int pivot = 0;
  if (Singular(&pivot)) {
    double rcond = 0.0;
    if (klu_condest(column_starts_.data(), values, impl_->symbolic, impl_->numeric, &c) &&
        c.condest > 0.0) {
      rcond = 1.0 / c.condest;
    }
    FreeNumeric();
    throw SingularMatrixError(pivot, rcond);
  }
  if (!klu_rgrowth(column_starts_.data(), row_indices_.data(), values, impl_->symbolic,
                   impl_->numeric, &c)) {
    ThrowStatus("klu_rgrowth", c.status);
  }
  full_rgrowth_ = c.rgrowth;
}

bool KluSolver::Singular(int* pivot) const {
  const double* d = static_cast<const double*>(impl_->numeric->Udiag);
  double largest = 0.0;
  for (int k = 0; k < n_; ++k) largest = std::max(largest, std::abs(d[k]));
  const double tol = n_ * std::numeric_limits<double>::epsilon() * largest;
  for (int k = 0; k < n_; ++k) {
    if (!(std::abs(d[k]) > tol)) {
      *pivot = impl_->symbolic->Q[k];  // the column of the original matrix
      return true;
    }
  }
  return false;
}

void KluSolver::ComputeDeterminantSign() {
  // (R \ A)(P, Q) = L U with R a positive row scaling: sign = sign(P) sign(Q) prod sign(u_kk).
  const double* d = static_cast<const double*>(impl_->numeric->Udiag);
  int sign = PermutationParity(impl_->numeric->Pnum, n_, visited_.data()) *
             PermutationParity(impl_->symbolic->Q, n_, visited_.data());
  for (int k = 0; k < n_; ++k) {
    if (d[k] < 0.0) sign = -sign;
  }
  det_sign_ = sign;
}

void KluSolver::Solve(std::span<double> rhs, int count) const {
  if (!factorised_) throw DimensionError("sparse-klu: Solve called without a factorisation");
  if (count < 0 || rhs.size() < static_cast<size_t>(n_) * count) {
    throw DimensionError("sparse-klu: right-hand side of " + std::to_string(rhs.size()) +
                         " entries for " + std::to_string(count) + " x " + std::to_string(n_));
  }
  const size_t total = static_cast<size_t>(n_) * count;
  for (size_t i = 0; i < total; ++i) {
    if (!std::isfinite(rhs[i])) {
      throw NonFiniteInputError("sparse-klu: NaN or Inf in the right-hand side");
    }
  }
  if (n_ == 0 || count == 0) return;
  if (!klu_solve(impl_->symbolic, impl_->numeric, n_, count, rhs.data(), &impl_->common)) {
    ThrowStatus("klu_solve", impl_->common.status);
  }
}

}  // namespace gesim::linalg
