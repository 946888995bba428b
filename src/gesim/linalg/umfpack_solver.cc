#include "gesim/linalg/umfpack_solver.h"

#include <umfpack.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <string>

namespace gesim::linalg {

namespace {

[[noreturn]] void ThrowStatus(const char* call, int status) {
  if (status == UMFPACK_ERROR_out_of_memory) throw std::bad_alloc();
  throw NumericalError(std::string("sparse-umfpack: ") + call + " failed with UMFPACK status " +
                       std::to_string(status));
}

}  // namespace

UmfpackSolver::UmfpackSolver() : control_(UMFPACK_CONTROL), info_(UMFPACK_INFO) {
  umfpack_di_defaults(control_.data());
  info_solve_.assign(UMFPACK_INFO, 0.0);
}

UmfpackSolver::~UmfpackSolver() {
  FreeNumeric();
  FreeSymbolic();
}

std::string UmfpackSolver::LibraryVersion() {
  int v[3] = {0, 0, 0};
  SuiteSparse_version(v);  // from the shared library, not the headers
  return "UMFPACK " + std::to_string(UMFPACK_MAIN_VERSION) + "." +
         std::to_string(UMFPACK_SUB_VERSION) + "." + std::to_string(UMFPACK_SUBSUB_VERSION) +
         " (SuiteSparse " + std::to_string(v[0]) + "." + std::to_string(v[1]) + "." +
         std::to_string(v[2]) + ")";
}

void UmfpackSolver::FreeNumeric() {
  if (numeric_ != nullptr) umfpack_di_free_numeric(&numeric_);
}

void UmfpackSolver::FreeSymbolic() {
  if (symbolic_ != nullptr) umfpack_di_free_symbolic(&symbolic_);
}

void UmfpackSolver::Analyse(const SparsityPattern& pattern) {
  if (pattern.rows != pattern.cols) {
    throw DimensionError("sparse-umfpack: the matrix must be square, got " +
                         std::to_string(pattern.rows) + " x " + std::to_string(pattern.cols));
  }
  if (static_cast<int>(pattern.column_starts.size()) != pattern.cols + 1) {
    throw DimensionError("sparse-umfpack: the pattern needs cols + 1 column starts");
  }
  for (int i : pattern.row_indices) {
    if (i < 0 || i >= pattern.rows) throw DimensionError("sparse-umfpack: row index out of range");
  }
  FreeNumeric();
  FreeSymbolic();
  n_ = pattern.rows;
  column_starts_ = pattern.column_starts;
  row_indices_ = pattern.row_indices;
  values_.assign(row_indices_.size(), 0.0);
  b_.assign(n_, 0.0);
  wi_.assign(n_, 0);
  w_.assign(5 * static_cast<size_t>(n_), 0.0);  // 5n: with iterative refinement
  factorised_ = false;
  det_sign_ = 1;
  if (n_ == 0) return;
  const int status = umfpack_di_symbolic(n_, n_, column_starts_.data(), row_indices_.data(),
                                         nullptr, &symbolic_, control_.data(), info_.data());
  if (status != UMFPACK_OK) ThrowStatus("umfpack_di_symbolic", status);
  ++symbolic_count_;
}

void UmfpackSolver::ThrowSingular(double rcond) {
  // The first pivot that fails the test, as a column of the original matrix.
  int pivot = 0;
  std::vector<int> q(n_);
  std::vector<double> d(n_);
  int do_recip = 0;
  if (umfpack_di_get_numeric(nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr,
                             q.data(), d.data(), &do_recip, nullptr, numeric_) == UMFPACK_OK) {
    double largest = 0.0;
    for (double x : d) largest = std::max(largest, std::abs(x));
    const double tol = n_ * std::numeric_limits<double>::epsilon() * largest;
    for (int k = 0; k < n_; ++k) {
      if (!(std::abs(d[k]) > tol)) {
        pivot = q[k];
        break;
      }
    }
  }
  FreeNumeric();
  throw SingularMatrixError(pivot, std::isfinite(rcond) ? rcond : 0.0);
}

void UmfpackSolver::Factorise(std::span<const double> values) {
  if (values.size() != values_.size()) {
    throw DimensionError("sparse-umfpack: " + std::to_string(values.size()) +
                         " values for a pattern of " + std::to_string(values_.size()));
  }
  factorised_ = false;
  for (double v : values) {
    if (!std::isfinite(v)) throw NonFiniteInputError("sparse-umfpack: NaN or Inf in the matrix");
  }
  std::memcpy(values_.data(), values.data(), sizeof(double) * values.size());
  det_sign_ = 1;
  if (n_ == 0) {
    factorised_ = true;
    return;
  }
  FreeNumeric();
  const int status = umfpack_di_numeric(column_starts_.data(), row_indices_.data(), values_.data(),
                                        symbolic_, &numeric_, control_.data(), info_.data());
  if (status != UMFPACK_OK && status != UMFPACK_WARNING_singular_matrix) {
    FreeNumeric();
    ThrowStatus("umfpack_di_numeric", status);
  }
  const double rcond = info_[UMFPACK_RCOND];
  if (status == UMFPACK_WARNING_singular_matrix ||
      !(rcond > n_ * std::numeric_limits<double>::epsilon())) {
    ThrowSingular(status == UMFPACK_WARNING_singular_matrix ? 0.0 : rcond);
  }
  double mantissa = 0.0, exponent = 0.0;  // det = mantissa * 10^exponent: no overflow
  const int det_status = umfpack_di_get_determinant(&mantissa, &exponent, numeric_, nullptr);
  if (det_status != UMFPACK_OK) {
    FreeNumeric();
    ThrowStatus("umfpack_di_get_determinant", det_status);
  }
  det_sign_ = mantissa < 0.0 ? -1 : 1;
  factorised_ = true;
}

void UmfpackSolver::Solve(std::span<double> rhs, int count) const {
  if (!factorised_) throw DimensionError("sparse-umfpack: Solve called without a factorisation");
  if (count < 0 || rhs.size() < static_cast<size_t>(n_) * count) {
    throw DimensionError("sparse-umfpack: right-hand side of " + std::to_string(rhs.size()) +
                         " entries for " + std::to_string(count) + " x " + std::to_string(n_));
  }
  const size_t total = static_cast<size_t>(n_) * count;
  for (size_t i = 0; i < total; ++i) {
    if (!std::isfinite(rhs[i])) {
      throw NonFiniteInputError("sparse-umfpack: NaN or Inf in the right-hand side");
    }
  }
  if (n_ == 0) return;
  for (int r = 0; r < count; ++r) {
    double* x = rhs.data() + static_cast<size_t>(r) * n_;
    std::memcpy(b_.data(), x, sizeof(double) * n_);
    const int status = umfpack_di_wsolve(UMFPACK_A, column_starts_.data(), row_indices_.data(),
                                         values_.data(), x, b_.data(), numeric_, control_.data(),
                                         info_solve_.data(), wi_.data(), w_.data());
    if (status != UMFPACK_OK) ThrowStatus("umfpack_di_wsolve", status);
  }
}

}  // namespace gesim::linalg
