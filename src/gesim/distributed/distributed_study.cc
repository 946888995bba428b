#include "gesim/distributed/distributed_study.h"

#include <mpi.h>

#include <chrono>
#include <exception>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/distributed/study_row_message.h"

namespace gesim::distributed {

namespace {

namespace fs = std::filesystem;

// Rank -> 0: a report, its first byte the kind. Rank 0 -> rank: the next variant, or kStop.
constexpr int kTagReport = 1;
constexpr int kTagAssign = 2;
constexpr int kStop = -1;
constexpr char kReady = 'R';      // first message: give me a variant
constexpr char kRow = 'V';        // then the row (study_row_message.h)
constexpr char kCancelled = 'C';  // this rank's variant was cancelled
constexpr char kFailed = 'E';     // then the exception's text

void Send(const std::string& bytes) {
  PMPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kTagReport, MPI_COMM_WORLD);
}

void Assign(int rank, int k) { PMPI_Send(&k, 1, MPI_INT, rank, kTagAssign, MPI_COMM_WORLD); }

run::VariantRunOptions VariantOptions(const std::string& work, int k,
                                      const run::StudyOptions& options) {
  run::VariantRunOptions run;
  run.out_dir = (fs::path(work) / std::to_string(k)).string();
  run.keep_files = options.trajectories;
  run.cancel = options.cancel;
  return run;
}

// A rank other than 0: asks, runs, reports, until told to stop.
run::StudyOutcome Worker(MpiSession& session, const run::DesignStudy& study,
                         const run::StudyOptions& options) {
  const std::string work =
      (fs::path(options.out_dir) / (options.trajectories ? "variants" : ".running")).string();
  Send(std::string(1, kReady));
  while (true) {
    int k = kStop;
    PMPI_Recv(&k, 1, MPI_INT, 0, kTagAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (k == kStop) {
      session.MarkPeersReleased();
      break;
    }
    std::string report;
    try {
      run::VariantOutcome v = study.RunVariant(k, VariantOptions(work, k, options));
      report = v.cancelled ? std::string(1, kCancelled) : kRow + EncodeStudyRow(v.row);
    } catch (const std::exception& e) {
      report = kFailed + std::string(e.what());
    } catch (...) {
      report = kFailed + std::string("an unknown exception");
    }
    Send(report);
  }
  return {};
}

// Rank 0's shared state: the dispatcher (this thread, the only one calling MPI) and the local
// runner thread take indices from `next` and store rows under `mutex`.
struct Gather {
  std::mutex mutex;
  int next = 0;
  int done = 0;
  bool stop = false;
  std::string error;  // the first failure, on any rank
  std::exception_ptr local_error;
  std::vector<output::StudyRow> rows;
};

// The study with rank 0's backend choice on every rank: each rank prepared the study itself,
// and auto's choice for a large group rests on timings that may differ from rank to rank.
run::DesignStudy WithRankZerosBackends(const run::DesignStudy& study) {
  std::string text = study.backends().empty() ? std::string() : study.backends().front();
  int size = static_cast<int>(text.size());
  PMPI_Bcast(&size, 1, MPI_INT, 0, MPI_COMM_WORLD);
  text.resize(static_cast<std::size_t>(size));
  PMPI_Bcast(text.data(), size, MPI_CHAR, 0, MPI_COMM_WORLD);
  run::DesignStudy shared = study;
  shared.UseBackends(text.empty() ? std::vector<std::string>() : std::vector<std::string>{text});
  return shared;
}

}  // namespace

run::StudyOutcome RunStudyOverRanks(MpiSession& session, const run::DesignStudy& given,
                                    const run::StudyOptions& options) {
  if (!session.distributed()) return run::RunStudy(given, options);
  const run::DesignStudy study = WithRankZerosBackends(given);
  if (session.rank() != 0) return Worker(session, study, options);

  run::StudyOutcome outcome;
  const int total = static_cast<int>(study.variants().size());
  Gather g;
  g.rows.resize(static_cast<std::size_t>(total));
  const auto cancelled = [&] { return options.cancel != nullptr && options.cancel->load(); };
  // The next index to hand out, or kStop; under g.mutex.
  const auto take = [&]() -> int {
    if (g.stop || cancelled() || g.next >= total) return kStop;
    return g.next++;
  };
  const auto store = [&](output::StudyRow row) {
    const int k = row.variant;
    g.rows[static_cast<std::size_t>(k)] = std::move(row);
    ++g.done;
    if (options.on_variant) options.on_variant(g.done, total, g.rows[static_cast<std::size_t>(k)]);
  };

  // The folder is made before any index goes out, so no rank writes into an earlier study's.
  std::string work;
  std::exception_ptr setup_error;
  try {
    work = run::PrepareStudyFolder(options, &outcome);
  } catch (...) {
    setup_error = std::current_exception();
    g.stop = true;
  }

  std::thread local;
  if (!setup_error) {
    local = std::thread([&] {
      while (true) {
        int k;
        {
          std::lock_guard<std::mutex> lock(g.mutex);
          k = take();
        }
        if (k == kStop) return;
        try {
          run::VariantOutcome v = study.RunVariant(k, VariantOptions(work, k, options));
          std::lock_guard<std::mutex> lock(g.mutex);
          if (v.cancelled) {
            g.stop = true;
            return;
          }
          store(std::move(v.row));
        } catch (...) {
          std::lock_guard<std::mutex> lock(g.mutex);
          if (!g.local_error) g.local_error = std::current_exception();
          g.stop = true;
          return;
        }
      }
    });
  }

  // Each other rank sends one report per message it is answered with; it has stopped once it
  // was answered kStop. An exception here (no memory for a report, the progress callback
  // throwing) must not leave the local thread joinable, nor the ranks waiting: it stops the
  // study, the ranks are still answered kStop as far as that goes, and it is rethrown once the
  // local thread is joined. A second one (a report that cannot be received) gives up on the ranks:
  // main() then aborts the job.
  int running = session.size() - 1;
  std::string bytes;
  std::exception_ptr dispatch_error;
  int unanswered = kStop;  // a rank whose report was received and not yet answered
  while (running > 0) {
    try {
      int arrived = 0;
      MPI_Status status;
      PMPI_Iprobe(MPI_ANY_SOURCE, kTagReport, MPI_COMM_WORLD, &arrived, &status);
      if (arrived == 0) {
        // Polling with a nap rather than a blocking receive, which Open MPI spins on: the
        // dispatcher must not take the core the local runner needs.
        std::this_thread::sleep_for(std::chrono::microseconds(500));
        continue;
      }
      int count = 0;
      PMPI_Get_count(&status, MPI_BYTE, &count);
      bytes.resize(static_cast<std::size_t>(count));
      PMPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, kTagReport, MPI_COMM_WORLD,
                MPI_STATUS_IGNORE);
      const int rank = status.MPI_SOURCE;
      if (dispatch_error) {  // stopping: the report is dropped, the rank told to stop
        Assign(rank, kStop);
        --running;
        continue;
      }
      unanswered = rank;
      int k = kStop;
      {
        std::lock_guard<std::mutex> lock(g.mutex);
        const char kind = bytes.empty() ? '\0' : bytes[0];
        const auto fail = [&](const std::string& what) {
          if (g.error.empty()) g.error = "rank " + std::to_string(rank) + ": " + what;
          g.stop = true;
        };
        if (kind == kRow) {
          try {
            output::StudyRow row = DecodeStudyRow(std::string_view(bytes).substr(1));
            if (row.variant < 0 || row.variant >= total) {
              fail("a row for variant " + std::to_string(row.variant) + " of " +
                   std::to_string(total));
            } else {
              store(std::move(row));
            }
          } catch (const Error& e) {
            fail(e.what());
          }
        } else if (kind == kCancelled) {
          g.stop = true;
        } else if (kind == kFailed) {
          fail(bytes.substr(1));
        } else if (kind != kReady) {
          fail("an unknown report");
        }
        k = take();
      }
      Assign(rank, k);
      unanswered = kStop;
      if (k == kStop) --running;
    } catch (...) {
      if (dispatch_error) break;
      dispatch_error = std::current_exception();
      try {
        std::lock_guard<std::mutex> lock(g.mutex);
        g.stop = true;  // the local thread stops after its variant; every rank is answered kStop
      } catch (...) {
        break;
      }
      if (unanswered != kStop) {
        Assign(unanswered, kStop);
        unanswered = kStop;
        --running;
      }
    }
  }
  if (running == 0) session.MarkPeersReleased();
  if (local.joinable()) local.join();

  if (setup_error) std::rethrow_exception(setup_error);
  if (!options.trajectories) {
    std::error_code ec;
    fs::remove_all(fs::path(options.out_dir) / ".running", ec);  // best effort, as RunStudy
  }
  if (dispatch_error) std::rethrow_exception(dispatch_error);
  if (g.local_error) std::rethrow_exception(g.local_error);
  if (!g.error.empty()) throw Error("design study: " + g.error);
  if (g.done < total) {
    outcome.cancelled = true;
    return outcome;
  }
  run::FinishStudy(study, options, std::move(g.rows), &outcome);
  return outcome;
}

}  // namespace gesim::distributed
