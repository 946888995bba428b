// Progress of a run on stderr, in one of three styles:
//   bar    a one-line bar redrawn in place; only when the stream is a terminal
//   jsonl  one JSON object per line (the studio reads them):
//            {"event":"start","model":...,"steps":N,"t_end":...,"t_incr":...}
//            {"event":"progress","step":k,"steps":N,"t":...,"elapsed_s":...,"remaining_s":...}
//            {"event":"failure","step":k,"t":...,"group":...,"kind":...,"residual":...,...}
//            {"event":"done","status":...,"steps":N,"steps_completed":k,"failures":F,
//             "wall_s":...,"out":DIR}
//   none   nothing
// Update() is called every time step: it reads the clock only every few steps (a stride tuned
// to ~10 ms of work) and writes at most one update per `min_interval_s`, without allocating, so
// it never slows the loop.
#ifndef GESIM_OUTPUT_PROGRESS_H_
#define GESIM_OUTPUT_PROGRESS_H_

#include <chrono>
#include <cstdio>
#include <string>
#include <string_view>

namespace gesim::output {

enum class ProgressStyle { kBar, kJsonl, kNone };

// "bar", "jsonl" or "none"; throws ArgumentError (reason
// "progress-style") naming the value otherwise.
ProgressStyle ParseProgressStyle(std::string_view text);

struct ProgressOptions {
  double min_interval_s = 0.1;  // at most one update per interval
  double bar_delay_s = 0.3;     // the bar appears only for runs longer than this
};

class ProgressReporter {
 public:
  // A bar on a stream that is not a terminal becomes none.
  explicit ProgressReporter(ProgressStyle style, std::FILE* stream = stderr,
                            ProgressOptions options = {});

  ProgressStyle style() const { return style_; }

  void Start(const std::string& model, int steps, double t_end, double t_incr);

  // After time step `step` (1-based) at time t.
  void Update(int step, double t) {
    if (style_ == ProgressStyle::kNone || step < next_check_) return;
    Check(step, t);
  }

  // A failed step (also written when the run then stops).
  void Failure(int step, double t, const std::string& group, const std::string& kind,
               double residual, const std::string& message);

  // `status` is "ok", "failures" (continued past failures) or "stopped"; `out` the folder the
  // results went to ("" for none).
  void Done(std::string_view status, int steps_completed, long failures, double wall_s,
            const std::string& out = "");

 private:
  using Clock = std::chrono::steady_clock;
  void Check(int step, double t);
  double Elapsed() const;
  void Emit(const char* text, int length);

  ProgressStyle style_;
  std::FILE* stream_;
  ProgressOptions options_;
  int steps_ = 0;
  int stride_ = 1;
  int next_check_ = 1;
  int last_check_step_ = 0;
  Clock::time_point start_;
  double last_check_s_ = 0.0;
  double last_emit_s_ = -1.0;
  bool bar_drawn_ = false;
};

}  // namespace gesim::output

#endif  // GESIM_OUTPUT_PROGRESS_H_
