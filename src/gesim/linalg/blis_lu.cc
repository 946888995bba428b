#include "gesim/linalg/blis_lu.h"

#include <blis.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <limits>
#include <mutex>
#include <string>
#include <utility>

namespace gesim::linalg {

namespace {

// A runtime object for one BLIS call on one thread. BLIS's OpenMP build would open a team of
// its own for more, and libgomp starts a nested team's threads afresh every time (it reuses
// threads only for non-nested regions), so the threads of a call are this solver's team.
rntm_t OneThread() {
  rntm_t rntm;
  bli_rntm_init(&rntm);
  bli_rntm_set_num_threads(1, &rntm);
  return rntm;
}

double Clock(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Whether a team may open here: inside an explicit parallel region a nested team is active
// only when max-active-levels allows one more level. libgomp (GCC 12) keeps that setting per
// thread, as OpenMP 5 says (a data-environment ICV, inherited by a region's threads; checked:
// a value set on one std::thread is not seen by another), whose default is 1 unless
// OMP_NESTED, OMP_MAX_ACTIVE_LEVELS or a list in OMP_NUM_THREADS say otherwise; so it is raised
// here to the level needed, and never when the user chose with OMP_MAX_ACTIVE_LEVELS or
// OMP_NESTED (then the call runs with the team it gets).
bool NestedTeamAllowed() {
  const int needed = omp_get_active_level() + 1;
  if (omp_get_max_active_levels() >= needed) return true;
  static std::mutex mutex;
  static const bool user_chose =
      std::getenv("OMP_MAX_ACTIVE_LEVELS") != nullptr || std::getenv("OMP_NESTED") != nullptr;
  const std::lock_guard<std::mutex> lock(mutex);
  if (!user_chose && omp_get_max_active_levels() < needed) omp_set_max_active_levels(needed);
  return omp_get_max_active_levels() >= needed;
}

}  // namespace

std::string BlisLu::LibraryVersion() {
  std::string version = std::string("BLIS ") + bli_info_get_version_str();
  if (bli_info_get_enable_openmp() != 0) return version + " (OpenMP)";
  if (bli_info_get_enable_pthreads() != 0) return version + " (pthreads)";
  return version + " (sequential)";
}

int BlisLu::BlockWidth(int n) {
  if (n >= 1500) return 256;
  if (n >= 800) return 128;
  return 64;
}

void BlisLu::SetThreads(int threads) {
  threads_ = threads < 1 ? 1 : threads;
  team_.assign(static_cast<size_t>(threads_), TeamMember{});
  threads_used_ = 0;
}

void BlisLu::Analyse(const SparsityPattern& pattern) {
  scatter_ = pattern.DenseOffsets("dense-blis");
  n_ = pattern.rows;
  const size_t nn = static_cast<size_t>(n_) * n_;
  dense_ = pattern.nonzeros() == static_cast<int>(nn);
  lu_.assign(nn, 0.0);
  ipiv_.assign(n_, 0);
  work_.assign(2 * static_cast<size_t>(n_), 0.0);
  width_ = BlockWidth(n_);
  blocks_ = (n_ + width_ - 1) / width_;
  team_.assign(static_cast<size_t>(threads_), TeamMember{});
  threads_used_ = 0;
  det_sign_ = 1;
  factorised_ = false;
}

// LU of the panel A(k:n, k:k+width) (rows below and columns of the panel only), recursively:
// the left half, its interchanges and triangular solve on the right half, the right half's
// update by one gemm, then the right half. Narrow panels are eliminated column by column. Runs
// on one thread and touches the panel's columns only.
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
  auto swap_rows = [&](int col_begin, int col_end, int k_begin, int k_end) {
    for (int j = col_begin; j < col_end; ++j) {
      double* col = &at(0, j);
      for (int r = k_begin; r < k_end; ++r) {
        if (ipiv_[r] != r) std::swap(col[r], col[ipiv_[r]]);
      }
    }
  };
  swap_rows(k2, k2 + w2, k, k2);
  rntm_t rntm = OneThread();
  double one = 1.0, minus_one = -1.0;
  const inc_t cs = static_cast<inc_t>(n);
  bli_dtrsm_ex(BLIS_LEFT, BLIS_LOWER, BLIS_NO_TRANSPOSE, BLIS_UNIT_DIAG, w1, w2, &one, &at(k, k), 1,
               cs, &at(k, k2), 1, cs, nullptr, &rntm);
  if (n_ - k2 > 0) {
    bli_dgemm_ex(BLIS_NO_TRANSPOSE, BLIS_NO_TRANSPOSE, n_ - k2, w2, w1, &minus_one, &at(k2, k), 1,
                 cs, &at(k, k2), 1, cs, &one, &at(k2, k2), 1, cs, nullptr, &rntm);
  }
  FactorPanel(k2, w2);
  swap_rows(k, k2, k2, k2 + w2);
}

// Brings the columns of `block` up to date with the factored `panel` (an earlier block): the
// panel's row interchanges, U12 := L11^-1 A12, then A22 -= L21 U12, one BLIS call each on this
// block's columns only.
void BlisLu::UpdateBlock(int block, int panel) {
  const size_t n = static_cast<size_t>(n_);
  double* a = lu_.data();
  auto at = [&](int i, int j) { return a + static_cast<size_t>(j) * n + i; };
  const int k = panel * width_;
  const int kb = std::min(width_, n_ - k);
  const int k2 = k + kb;
  const int c0 = block * width_;
  const int cw = std::min(width_, n_ - c0);
  for (int j = c0; j < c0 + cw; ++j) {
    double* col = at(0, j);
    for (int r = k; r < k2; ++r) {
      if (ipiv_[r] != r) std::swap(col[r], col[ipiv_[r]]);
    }
  }
  rntm_t rntm = OneThread();
  double one = 1.0, minus_one = -1.0;
  const inc_t cs = static_cast<inc_t>(n);
  bli_dtrsm_ex(BLIS_LEFT, BLIS_LOWER, BLIS_NO_TRANSPOSE, BLIS_UNIT_DIAG, kb, cw, &one, at(k, k), 1,
               cs, at(k, c0), 1, cs, nullptr, &rntm);
  if (n_ > k2) {
    bli_dgemm_ex(BLIS_NO_TRANSPOSE, BLIS_NO_TRANSPOSE, n_ - k2, cw, kb, &minus_one, at(k2, k), 1,
                 cs, at(k, c0), 1, cs, &one, at(k2, c0), 1, cs, nullptr, &rntm);
  }
}

// The interchanges of every later panel, on the L part of `block` (deferred to the end so that
// no thread swaps rows of a panel another thread is still reading).
void BlisLu::SwapLeft(int block) {
  const size_t n = static_cast<size_t>(n_);
  const int c0 = block * width_;
  const int c1 = std::min(c0 + width_, n_);
  const int first = c1;  // first row pivoted by a later panel
  for (int j = c0; j < c1; ++j) {
    double* col = lu_.data() + static_cast<size_t>(j) * n;
    for (int r = first; r < n_; ++r) {
      if (ipiv_[r] != r) std::swap(col[r], col[ipiv_[r]]);
    }
  }
}

void BlisLu::WaitForPanel(int panel) const {
  int done = panels_done_.load(std::memory_order_acquire);
  while (done <= panel) {
    panels_done_.wait(done, std::memory_order_acquire);
    done = panels_done_.load(std::memory_order_acquire);
  }
}

// One team member's share: block j belongs to rank j mod team_size. For each panel p, the owner
// of block p + 1 updates that block first and factorises it (look-ahead), then every member
// updates its other blocks with panel p. A member waits only for the panel it needs next.
void BlisLu::Work(int rank, int team_size) {
  TeamMember& me = team_[static_cast<size_t>(rank)];
  me = TeamMember{};
  me.os_thread = static_cast<long>(gettid());
  me.team_rank = rank;
  me.start = Clock(CLOCK_MONOTONIC);
  const double cpu_start = Clock(CLOCK_THREAD_CPUTIME_ID);
  auto publish = [&](int panels) {
    panels_done_.store(panels, std::memory_order_release);
    panels_done_.notify_all();
  };
  if (rank == 0) {
    FactorPanel(0, std::min(width_, n_));
    ++me.panels;
    publish(1);
  }
  for (int p = 0; p + 1 < blocks_; ++p) {
    WaitForPanel(p);
    if ((p + 1) % team_size == rank) {
      UpdateBlock(p + 1, p);
      ++me.blocks_updated;
      const int k = (p + 1) * width_;
      FactorPanel(k, std::min(width_, n_ - k));
      ++me.panels;
      publish(p + 2);
    }
    const int first = p + 2 + ((rank - (p + 2)) % team_size + team_size) % team_size;
    for (int j = first; j < blocks_; j += team_size) {
      UpdateBlock(j, p);
      ++me.blocks_updated;
    }
  }
  // Every update has read its panel before the last panel was published (each block is updated
  // by its owner before it becomes a panel), so the deferred swaps race with nothing.
  WaitForPanel(blocks_ - 1);
  for (int j = rank; j + 1 < blocks_; j += team_size) SwapLeft(j);
  me.cpu_seconds = Clock(CLOCK_THREAD_CPUTIME_ID) - cpu_start;
  me.end = Clock(CLOCK_MONOTONIC);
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
  threads_used_ = 0;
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

  // One team for the whole factorisation; more threads than trailing blocks would idle.
  panels_done_.store(0, std::memory_order_relaxed);
  const int wanted = std::min(threads_, std::max(1, blocks_ - 1));
  if (wanted > 1 && NestedTeamAllowed()) {
    int got = 1;
#pragma omp parallel num_threads(wanted)
    {
      const int size = omp_get_num_threads();
      if (omp_get_thread_num() == 0) got = size;
      Work(omp_get_thread_num(), size);
    }
    threads_used_ = got;
  } else {
    Work(0, 1);
    threads_used_ = 1;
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
  // BLIS takes non-const operands; it only reads the factors.
  double* lu = const_cast<double*>(lu_.data());
  const inc_t cs = static_cast<inc_t>(n);
  // Chunks of kSolveChunk right-hand sides, the same for every thread count.
  auto solve_chunk = [&](int chunk) {
    const int first = chunk * kSolveChunk;
    const int width = std::min(kSolveChunk, count - first);
    double* b = rhs.data() + static_cast<size_t>(first) * n;
    rntm_t rntm = OneThread();
    double one = 1.0;
    bli_dtrsm_ex(BLIS_LEFT, BLIS_LOWER, BLIS_NO_TRANSPOSE, BLIS_UNIT_DIAG, n_, width, &one, lu, 1,
                 cs, b, 1, cs, nullptr, &rntm);
    bli_dtrsm_ex(BLIS_LEFT, BLIS_UPPER, BLIS_NO_TRANSPOSE, BLIS_NONUNIT_DIAG, n_, width, &one, lu,
                 1, cs, b, 1, cs, nullptr, &rntm);
  };
  const int chunks = (count + kSolveChunk - 1) / kSolveChunk;
  const int wanted = std::min(threads_, chunks);
  if (wanted > 1 && NestedTeamAllowed()) {
#pragma omp parallel for num_threads(wanted) schedule(static)
    for (int c = 0; c < chunks; ++c) solve_chunk(c);
  } else {
    for (int c = 0; c < chunks; ++c) solve_chunk(c);
  }
}

}  // namespace gesim::linalg
