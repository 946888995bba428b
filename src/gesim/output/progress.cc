#include "gesim/output/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"

namespace gesim::output {

namespace {

// Text that is not UTF-8 (a path given on the command line) becomes U+FFFD instead of an
// exception: an event stream must never end without its `done` for one odd byte.
using Json = nlohmann::ordered_json;

constexpr double kCheckTargetS = 0.01;  // aim to read the clock about every 10 ms of work
constexpr int kBarWidth = 30;

// "1:05" or "1:02:03"; "--:--" when unknown.
void FormatDuration(double seconds, char* out, std::size_t size) {
  if (!(seconds >= 0.0) || seconds > 1e7) {
    std::snprintf(out, size, "--:--");
    return;
  }
  const long s = std::lround(seconds);
  if (s >= 3600) {
    std::snprintf(out, size, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(out, size, "%ld:%02ld", s / 60, s % 60);
  }
}

}  // namespace

ProgressStyle ParseProgressStyle(std::string_view text) {
  if (text == "bar") return ProgressStyle::kBar;
  if (text == "jsonl") return ProgressStyle::kJsonl;
  if (text == "none") return ProgressStyle::kNone;
  throw ArgumentError(
      "unknown progress style '" + std::string(text) + "'; the styles are bar, jsonl and none",
      "progress-style");
}

ProgressReporter::ProgressReporter(ProgressStyle style, std::FILE* stream, ProgressOptions options)
    : style_(style), stream_(stream), options_(options), start_(Clock::now()) {
  if (style_ == ProgressStyle::kBar && (stream_ == nullptr || ::isatty(::fileno(stream_)) == 0)) {
    style_ = ProgressStyle::kNone;
  }
  if (stream_ == nullptr) style_ = ProgressStyle::kNone;
}

double ProgressReporter::Elapsed() const {
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

void ProgressReporter::Emit(const char* text, int length) {
  if (length <= 0) return;
  std::fwrite(text, 1, static_cast<std::size_t>(length), stream_);
  std::fflush(stream_);
}

void ProgressReporter::Start(const std::string& model, int steps, double t_end, double t_incr) {
  steps_ = steps;
  start_ = Clock::now();
  stride_ = 1;
  next_check_ = 1;
  last_check_step_ = 0;
  last_check_s_ = 0.0;
  last_emit_s_ = -1.0;
  if (style_ != ProgressStyle::kJsonl) return;
  nlohmann::ordered_json event = {
      {"event", "start"}, {"model", model}, {"steps", steps}, {"t_end", t_end}, {"t_incr", t_incr}};
  const std::string line = event.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n";
  Emit(line.data(), static_cast<int>(line.size()));
}

void ProgressReporter::Check(int step, double t) {
  const double now = Elapsed();
  // Retune the stride so that the clock is read about every kCheckTargetS of work.
  const int done = step - last_check_step_;
  const double spent = now - last_check_s_;
  if (done > 0 && spent > 0.0) {
    const double per_step = spent / done;
    stride_ = static_cast<int>(std::clamp(kCheckTargetS / per_step, 1.0, 1e6));
  }
  last_check_step_ = step;
  last_check_s_ = now;
  next_check_ = step + stride_;

  if (last_emit_s_ >= 0.0 && now - last_emit_s_ < options_.min_interval_s) return;
  if (style_ == ProgressStyle::kBar && now < options_.bar_delay_s) return;
  last_emit_s_ = now;

  const double fraction = steps_ > 0 ? std::min(1.0, static_cast<double>(step) / steps_) : 1.0;
  const double remaining = fraction > 0.0 ? now * (1.0 - fraction) / fraction : -1.0;
  char buffer[256];
  int length = 0;
  if (style_ == ProgressStyle::kJsonl) {
    length = std::snprintf(buffer, sizeof(buffer),
                           "{\"event\":\"progress\",\"step\":%d,\"steps\":%d,\"t\":%.9g,"
                           "\"elapsed_s\":%.3f,\"remaining_s\":%.3f}\n",
                           step, steps_, t, now, std::max(0.0, remaining));
  } else {
    char bar[kBarWidth + 1];
    const int filled = static_cast<int>(fraction * kBarWidth);
    for (int i = 0; i < kBarWidth; ++i) bar[i] = i < filled ? '#' : '-';
    bar[kBarWidth] = '\0';
    char elapsed[32];
    char left[32];
    FormatDuration(now, elapsed, sizeof(elapsed));
    FormatDuration(remaining, left, sizeof(left));
    length =
        std::snprintf(buffer, sizeof(buffer), "\r[%s] %3d%%  step %d/%d  t=%-10.6g %s, %s left ",
                      bar, static_cast<int>(fraction * 100.0), step, steps_, t, elapsed, left);
    bar_drawn_ = true;
  }
  Emit(buffer, std::min(length, static_cast<int>(sizeof(buffer)) - 1));
}

void ProgressReporter::Failure(int step, double t, const std::string& group,
                               const std::string& kind, double residual,
                               const std::string& message) {
  if (style_ != ProgressStyle::kJsonl) return;
  using json = nlohmann::ordered_json;
  const json event = {{"event", "failure"},
                      {"step", step},
                      {"t", t},
                      {"group", group},
                      {"kind", kind},
                      {"residual", std::isfinite(residual) ? json(residual) : json()},
                      {"message", message}};
  const std::string line = event.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n";
  Emit(line.data(), static_cast<int>(line.size()));
}

void ProgressReporter::Done(std::string_view status, int steps_completed, long failures,
                            double wall_s, const std::string& out) {
  if (style_ == ProgressStyle::kJsonl) {
    nlohmann::ordered_json event = {{"event", "done"},      {"status", std::string(status)},
                                    {"steps", steps_},      {"steps_completed", steps_completed},
                                    {"failures", failures}, {"wall_s", wall_s}};
    if (!out.empty()) event["out"] = out;
    const std::string line = event.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n";
    Emit(line.data(), static_cast<int>(line.size()));
  } else if (style_ == ProgressStyle::kBar && bar_drawn_) {
    // Clear the bar: the command prints its own closing line.
    char buffer[160];
    const int length = std::snprintf(buffer, sizeof(buffer), "\r%*s\r", kBarWidth + 60, "");
    Emit(buffer, std::min(length, static_cast<int>(sizeof(buffer)) - 1));
    bar_drawn_ = false;
  }
}

}  // namespace gesim::output
