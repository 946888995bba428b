// The fixed patterns of the synthetic groups (shapes: pattern.h).
#include "gesim/synthetic/pattern.h"

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <string>

#include "gesim/synthetic/counter_hash.h"
#include "gesim/synthetic/synthetic_system.h"

namespace gesim::synthetic {

namespace {

__extension__ using Uint128 = unsigned __int128;

// Selection sampling (Knuth's Algorithm S) over a sequence of candidates: candidate t of
// `total` is taken with probability remaining / (total - t), which takes exactly `wanted` of
// them, each subset equally likely. The draw is an exact integer in [0, total - t) (a 64 x 64
// bit product), so no rounding can lose or add an entry.
class Selection {
 public:
  Selection(uint64_t key, int64_t total, int64_t wanted)
      : key_(key), total_(total), remaining_(wanted) {}
  bool Next() {
    const uint64_t left = static_cast<uint64_t>(total_ - t_);
    const uint64_t draw = static_cast<uint64_t>(
        (static_cast<Uint128>(StreamAt(key_, static_cast<uint64_t>(t_))) * left) >> 64);
    ++t_;
    if (draw < static_cast<uint64_t>(remaining_)) {
      --remaining_;
      return true;
    }
    return false;
  }

 private:
  uint64_t key_;
  int64_t total_;
  int64_t t_ = 0;
  int64_t remaining_;
};

void CheckArguments(int n, int sparsity) {
  if (n < 1) throw std::invalid_argument("MakePattern: size " + std::to_string(n) + " < 1");
  if (sparsity < 0 || sparsity > 100) {
    throw std::invalid_argument("MakePattern: sparsity " + std::to_string(sparsity) +
                                " outside 0..100");
  }
}

linalg::SparsityPattern Empty(int n, int64_t nonzeros) {
  linalg::SparsityPattern p;
  p.rows = p.cols = n;
  p.column_starts.reserve(static_cast<size_t>(n) + 1);
  p.row_indices.reserve(static_cast<size_t>(nonzeros));
  p.column_starts.push_back(0);
  return p;
}

void EndColumn(linalg::SparsityPattern& p) {
  p.column_starts.push_back(static_cast<int>(p.row_indices.size()));
}

linalg::SparsityPattern Random(int n, int64_t wanted, uint64_t key,
                               const std::atomic<bool>* cancel) {
  linalg::SparsityPattern p = Empty(n, wanted);
  const int64_t nn = static_cast<int64_t>(n) * n;
  Selection pick(key, nn - n, wanted - n);
  for (int j = 0; j < n; ++j) {
    ThrowIfCancelled(cancel);  // a column of n = 20000 draws takes well under a millisecond
    for (int i = 0; i < n; ++i) {
      if (i == j || pick.Next()) p.row_indices.push_back(i);
    }
    EndColumn(p);
  }
  return p;
}

linalg::SparsityPattern Banded(int n, int sparsity, int64_t wanted,
                               const std::atomic<bool>* cancel) {
  linalg::SparsityPattern p = Empty(n, wanted);
  const int k = BandHalfWidth(n, sparsity);
  const int64_t rest = wanted - BandNonzeros(n, k);
  const int d = k + 1;  // the partly filled diagonal pair (rest > 0 implies d <= n - 1)
  const int64_t lower = (rest + 1) / 2;  // entries (j + d, j), j < lower
  const int64_t upper = rest / 2;        // entries (i, i + d), i < upper
  for (int j = 0; j < n; ++j) {
    ThrowIfCancelled(cancel);
    if (j - d >= 0 && j - d < upper) p.row_indices.push_back(j - d);
    for (int i = std::max(0, j - k); i <= std::min(n - 1, j + k); ++i) p.row_indices.push_back(i);
    if (j < lower && j + d < n) p.row_indices.push_back(j + d);
    EndColumn(p);
  }
  return p;
}

linalg::SparsityPattern Block(int n, int sparsity, int64_t wanted, uint64_t key,
                              const std::atomic<bool>* cancel) {
  linalg::SparsityPattern p = Empty(n, wanted);
  const int b = BlockSize(n, sparsity);
  const int64_t structure = BlockNonzeros(n, b);
  if (structure > wanted) {
    // b = 1 and fewer than 2n - 1 entries: the diagonal and the top of the sub-diagonal.
    const int64_t sub = wanted - n;
    for (int j = 0; j < n; ++j) {
      p.row_indices.push_back(j);
      if (j < sub) p.row_indices.push_back(j + 1);
      EndColumn(p);
    }
    return p;
  }
  const int64_t nn = static_cast<int64_t>(n) * n;
  Selection pick(key, nn - structure, wanted - structure);
  for (int j = 0; j < n; ++j) {
    ThrowIfCancelled(cancel);
    for (int i = 0; i < n; ++i) {
      if (InBlockStructure(i, j, b) || pick.Next()) p.row_indices.push_back(i);
    }
    EndColumn(p);
  }
  return p;
}

}  // namespace

int64_t TargetNonzeros(int n, int sparsity) {
  const int64_t nn = static_cast<int64_t>(n) * n;
  const int64_t wanted = ((100 - sparsity) * nn + 50) / 100;
  return std::clamp<int64_t>(wanted, n, nn);
}

int64_t BandNonzeros(int n, int k) {
  const int64_t kk = k;
  return n + 2 * kk * n - kk * (kk + 1);
}

int BandHalfWidth(int n, int sparsity) {
  const int64_t wanted = TargetNonzeros(n, sparsity);
  int k = 0;
  while (k + 1 <= n - 1 && BandNonzeros(n, k + 1) <= wanted) ++k;
  return k;
}

int64_t BlockNonzeros(int n, int b) {
  int64_t total = 0;
  int64_t previous = 0;  // size of the block before
  for (int start = 0; start < n; start += b) {
    const int64_t size = std::min(b, n - start);
    total += size * size + size * previous;
    previous = size;
  }
  return total;
}

int BlockSize(int n, int sparsity) {
  const int64_t wanted = TargetNonzeros(n, sparsity);
  int best = 1;
  int64_t best_count = -1;
  for (int b = 1; b <= n; ++b) {
    const int64_t count = BlockNonzeros(n, b);
    if (count <= wanted && count > best_count) {
      best = b;
      best_count = count;
    }
  }
  return best;
}

const char* ToString(Pattern pattern) {
  switch (pattern) {
    case Pattern::kRandom:
      return "random";
    case Pattern::kBanded:
      return "banded";
    case Pattern::kBlock:
      return "block";
  }
  return "random";
}

bool ParsePattern(const std::string& text, Pattern* pattern) {
  for (Pattern p : {Pattern::kRandom, Pattern::kBanded, Pattern::kBlock}) {
    if (text == ToString(p)) {
      *pattern = p;
      return true;
    }
  }
  return false;
}

linalg::SparsityPattern MakePattern(int n, int sparsity, Pattern pattern, uint64_t seed,
                                    const std::atomic<bool>* cancel) {
  CheckArguments(n, sparsity);
  ThrowIfCancelled(cancel);
  const int64_t wanted = TargetNonzeros(n, sparsity);
  const uint64_t key = StreamKey(seed, Stream::kPattern);
  switch (pattern) {
    case Pattern::kBanded:
      return Banded(n, sparsity, wanted, cancel);
    case Pattern::kBlock:
      return Block(n, sparsity, wanted, key, cancel);
    case Pattern::kRandom:
      break;
  }
  return Random(n, wanted, key, cancel);
}

}  // namespace gesim::synthetic
