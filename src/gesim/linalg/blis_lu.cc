#include "gesim/linalg/blis_lu.h"

#include <blis.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <string>
#include <utility>

namespace gesim::linalg {

namespace {

// A runtime object for one BLIS call: `threads` ways, split by BLIS over its loops.
rntm_t MakeRntm(int threads) {
  rntm_t rntm;
  bli_rntm_init(&rntm);
  bli_rntm_set_num_threads(threads, &rntm);
  return rntm;
}

// BLIS's OpenMP build opens its own parallel region inside each call; inside an explicit
// parallel region that region is only active when max-active-levels allows one more level.
// libgomp keeps the setting per task, so this affects the calling thread's later regions only.
void AllowNestedRegion() {
  const int needed = omp_get_active_level() + 1;
  if (omp_get_max_active_levels() < needed) omp_set_max_active_levels(needed);
}

}  // namespace

std::string BlisLu::LibraryVersion() {
  std::string version = std::string("BLIS ") + bli_info_get_version_str();
  if (bli_info_get_enable_openmp() != 0) return version + " (OpenMP)";
  if (bli_info_get_enable_pthreads() != 0) return version + " (pthreads)";
  return version + " (sequential)";
}

void BlisLu::Analyse(const SparsityPattern& pattern) {
  scatter_ = pattern.DenseOffsets("dense-blis");
  n_ = pattern.rows;
  const size_t nn = static_cast<size_t>(n_) * n_;
  dense_ = pattern.nonzeros() == static_cast<int>(nn);
  lu_.assign(nn, 0.0);
  ipiv_.assign(n_, 0);
  work_.assign(2 * static_cast<size_t>(n_), 0.0);
  det_sign_ = 1;
  factorised_ = false;
}

// Applies the interchanges of pivots k_begin..k_end-1 to columns col_begin..col_end-1, one
// column at a time (contiguous in memory), in parallel over columns when worth it.
void BlisLu::SwapRows(int col_begin, int col_end, int k_begin, int k_end) {
  if (col_end <= col_begin || k_end <= k_begin) return;
  double* a = lu_.data();
  const size_t n = static_cast<size_t>(n_);
  const int* piv = ipiv_.data();
  const bool parallel = threads_ > 1 && (col_end - col_begin) * (k_end - k_begin) > 32768;
#pragma omp parallel for num_threads(threads_) if (parallel) schedule(static)
  for (int j = col_begin; j < col_end; ++j) {
    double* col = a + static_cast<size_t>(j) * n;
    for (int k = k_begin; k < k_end; ++k) {
      if (piv[k] != k) std::swap(col[k], col[piv[k]]);
    }
  }
}

// LU of the panel A(k:n, k:k+width) (rows below and columns of the panel only), recursively:
// the left half, its interchanges and triangular solve on the right half, the right half's
// update by one gemm, then the right half. Narrow panels are eliminated column by column.
void BlisLu::FactorPanel(int k, int width) {
  const size_t n = static_cast<size_t>(n_);
  double* a = lu_.data();
  auto at = [&](int i, int j) -> double& { return a[static_cast<size_t>(j) * n + i]; };
  if (width <= kBaseWidth) {
    const int end = k + width;
    for (int j = k; j < end; ++j) {
      int p = j;
      double best = std::abs(at(j, j));
      for (int i = j + 1; i < n_; ++i) {
        const double v = std::abs(at(i, j));
        if (v > best) {
          best = v;
          p = i;
        }
      }
      ipiv_[j] = p;
      if (best == 0.0) {  // nothing to eliminate with; the singularity test reports it
        if (zero_pivot_ < 0) zero_pivot_ = j;
        continue;
      }
      if (p != j) {
        for (int c = k; c < end; ++c) std::swap(at(j, c), at(p, c));
      }
      double* lcol = &at(0, j);
      const double inv = 1.0 / lcol[j];
      for (int i = j + 1; i < n_; ++i) lcol[i] *= inv;
      for (int c = j + 1; c < end; ++c) {
        double* col = &at(0, c);
        const double f = col[j];
        if (f == 0.0) continue;
        for (int i = j + 1; i < n_; ++i) col[i] -= lcol[i] * f;
      }
    }
    return;
  }
  const int w1 = width / 2;
  const int w2 = width - w1;
  const int k2 = k + w1;
  FactorPanel(k, w1);
  SwapRows(k2, k2 + w2, k, k2);
  rntm_t rntm = MakeRntm(threads_);
  double one = 1.0, minus_one = -1.0;
  const inc_t cs = static_cast<inc_t>(n);
  bli_dtrsm_ex(BLIS_LEFT, BLIS_LOWER, BLIS_NO_TRANSPOSE, BLIS_UNIT_DIAG, w1, w2, &one, &at(k, k), 1,
               cs, &at(k, k2), 1, cs, nullptr, &rntm);
  if (n_ - k2 > 0) {
    bli_dgemm_ex(BLIS_NO_TRANSPOSE, BLIS_NO_TRANSPOSE, n_ - k2, w2, w1, &minus_one, &at(k2, k), 1,
                 cs, &at(k, k2), 1, cs, &one, &at(k2, k2), 1, cs, nullptr, &rntm);
  }
  FactorPanel(k2, w2);
  SwapRows(k, k2, k2, k2 + w2);
}

void BlisLu::Factorise(std::span<const double> values) {
  if (values.size() != scatter_.size()) {
    throw DimensionError("dense-blis: " + std::to_string(values.size()) +
                         " values for a pattern of " + std::to_string(scatter_.size()));
  }
  factorised_ = false;
  for (double v : values) {
    if (!std::isfinite(v)) throw NonFiniteInputError("dense-blis: NaN or Inf in the matrix");
  }
  det_sign_ = 1;
  zero_pivot_ = -1;
  if (n_ == 0) {
    factorised_ = true;
    return;
  }
  if (dense_) {
    std::memcpy(lu_.data(), values.data(), sizeof(double) * values.size());
  } else {
    std::fill(lu_.begin(), lu_.end(), 0.0);
    for (size_t k = 0; k < values.size(); ++k) lu_[scatter_[k]] = values[k];
  }
  const size_t n = static_cast<size_t>(n_);
  double norm1 = 0.0;
  for (int j = 0; j < n_; ++j) {
    double s = 0.0;
    const double* col = lu_.data() + static_cast<size_t>(j) * n;
    for (int i = 0; i < n_; ++i) s += std::abs(col[i]);
    norm1 = std::max(norm1, s);
  }
  if (threads_ > 1) AllowNestedRegion();

  // Right-looking blocked LU: factor the panel, swap the rows left and right of it, solve for
  // the block row of U, update the trailing matrix with one gemm (where the time goes).
  double* a = lu_.data();
  auto at = [&](int i, int j) { return a + static_cast<size_t>(j) * n + i; };
  const inc_t cs = static_cast<inc_t>(n);
  double one = 1.0, minus_one = -1.0;
  rntm_t rntm = MakeRntm(threads_);
  const int block = n_ >= 1500 ? 2 * kBlock : kBlock;  // wider blocks: gemm nearer its peak
  for (int k = 0; k < n_; k += block) {
    const int kb = std::min(block, n_ - k);
    const int k2 = k + kb;
    FactorPanel(k, kb);
    SwapRows(0, k, k, k2);
    SwapRows(k2, n_, k, k2);
    if (k2 < n_) {
      bli_dtrsm_ex(BLIS_LEFT, BLIS_LOWER, BLIS_NO_TRANSPOSE, BLIS_UNIT_DIAG, kb, n_ - k2, &one,
                   at(k, k), 1, cs, at(k, k2), 1, cs, nullptr, &rntm);
      bli_dgemm_ex(BLIS_NO_TRANSPOSE, BLIS_NO_TRANSPOSE, n_ - k2, n_ - k2, kb, &minus_one,
                   at(k2, k), 1, cs, at(k, k2), 1, cs, &one, at(k2, k2), 1, cs, nullptr, &rntm);
    }
  }

  const double tol = n_ * std::numeric_limits<double>::epsilon() * norm1;
  int sign = 1;
  for (int k = 0; k < n_; ++k) {
    const double u = lu_[static_cast<size_t>(k) * n + k];
    if (!(std::abs(u) > tol)) throw SingularMatrixError(k, EstimateRcond(norm1));
    if (u < 0.0) sign = -sign;
    if (ipiv_[k] != k) sign = -sign;
  }
  det_sign_ = sign;
  factorised_ = true;
}

// x := A^-1 x (or A^-T x) with the factors, sequentially: only the rcond estimate needs it.
// A = P^T L U, so A^-1 = U^-1 L^-1 P and A^-T = P^T L^-T U^-T.
void BlisLu::SolveInPlace(double* x, bool transpose) const {
  const size_t n = static_cast<size_t>(n_);
  const double* a = lu_.data();
  auto at = [&](int i, int j) { return a[static_cast<size_t>(j) * n + i]; };
  if (!transpose) {
    for (int k = 0; k < n_; ++k) std::swap(x[k], x[ipiv_[k]]);
    for (int j = 0; j < n_; ++j) {
      for (int i = j + 1; i < n_; ++i) x[i] -= at(i, j) * x[j];
    }
    for (int j = n_ - 1; j >= 0; --j) {
      x[j] /= at(j, j);
      for (int i = 0; i < j; ++i) x[i] -= at(i, j) * x[j];
    }
  } else {
    for (int j = 0; j < n_; ++j) {
      double s = x[j];
      for (int i = 0; i < j; ++i) s -= at(i, j) * x[i];
      x[j] = s / at(j, j);
    }
    for (int j = n_ - 1; j >= 0; --j) {
      double s = x[j];
      for (int i = j + 1; i < n_; ++i) s -= at(i, j) * x[i];
      x[j] = s;
    }
    for (int k = n_ - 1; k >= 0; --k) std::swap(x[k], x[ipiv_[k]]);
  }
}

// Hager's estimate of ||A^-1||_1 (Higham's form, as LAPACK's dgecon): at most five pairs of
// solves. rcond = 1 / (||A||_1 ||A^-1||_1); 0 when a pivot is exactly zero or the solves overflow.
double BlisLu::EstimateRcond(double norm1) {
  if (zero_pivot_ >= 0 || !(norm1 > 0.0) || n_ == 0) return 0.0;
  double* x = work_.data();
  double* y = work_.data() + n_;
  std::fill(x, x + n_, 1.0 / n_);
  double estimate = 0.0;
  for (int iter = 0; iter < 5; ++iter) {
    std::copy(x, x + n_, y);
    SolveInPlace(y, false);
    double norm = 0.0;
    for (int i = 0; i < n_; ++i) norm += std::abs(y[i]);
    if (!std::isfinite(norm)) return 0.0;
    if (iter > 0 && norm <= estimate) break;
    estimate = norm;
    for (int i = 0; i < n_; ++i) y[i] = y[i] >= 0.0 ? 1.0 : -1.0;
    SolveInPlace(y, true);
    int j = 0;
    double zx = 0.0;
    for (int i = 0; i < n_; ++i) {
      if (std::abs(y[i]) > std::abs(y[j])) j = i;
      zx += y[i] * x[i];
    }
    if (!std::isfinite(y[j])) return 0.0;
    if (iter > 0 && std::abs(y[j]) <= zx) break;
    std::fill(x, x + n_, 0.0);
    x[j] = 1.0;
  }
  const double rcond = 1.0 / (norm1 * estimate);
  return std::isfinite(rcond) ? rcond : 0.0;
}

void BlisLu::Solve(std::span<double> rhs, int count) const {
  if (!factorised_) throw DimensionError("dense-blis: Solve called without a factorisation");
  if (count < 0 || rhs.size() < static_cast<size_t>(n_) * count) {
    throw DimensionError("dense-blis: right-hand side of " + std::to_string(rhs.size()) +
                         " entries for " + std::to_string(count) + " x " + std::to_string(n_));
  }
  const size_t n = static_cast<size_t>(n_);
  const size_t total = n * count;
  for (size_t i = 0; i < total; ++i) {
    if (!std::isfinite(rhs[i])) {
      throw NonFiniteInputError("dense-blis: NaN or Inf in the right-hand side");
    }
  }
  if (n_ == 0 || count == 0) return;
  for (int c = 0; c < count; ++c) {
    double* b = rhs.data() + static_cast<size_t>(c) * n;
    for (int k = 0; k < n_; ++k) {
      if (ipiv_[k] != k) std::swap(b[k], b[ipiv_[k]]);
    }
  }
  if (threads_ > 1) AllowNestedRegion();
  rntm_t rntm = MakeRntm(threads_);
  double one = 1.0;
  // BLIS takes non-const operands; it only reads the factors.
  double* lu = const_cast<double*>(lu_.data());
  const inc_t cs = static_cast<inc_t>(n);
  bli_dtrsm_ex(BLIS_LEFT, BLIS_LOWER, BLIS_NO_TRANSPOSE, BLIS_UNIT_DIAG, n_, count, &one, lu, 1, cs,
               rhs.data(), 1, cs, nullptr, &rntm);
  bli_dtrsm_ex(BLIS_LEFT, BLIS_UPPER, BLIS_NO_TRANSPOSE, BLIS_NONUNIT_DIAG, n_, count, &one, lu, 1,
               cs, rhs.data(), 1, cs, nullptr, &rntm);
}

}  // namespace gesim::linalg
