#include "gesim/linalg/direct_solve.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <vector>

#include "gesim/core/error.h"

#ifdef GESIM_HAVE_KLU
#include <klu.h>
#endif
#ifdef GESIM_HAVE_UMFPACK
#include <umfpack.h>
#endif
#ifdef GESIM_HAVE_MUMPS
#include <dmumps_c.h>
#endif
#ifdef GESIM_HAVE_LAPACK
#include "gesim/linalg/lapack_lu.h"

extern "C" {
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dgetf2_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dlaswp_(const int* n, double* a, const int* lda, const int* k1, const int* k2, const int* ipiv,
             const int* incx);
// BLAS's dtrsv_ with gfortran's hidden character lengths, as lapack_lu.cc calls it; under another
// name, so that no header's dtrsv_ declaration (blis.h has one without them) can clash.
void GesimDirectDtrsv(const char* uplo, const char* trans, const char* diag, const int* n,
                      const double* a, const int* lda, double* x, const int* incx,
                      std::size_t uplo_length, std::size_t trans_length,
                      std::size_t diag_length) __asm__("dtrsv_");
}
#endif

namespace gesim::linalg {

// Each library's direct form and its factory, in the build only when the library is.

#ifdef GESIM_HAVE_KLU
namespace {

class KluDirect : public DirectSolve {
 public:
  KluDirect(const SparsityPattern& pattern, std::span<const double> values)
      : n_(pattern.cols),
        ap_(pattern.column_starts),
        ai_(pattern.row_indices),
        values_(values.begin(), values.end()) {
    klu_defaults(&common_);
    symbolic_ = klu_analyze(n_, ap_.data(), ai_.data(), &common_);
    if (symbolic_ != nullptr) {
      numeric_ = klu_factor(ap_.data(), ai_.data(), values_.data(), symbolic_, &common_);
    }
    if (numeric_ == nullptr) {
      if (symbolic_ != nullptr) klu_free_symbolic(&symbolic_, &common_);
      throw NumericalError("direct KLU factorisation failed");
    }
  }
  ~KluDirect() override {
    klu_free_numeric(&numeric_, &common_);
    klu_free_symbolic(&symbolic_, &common_);
  }
  std::string calls() const override { return "klu_refactor + klu_solve"; }
  void FactoriseAndSolve(std::span<double> x) override {
    klu_refactor(ap_.data(), ai_.data(), values_.data(), symbolic_, numeric_, &common_);
    klu_solve(symbolic_, numeric_, n_, 1, x.data(), &common_);
  }

 private:
  int n_;
  std::vector<int> ap_, ai_;
  std::vector<double> values_;
  klu_common common_;
  klu_symbolic* symbolic_ = nullptr;
  klu_numeric* numeric_ = nullptr;
};

}  // namespace

std::unique_ptr<DirectSolve> MakeKluDirect(const SparsityPattern& pattern,
                                           std::span<const double> values) {
  return std::make_unique<KluDirect>(pattern, values);
}
#endif

#ifdef GESIM_HAVE_UMFPACK
namespace {

// A fresh numeric factorisation per call, on the symbolic analysis made once (as the backend).
class UmfpackDirect : public DirectSolve {
 public:
  UmfpackDirect(const SparsityPattern& pattern, std::span<const double> values)
      : n_(pattern.cols),
        ap_(pattern.column_starts),
        ai_(pattern.row_indices),
        values_(values.begin(), values.end()),
        b_(static_cast<std::size_t>(n_)) {
    if (umfpack_di_symbolic(n_, n_, ap_.data(), ai_.data(), values_.data(), &symbolic_, nullptr,
                            nullptr) != UMFPACK_OK) {
      throw NumericalError("direct UMFPACK analysis failed");
    }
  }
  ~UmfpackDirect() override { umfpack_di_free_symbolic(&symbolic_); }
  std::string calls() const override { return "umfpack_di_numeric + umfpack_di_solve"; }
  void FactoriseAndSolve(std::span<double> x) override {
    std::copy(x.begin(), x.end(), b_.begin());  // UMFPACK solves from b into x
    void* numeric = nullptr;
    umfpack_di_numeric(ap_.data(), ai_.data(), values_.data(), symbolic_, &numeric, nullptr,
                       nullptr);
    umfpack_di_solve(UMFPACK_A, ap_.data(), ai_.data(), values_.data(), x.data(), b_.data(),
                     numeric, nullptr, nullptr);
    umfpack_di_free_numeric(&numeric);
  }

