// A trajectory sink that hands its rows to another sink (a CSV or HDF5 writer) on a thread of
// its own, so that formatting and writing a long run's rows overlap its steps instead of adding
// to them (docs/performance.md, "Trajectory output"). The step loop's Append copies the row into
// a ring of rows sized in Begin and publishes it through an atomic index: no lock, no
// allocation, no system call except a wake-up of the writer thread every kWakeRows rows. A full
// ring (the disk slower than the steps) makes Append wait for room. A write failure on the
// thread is rethrown by the next Append or by Commit, and the inner sink is abandoned.
#ifndef GESIM_OUTPUT_BACKGROUND_TRAJECTORY_SINK_H_
#define GESIM_OUTPUT_BACKGROUND_TRAJECTORY_SINK_H_

#include <atomic>
#include <cstdint>
#include <exception>
#include <memory>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "gesim/output/trajectory_sink.h"

namespace gesim::output {

class BackgroundTrajectorySink final : public TrajectorySink {
 public:
  static constexpr int kWakeRows = 256;   // the writer thread is woken once per this many rows
  static constexpr int kRingRows = 8192;  // rows the step loop may run ahead of the writer...
  static constexpr std::size_t kRingBytes = std::size_t{8} << 20;  // ...within 8 MiB of rows

  explicit BackgroundTrajectorySink(std::unique_ptr<TrajectorySink> inner,
                                    int ring_rows = kRingRows);
  ~BackgroundTrajectorySink() override;  // abandons a file neither committed nor abandoned
  BackgroundTrajectorySink(const BackgroundTrajectorySink&) = delete;
  BackgroundTrajectorySink& operator=(const BackgroundTrajectorySink&) = delete;

  // Begins the inner sink (on the calling thread: its errors are thrown here), sizes the ring
  // (ring_rows, fewer for rows so wide that they would pass kRingBytes) and starts the writer
  // thread.
  void Begin(const TrajectoryHeader& header) override;
  void Append(std::span<const double> row) override;
  // Waits for the writer thread to write every row, then commits the inner sink.
  void Commit(const std::string& summary_json) override;
  void Abandon() noexcept override;
  const std::string& path() const override { return inner_->path(); }

 private:
  void Drain() noexcept;  // the writer thread
  void Join() noexcept;
  [[noreturn]] void RethrowFailure();

  std::unique_ptr<TrajectorySink> inner_;
  int ring_rows_;
  std::size_t columns_ = 0;
  std::vector<double> ring_;  // ring_rows_ rows of columns_ numbers
  // Written by Append (the step loop) and read by the writer thread, and the other way round;
  // on their own cache lines so that the two threads do not contend for one.
  alignas(64) std::atomic<std::int64_t> appended_{0};
  alignas(64) std::atomic<std::int64_t> drained_{0};
  alignas(64) std::atomic<std::uint32_t> wake_{0};  // bumped to wake the writer thread
  std::atomic<bool> closing_{false};                // no more rows: write what is left, then end
  std::atomic<bool> dropping_{false};               // abandoned: end without writing the rest
  std::atomic<bool> failed_{false};                 // the inner sink threw; failure_ says what
  std::exception_ptr failure_;
  std::thread writer_;
  bool finished_ = false;  // committed or abandoned
};

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_BACKGROUND_TRAJECTORY_SINK_H_
