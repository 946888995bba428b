#include "study_worker.h"

#include <exception>
#include <new>
#include <utility>

namespace gesim::studio {

StudyWorker::~StudyWorker() {
  cancel_ = true;
  if (thread_.joinable()) thread_.join();
}

bool StudyWorker::Start(run::DesignStudy study, run::StudyOptions options,
                        std::function<void()> wake) {
  if (running_) return false;
  if (thread_.joinable()) thread_.join();  // the previous study, finished but not polled yet
  total_ = static_cast<int>(study.variants().size());
  study_ = std::move(study);
  options_ = std::move(options);
  options_.cancel = &cancel_;
  // From the worker threads, one at a time: an atomic count only.
  options_.on_variant = [this](int done, int, const output::StudyRow&) { done_ = done; };
  wake_ = std::move(wake);
  cancel_ = false;
  done_ = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    finished_ = false;
    ok_ = false;
    cancelled_ = false;
    error_.clear();
    result_.reset();
  }
  running_ = true;
  thread_ = std::thread([this] { Run(); });
  return true;
}

void StudyWorker::Run() {
  std::optional<run::StudyOutcome> result;
  std::string error;
  try {
    result = run::RunStudy(*study_, options_);
  } catch (const std::bad_alloc&) {
    error = "out of memory; try fewer variants or threads";
  } catch (const std::exception& e) {
    error = e.what();
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    finished_ = true;
    cancelled_ = result && result->cancelled;
    ok_ = result && !result->cancelled;
    error_ = std::move(error);
    result_ = std::move(result);
  }
  running_ = false;
  if (wake_) wake_();
}

StudyWorker::Snapshot StudyWorker::Poll() {
  Snapshot s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s.finished = finished_;
    s.ok = ok_;
    s.cancelled = cancelled_;
    s.error = error_;
    if (finished_ && result_) outcome_ = std::move(result_);
    result_.reset();
    finished_ = false;
  }
  s.done = done_;
  s.total = total_;
  if (s.finished && thread_.joinable()) thread_.join();
  s.running = running_;
  return s;
}

}  // namespace gesim::studio
