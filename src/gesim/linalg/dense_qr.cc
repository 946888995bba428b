#include "gesim/linalg/dense_qr.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace gesim::linalg {

void DenseQr::Analyse(const SparsityPattern& pattern) {
  if (pattern.rows < pattern.cols || pattern.cols < 0) {
    throw DimensionError("dense-qr needs at least as many rows as columns, not " +
                         std::to_string(pattern.rows) + " x " + std::to_string(pattern.cols));
  }
  pattern_ = pattern;
  m_ = pattern.rows;
  n_ = pattern.cols;
  scatter_.assign(pattern.row_indices.size(), 0);
  for (int j = 0; j < n_; ++j) {
    for (int p = pattern.column_starts[j]; p < pattern.column_starts[j + 1]; ++p) {
      scatter_[p] = j * m_ + pattern.row_indices[p];
    }
  }
  qr_.assign(static_cast<size_t>(m_) * n_, 0.0);
  tau_.assign(n_, 0.0);
  permutation_.assign(n_, 0);
  norms_.assign(n_, 0.0);
  x_.assign(n_, 0.0);
  det_sign_ = 0;
  rcond_ = 0.0;
}

void DenseQr::Factorise(std::span<const double> values) {
  if (values.size() != scatter_.size()) {
    throw DimensionError("dense-qr: " + std::to_string(values.size()) +
                         " values for a pattern of " + std::to_string(scatter_.size()));
  }
  std::fill(qr_.begin(), qr_.end(), 0.0);
  for (size_t p = 0; p < values.size(); ++p) {
    if (!std::isfinite(values[p])) throw NonFiniteInputError("dense-qr: NaN or Inf in the matrix");
    qr_[scatter_[p]] = values[p];
  }
  const int m = m_, n = n_;
  double* a = qr_.data();
  for (int j = 0; j < n; ++j) {
    permutation_[j] = j;
    double s = 0.0;
    for (int i = 0; i < m; ++i) s += a[j * m + i] * a[j * m + i];
    norms_[j] = s;
  }
  int swaps = 0;
  bool negative = false;  // the sign of det: each Householder reflection flips it once
  double r00 = 0.0;
  const double tolerance = std::max(m, n) * std::numeric_limits<double>::epsilon();
  for (int k = 0; k < n; ++k) {
    // Pivot: the column with the largest remaining norm (recomputed: the groups are small).
    int best = k;
    double best_norm = -1.0;
    for (int j = k; j < n; ++j) {
      double s = 0.0;
      for (int i = k; i < m; ++i) s += a[j * m + i] * a[j * m + i];
      norms_[j] = s;
      if (s > best_norm) {
        best_norm = s;
        best = j;
      }
    }
    if (best != k) {
      for (int i = 0; i < m; ++i) std::swap(a[k * m + i], a[best * m + i]);
      std::swap(permutation_[k], permutation_[best]);
      ++swaps;
    }
    double* col = a + static_cast<size_t>(k) * m;
    const double norm = std::sqrt(best_norm);
    if (k == 0) r00 = norm;
    if (!(norm > tolerance * r00) || norm == 0.0) {
      rcond_ = r00 > 0.0 ? norm / r00 : 0.0;
      det_sign_ = 0;
      throw SingularMatrixError(permutation_[k], rcond_);
    }
    // Householder reflection H = I - tau v v^T taking col[k..m) to (beta, 0, ..., 0).
    const double alpha = col[k];
    const double beta = alpha >= 0.0 ? -norm : norm;
    const double v0 = alpha - beta;
    for (int i = k + 1; i < m; ++i) col[i] /= v0;
    const double tau = (beta - alpha) / beta;
    tau_[k] = tau;
    col[k] = beta;
    if (tau != 0.0) negative = !negative;
    for (int j = k + 1; j < n; ++j) {
      double* cj = a + static_cast<size_t>(j) * m;
      double dot = cj[k];
      for (int i = k + 1; i < m; ++i) dot += col[i] * cj[i];
      dot *= tau;
      cj[k] -= dot;
      for (int i = k + 1; i < m; ++i) cj[i] -= dot * col[i];
    }
  }
  rcond_ = n > 0 ? std::abs(a[static_cast<size_t>(n - 1) * m + (n - 1)]) / r00 : 1.0;
  if (m == n) {
    bool sign_negative = negative != (swaps % 2 == 1);
    for (int k = 0; k < n; ++k) {
      if (a[static_cast<size_t>(k) * m + k] < 0.0) sign_negative = !sign_negative;
    }
    det_sign_ = sign_negative ? -1 : 1;
  } else {
    det_sign_ = 0;
  }
}

void DenseQr::Solve(std::span<double> rhs, int count) const {
  const int m = m_, n = n_;
  if (rhs.size() != static_cast<size_t>(m) * count) {
    throw DimensionError("dense-qr: right-hand side of " + std::to_string(rhs.size()) +
                         " entries, expected " + std::to_string(m) + " x " + std::to_string(count));
  }
  const double* a = qr_.data();
  for (int c = 0; c < count; ++c) {
    double* b = rhs.data() + static_cast<size_t>(c) * m;
    double sum = 0.0;
    for (int i = 0; i < m; ++i) sum += b[i];
    if (!std::isfinite(sum))
      throw NonFiniteInputError("dense-qr: NaN or Inf in the right-hand side");
    // b <- Q^T b
    for (int k = 0; k < n; ++k) {
      const double* v = a + static_cast<size_t>(k) * m;
      double dot = b[k];
      for (int i = k + 1; i < m; ++i) dot += v[i] * b[i];
      dot *= tau_[k];
      b[k] -= dot;
      for (int i = k + 1; i < m; ++i) b[i] -= dot * v[i];
    }
    // R x = (Q^T b)[0..n)
    for (int k = n - 1; k >= 0; --k) {
      double s = b[k];
      for (int j = k + 1; j < n; ++j) s -= a[static_cast<size_t>(j) * m + k] * x_[j];
      x_[k] = s / a[static_cast<size_t>(k) * m + k];
    }
    for (int k = 0; k < n; ++k) b[permutation_[k]] = x_[k];
  }
}

}  // namespace gesim::linalg
