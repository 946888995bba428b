// One synthetic group's matrices and routines (GroupKernel in synthetic_system.h).
#include <algorithm>
#include <atomic>
#include <bit>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "gesim/synthetic/counter_hash.h"
#include "gesim/synthetic/dense_routines.h"
#include "gesim/synthetic/synthetic_system.h"
#include "gesim/synthetic/values.h"

namespace gesim::synthetic {

// Alone on its cache lines: kernels of one level are written from different threads.
struct alignas(128) GroupKernel::Impl {
  int n = 0;
  linalg::SparsityPattern pattern;
  uint64_t key_a = 0, key_b = 0, key_rhs = 0;
  std::unique_ptr<linalg::LinearSolver> solver;
  int threads = 1;
  bool dense = true;
  std::vector<double> a, b, rhs, x;  // A and B in the pattern's CSC order
  std::vector<int> offsets;          // of each pattern entry in a dense column-major matrix
  std::vector<double> a_dense, b_dense, c;
  long counter = 0;  // what the values were last assembled for

  void RequireDense(const char* routine) const {
    if (!dense) {
      throw std::logic_error(std::string("GroupKernel::") + routine +
                             ": built without dense routines");
    }
  }
};

GroupKernel::GroupKernel(int size, int sparsity, Pattern pattern, uint64_t seed,
                         std::unique_ptr<linalg::LinearSolver> solver, int implicit_threads,
                         bool dense_routines, const std::atomic<bool>* cancel)
    : impl_(std::make_unique<Impl>()) {
  if (!solver) throw std::invalid_argument("GroupKernel: no solver");
  Impl& k = *impl_;
  k.n = size;
  // Between the buffers: zeroing one n x n matrix of n = 20000 (3.2 GB) takes about a second.
  k.pattern = MakePattern(size, sparsity, pattern, seed, cancel);
  k.key_a = StreamKey(seed, Stream::kMatrixA);
  k.key_b = StreamKey(seed, Stream::kMatrixB);
  k.key_rhs = StreamKey(seed, Stream::kRightHandSide);
  k.threads = std::max(1, implicit_threads);
  k.dense = dense_routines;
  const size_t nnz = static_cast<size_t>(k.pattern.nonzeros());
  k.a.assign(nnz, 0.0);
  k.b.assign(nnz, 0.0);
  k.rhs.assign(static_cast<size_t>(size), 0.0);
  k.x.assign(static_cast<size_t>(size), 0.0);
  ThrowIfCancelled(cancel);
  if (k.dense) {
    k.offsets = k.pattern.DenseOffsets("synthetic group");
    const size_t nn = static_cast<size_t>(size) * static_cast<size_t>(size);
    // The zeros of the pattern stay zero for the whole run: Assemble scatters the nonzeros only.
    for (std::vector<double>* m : {&k.a_dense, &k.b_dense, &k.c}) {
      ThrowIfCancelled(cancel);
      m->assign(nn, 0.0);
    }
  }
  ThrowIfCancelled(cancel);
  k.solver = std::move(solver);
  k.solver->SetThreads(k.threads);
  k.solver->Analyse(k.pattern);
  ThrowIfCancelled(cancel);
  Assemble(0);
}

GroupKernel::~GroupKernel() = default;
GroupKernel::GroupKernel(GroupKernel&&) noexcept = default;
GroupKernel& GroupKernel::operator=(GroupKernel&&) noexcept = default;

int GroupKernel::size() const { return impl_->n; }
const linalg::SparsityPattern& GroupKernel::pattern() const { return impl_->pattern; }

void GroupKernel::Assemble(long step) {
  Impl& k = *impl_;
  k.counter = step;
  FillValues(k.pattern, k.key_a, step, k.a);
  FillValues(k.pattern, k.key_b, step, k.b);
  FillVector(k.key_rhs, step, k.rhs);
  if (k.dense) {
    const size_t nnz = k.a.size();
    for (size_t e = 0; e < nnz; ++e) {
      k.a_dense[k.offsets[e]] = k.a[e];
      k.b_dense[k.offsets[e]] = k.b[e];
    }
  }
}

void GroupKernel::Factorise() { impl_->solver->Factorise(impl_->a); }

void GroupKernel::Solve() {
  Impl& k = *impl_;
  std::copy(k.rhs.begin(), k.rhs.end(), k.x.begin());
  k.solver->Solve(k.x);
}

void GroupKernel::Multiply() {
  Impl& k = *impl_;
  k.RequireDense("Multiply");
  DenseMultiply(k.n, k.a_dense.data(), k.b_dense.data(), k.c.data(), k.threads);
}

void GroupKernel::Add() {
  Impl& k = *impl_;
  k.RequireDense("Add");
  DenseAdd(k.n, k.a_dense.data(), k.b_dense.data(), k.c.data(), k.threads);
}

void GroupKernel::Reset() {
  std::fill(impl_->x.begin(), impl_->x.end(), 0.0);
  std::fill(impl_->c.begin(), impl_->c.end(), 0.0);
}

void GroupKernel::RunRoutines(std::span<const Routine> routines, RoutineTimes* times) {
  for (Routine r : routines) {
    RoutineTimer timer(times, r);
    switch (r) {
      case Routine::kAssembly:
        Assemble(impl_->counter);
        break;
      case Routine::kFactorisation:
        Factorise();
        break;
      case Routine::kSolve:
        Solve();
        break;
      case Routine::kMultiply:
        Multiply();
        break;
      case Routine::kAdd:
        Add();
        break;
    }
  }
}

std::span<const double> GroupKernel::solution() const { return impl_->x; }
std::span<const double> GroupKernel::result() const { return impl_->c; }

double GroupKernel::Checksum() const {
  // A hash of the bits, not a sum: any bit of x or C that differs changes it.
  uint64_t h = Mix(0, static_cast<uint64_t>(impl_->n));
  for (double v : impl_->x) h = Mix(h, std::bit_cast<uint64_t>(v));
  for (double v : impl_->c) h = Mix(h, std::bit_cast<uint64_t>(v));
  return ToUnit(h);
}

}  // namespace gesim::synthetic
