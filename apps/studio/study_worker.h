// Runs a design study (gesim/run/design_study.h: run::RunStudy, what `gesim sweep` runs) on its
// own thread, so the window never waits for it. The GUI thread reads the progress (variants
// done of planned) with Poll(); Cancel() sets the flag the library checks between variants and
// between steps, and a cancelled study writes no table. The destructor cancels and joins: the
// thread never outlives its owner. Nothing Qt runs on the worker thread.
#ifndef GESIM_APPS_STUDIO_STUDY_WORKER_H_
#define GESIM_APPS_STUDIO_STUDY_WORKER_H_

#include <atomic>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "gesim/run/design_study.h"

namespace gesim::studio {

class StudyWorker {
 public:
  struct Snapshot {
    bool running = false;
    bool finished = false;  // ended since Start (read once by Poll, then false)
    int done = 0;           // variants run
    int total = 0;
    // When finished: the outcome (its table in the design's order, the files written), or the
    // error that ended the study (an unwritable folder, say).
    bool ok = false;
    bool cancelled = false;
    std::string error;
  };

  StudyWorker() = default;
  StudyWorker(const StudyWorker&) = delete;
  StudyWorker& operator=(const StudyWorker&) = delete;
  ~StudyWorker();

  // Runs `study` (prepared, its base model coherent) as `options` say (their cancel flag and
  // progress callback are the worker's); false when one runs already. `wake` is called on the
  // worker thread when the study ends.
  bool Start(run::DesignStudy study, run::StudyOptions options, std::function<void()> wake);
  void Cancel() { cancel_ = true; }
  Snapshot Poll();  // joins the thread once it has finished
  bool running() const { return running_; }
  // The last finished study's outcome (empty before one finished).
  const std::optional<run::StudyOutcome>& outcome() const { return outcome_; }

 private:
  void Run();

  std::optional<run::DesignStudy> study_;
  run::StudyOptions options_;
  std::function<void()> wake_;
  std::thread thread_;
  std::atomic<bool> cancel_{false};
  std::atomic<bool> running_{false};
  std::atomic<int> done_{0};
  int total_ = 0;
  std::mutex mutex_;  // guards the fields below until Poll joins
  bool finished_ = false;
  bool ok_ = false;
  bool cancelled_ = false;
  std::string error_;
  std::optional<run::StudyOutcome> result_;   // written by the worker
  std::optional<run::StudyOutcome> outcome_;  // handed to the GUI thread by Poll
};

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_STUDY_WORKER_H_
