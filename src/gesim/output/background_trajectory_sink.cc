#include "gesim/output/background_trajectory_sink.h"

#include <algorithm>
#include <limits>
#include <utility>

#include "gesim/core/error.h"

namespace gesim::output {

namespace {

// What drained_ becomes when the inner sink failed: room for every row, so that an Append
// waiting for room wakes up and finds the failure.
constexpr std::int64_t kFailedDrain = std::numeric_limits<std::int64_t>::max() / 2;

}  // namespace

BackgroundTrajectorySink::BackgroundTrajectorySink(std::unique_ptr<TrajectorySink> inner,
                                                   int ring_rows)
    : inner_(std::move(inner)), ring_rows_(std::max(ring_rows, 2 * kWakeRows)) {}

BackgroundTrajectorySink::~BackgroundTrajectorySink() {
  if (!finished_) Abandon();
}

void BackgroundTrajectorySink::Begin(const TrajectoryHeader& header) {
  inner_->Begin(header);
  columns_ = header.names.size();
  const std::size_t fit = kRingBytes / (sizeof(double) * std::max<std::size_t>(columns_, 1));
  ring_rows_ = std::max(2 * kWakeRows, std::min(ring_rows_, static_cast<int>(fit)));
  ring_.assign(static_cast<std::size_t>(ring_rows_) * columns_, 0.0);
  writer_ = std::thread([this] { Drain(); });
}

void BackgroundTrajectorySink::Append(std::span<const double> row) {
  if (failed_.load(std::memory_order_acquire)) RethrowFailure();
  if (row.size() != columns_) {
    throw Error("BackgroundTrajectorySink: a row of " + std::to_string(row.size()) +
                " numbers where the header has " + std::to_string(columns_));
  }
  const std::int64_t n = appended_.load(std::memory_order_relaxed);  // this thread's alone
  std::int64_t drained = drained_.load(std::memory_order_acquire);
  while (n - drained >= ring_rows_) {
    // The writer is behind by a whole ring: make sure it is awake, then wait for room.
    wake_.fetch_add(1, std::memory_order_release);
    wake_.notify_one();
    drained_.wait(drained, std::memory_order_acquire);
    drained = drained_.load(std::memory_order_acquire);
  }
  if (failed_.load(std::memory_order_acquire)) RethrowFailure();
  std::copy(row.begin(), row.end(),
            ring_.begin() + static_cast<std::ptrdiff_t>((n % ring_rows_) * columns_));
  appended_.store(n + 1, std::memory_order_release);
  if ((n + 1) % kWakeRows == 0) {
    wake_.fetch_add(1, std::memory_order_release);
    wake_.notify_one();
  }
}

void BackgroundTrajectorySink::Drain() noexcept {
  try {
    std::int64_t drained = 0;
    for (;;) {
      const std::uint32_t seen = wake_.load(std::memory_order_acquire);
      if (dropping_.load(std::memory_order_acquire)) return;
      const std::int64_t appended = appended_.load(std::memory_order_acquire);
      for (; drained < appended; ++drained) {
        const auto at = static_cast<std::size_t>((drained % ring_rows_)) * columns_;
        inner_->Append(std::span<const double>(ring_.data() + at, columns_));
        drained_.store(drained + 1, std::memory_order_release);
        if ((drained + 1) % 64 == 0) drained_.notify_one();
      }
      drained_.notify_one();
      if (drained == appended_.load(std::memory_order_acquire)) {
        if (closing_.load(std::memory_order_acquire)) return;
        wake_.wait(seen, std::memory_order_acquire);  // returns at once if woken since `seen`
      }
    }
  } catch (...) {
    failure_ = std::current_exception();
    failed_.store(true, std::memory_order_release);
    drained_.store(kFailedDrain, std::memory_order_release);
    drained_.notify_all();
  }
}

void BackgroundTrajectorySink::Join() noexcept {
  wake_.fetch_add(1, std::memory_order_release);
  wake_.notify_one();
  if (writer_.joinable()) writer_.join();
}

void BackgroundTrajectorySink::RethrowFailure() { std::rethrow_exception(failure_); }

void BackgroundTrajectorySink::Commit(const std::string& summary_json) {
  closing_.store(true, std::memory_order_release);
  Join();
  finished_ = true;
  if (failed_.load(std::memory_order_acquire)) {
    inner_->Abandon();
    RethrowFailure();
  }
  inner_->Commit(summary_json);
}

void BackgroundTrajectorySink::Abandon() noexcept {
  if (finished_) return;
  dropping_.store(true, std::memory_order_release);
  closing_.store(true, std::memory_order_release);
  Join();
  finished_ = true;
  inner_->Abandon();
}

}  // namespace gesim::output