 private:
  int n_;
  std::vector<int> ap_, ai_;
  std::vector<double> values_, b_;
  void* symbolic_ = nullptr;
};

}  // namespace

std::unique_ptr<DirectSolve> MakeUmfpackDirect(const SparsityPattern& pattern,
                                               std::span<const double> values) {
  return std::make_unique<UmfpackDirect>(pattern, values);
}
#endif

#ifdef GESIM_HAVE_MUMPS
namespace {

// MUMPS set up as mumps_solver.cc does (1-based indices, structural analysis once, null-pivot
// detection, determinant), so that both run the same factorisation.
class MumpsDirect : public DirectSolve {
 public:
  MumpsDirect(const SparsityPattern& pattern, std::span<const double> values)
      : values_(values.begin(), values.end()) {
    const int n = pattern.cols;
    for (int j = 0; j < n; ++j) {
      for (int k = pattern.column_starts[j]; k < pattern.column_starts[j + 1]; ++k) {
        irn_.push_back(pattern.row_indices[k] + 1);
        jcn_.push_back(j + 1);
      }
    }
    std::memset(&id_, 0, sizeof id_);
    id_.job = -1;  // initialise
    id_.par = 1;
    id_.sym = 0;
    id_.comm_fortran = -987654;  // the default communicator
    dmumps_c(&id_);
    id_.icntl[0] = -1;  // no output (ICNTL(1..4))
    id_.icntl[1] = -1;
    id_.icntl[2] = -1;
    id_.icntl[3] = 0;
    id_.icntl[5] = 1;   // ICNTL(6): structural column permutation
    id_.icntl[23] = 1;  // ICNTL(24): null-pivot detection
    id_.icntl[32] = 1;  // ICNTL(33): determinant
    id_.cntl[2] = n * std::numeric_limits<double>::epsilon();
    id_.n = n;
    id_.nnz = static_cast<MUMPS_INT8>(irn_.size());
    id_.irn = irn_.data();
    id_.jcn = jcn_.data();
    id_.job = 1;  // analyse
    dmumps_c(&id_);
    id_.a = values_.data();
    if (id_.infog[0] < 0) {
      End();
      throw NumericalError("direct MUMPS analysis failed");
    }
  }
  ~MumpsDirect() override { End(); }
  std::string calls() const override { return "dmumps_c JOB = 2 + JOB = 3"; }
  void FactoriseAndSolve(std::span<double> x) override {
    id_.job = 2;
    dmumps_c(&id_);
    id_.rhs = x.data();
    id_.nrhs = 1;
    id_.lrhs = id_.n;
    id_.job = 3;
    dmumps_c(&id_);
  }

 private:
  void End() {
    if (ended_) return;
    id_.job = -2;
    dmumps_c(&id_);
    ended_ = true;
  }
  std::vector<int> irn_, jcn_;
  std::vector<double> values_;
  DMUMPS_STRUC_C id_;
  bool ended_ = false;
};

}  // namespace

std::unique_ptr<DirectSolve> MakeMumpsDirect(const SparsityPattern& pattern,
                                             std::span<const double> values) {
  return std::make_unique<MumpsDirect>(pattern, values);
}
#endif

#ifdef GESIM_HAVE_LAPACK
namespace {

// The calls dense-lapack makes for this n and one right-hand side (lapack_lu.h).
class LapackDirect : public DirectSolve {
 public:
  LapackDirect(const SparsityPattern& pattern, std::span<const double> values)
      : n_(pattern.cols),
        unblocked_(LapackLu::Unblocked(n_)),
        values_(values.begin(), values.end()),
        a_(values_.size()),
        ipiv_(static_cast<std::size_t>(n_)) {
    // The backends get values in pattern order; a full pattern's order is column-major.
    if (pattern.nonzeros() != n_ * n_) {
      throw NumericalError("direct LAPACK needs a full pattern");
    }
  }
  std::string calls() const override {
    return unblocked_ ? "memcpy + dgetf2 + dlaswp + 2 dtrsv" : "memcpy + dgetrf + dlaswp + 2 dtrsv";
  }
  void FactoriseAndSolve(std::span<double> x) override {
    std::memcpy(a_.data(), values_.data(), sizeof(double) * a_.size());
    int info = 0, one = 1;
    const int n = n_;
    if (unblocked_) {
      dgetf2_(&n, &n, a_.data(), &n, ipiv_.data(), &info);
    } else {
      dgetrf_(&n, &n, a_.data(), &n, ipiv_.data(), &info);
    }
    dlaswp_(&one, x.data(), &n, &one, &n, ipiv_.data(), &one);
    GesimDirectDtrsv("L", "N", "U", &n, a_.data(), &n, x.data(), &one, 1, 1, 1);
    GesimDirectDtrsv("U", "N", "N", &n, a_.data(), &n, x.data(), &one, 1, 1, 1);
  }

 private:
  int n_;
  bool unblocked_;
  std::vector<double> values_, a_;
  std::vector<int> ipiv_;
};

}  // namespace

std::unique_ptr<DirectSolve> MakeLapackDirect(const SparsityPattern& pattern,
                                              std::span<const double> values) {
  return std::make_unique<LapackDirect>(pattern, values);
}
#endif

}  // namespace gesim::linalg
