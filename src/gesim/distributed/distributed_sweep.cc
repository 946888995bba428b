#include "gesim/distributed/distributed_sweep.h"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "gesim/core/clock.h"
#include "gesim/core/error.h"
#include "gesim/core/sha256.h"
#include "gesim/distributed/sweep_report_message.h"
#include "gesim/store/database.h"
#include "gesim/tuning/machine_fingerprint.h"
#include "gesim/tuning/normal_mode.h"
#include "gesim/tuning/training_mode.h"

namespace gesim::distributed {

namespace {

// Rank -> 0: a report (sweep_report_message.h). Rank 0 -> rank: the next job's index, or kStop.
// Other tags than the design study's, so that a stray message of one can never pass for the
// other's.
constexpr int kTagReport = 3;
constexpr int kTagAssign = 4;
constexpr int kStop = -1;

using Kind = SweepReport::Kind;

void SendReport(const SweepReport& report) {
  const std::string bytes = EncodeSweepReport(report);
  PMPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kTagReport, MPI_COMM_WORLD);
}

void Assign(int rank, int job) { PMPI_Send(&job, 1, MPI_INT, rank, kTagAssign, MPI_COMM_WORLD); }

// One report from any rank into `bytes`: waits for it when `wait`, else returns false when none
// has arrived.
bool Receive(bool wait, std::string* bytes, int* from) {
  MPI_Status status;
  int arrived = 1;
  if (wait) {
    PMPI_Probe(MPI_ANY_SOURCE, kTagReport, MPI_COMM_WORLD, &status);
  } else {
    PMPI_Iprobe(MPI_ANY_SOURCE, kTagReport, MPI_COMM_WORLD, &arrived, &status);
  }
  if (arrived == 0) return false;
  int count = 0;
  PMPI_Get_count(&status, MPI_BYTE, &count);
  bytes->resize(static_cast<std::size_t>(count));
  PMPI_Recv(bytes->data(), count, MPI_BYTE, status.MPI_SOURCE, kTagReport, MPI_COMM_WORLD,
            MPI_STATUS_IGNORE);
  *from = status.MPI_SOURCE;
  return true;
}

// The machine this rank's jobs are recorded under: ThisMachineFingerprint(), or for the tests of
// ranks on different kinds of machines (one machine pretending to be two), that with the CPU
// named by GESIM_TEST_RANK_CPU, a variable no user sets.
const store::MachineFingerprint& RankMachine() {
  static const store::MachineFingerprint machine = [] {
    store::MachineFingerprint m = tuning::ThisMachineFingerprint();
    if (const char* cpu = std::getenv("GESIM_TEST_RANK_CPU"); cpu != nullptr && *cpu != '\0') {
      m.cpu_model = cpu;
    }
    return m;
  }();
  return machine;
}

std::string Describe(const store::MachineFingerprint& m) {
  return m.hostname.empty() ? "'" + m.cpu_model + "'" : "host " + m.hostname;
}

// A mode's jobs: planned alike on every rank, run on any, stored by rank 0. Rank 0 calls every
// method but Run under its lock, from its dispatching thread except TooSlow.
class Jobs {
 public:
  virtual ~Jobs() = default;
  virtual int count() const = 0;
  // What every rank must agree on: the same id means the same jobs in the same order.
  virtual std::string PlanId() const = 0;
  virtual bool Stored(const store::Database& database, int job) const = 0;
  // Runs `job` on this rank: a kRun or kSamples report, or kCancelled (job and machine unset).
  virtual SweepReport Run(int job) const = 0;
  // Rank 0, before any job is handed out: the database of rank 0's machine.
  virtual void Begin(store::Database& own) { static_cast<void>(own); }
  // The note leaving `job` out as too slow to time, else nullopt.
  virtual std::optional<std::string> TooSlow(int job) const {
    static_cast<void>(job);
    return std::nullopt;
  }
  virtual void Skipped(int job) = 0;                        // stored already
  virtual void LeftOut(int job, const std::string& note) {  // TooSlow said so
    static_cast<void>(job);
    static_cast<void>(note);
  }
  // A finished job's report, into the database of the machine that ran it.
  virtual void Store(store::Database& database, const SweepReport& report) = 0;
  virtual void Finish(const std::vector<const store::Database*>& databases, bool cancelled,
                      double seconds, run::RunOutcome* out) = 0;
};

class NormalJobs : public Jobs {
 public:
  NormalJobs(const tuning::RunnableModel& model, const run::PreparedRun& run,
             const run::RunObserver& observer)
      : model_(model),
        space_(run.space),
        options_(run::NormalSweepOptions(run, observer)),
        plan_(tuning::PlanNormalSweep(model, space_, options_)) {
    progress_.planned = count();
    outcome_.sweep = plan_.sweep;
    outcome_.planned = count();
  }
  int count() const override { return static_cast<int>(plan_.jobs.size()); }
  std::string PlanId() const override { return plan_.sweep + " jobs=" + std::to_string(count()); }
  bool Stored(const store::Database& database, int job) const override {
    return database.HasRun(Job(job).key);
  }
  SweepReport Run(int job) const override {
    SweepReport report;
    std::optional<store::RunRecord> record =
        tuning::RunSweepJob(model_, space_, plan_, Job(job), options_);
    report.kind = record ? Kind::kRun : Kind::kCancelled;
    if (record) report.run = std::move(*record);
    return report;
  }
  void Skipped(int job) override {
    ++outcome_.skipped;
    Progress(job, nullptr);
  }
  void Store(store::Database& database, const SweepReport& report) override {
    store::RunRecord record = report.run;
    const store::RunKey& key = Job(report.job).key;
    if (record.key.configuration != key.configuration || record.key.repetition != key.repetition ||
        record.key.sweep != key.sweep || record.key.model_hash != key.model_hash) {
      throw Error("a run of configuration " + record.key.configuration + ", repetition " +
                  std::to_string(record.key.repetition) + " reported as job " +
                  std::to_string(report.job));
    }
    record.id = database.InsertRun(record);
    ++outcome_.ran;
    if (!record.ok) ++outcome_.failed;
    Progress(report.job, &record);
  }
  void Finish(const std::vector<const store::Database*>& databases, bool cancelled, double seconds,
              run::RunOutcome* out) override {
    store::RunFilter filter;
    filter.sweep = outcome_.sweep;
    filter.model_hash = model_.record().hash;
    for (const store::Database* database : databases) {
      std::vector<store::RunRecord> runs = database->Runs(filter);  // that machine's
      outcome_.runs.insert(outcome_.runs.end(), runs.begin(), runs.end());
    }
    outcome_.best = tuning::BestRun(outcome_.runs);
    outcome_.cancelled = cancelled;
    outcome_.seconds = seconds;
    out->normal = std::move(outcome_);
    out->cancelled = cancelled;
    out->ok = !cancelled && out->normal.best.has_value();
  }

 private:
  const tuning::SweepJob& Job(int job) const {
    return plan_.jobs.at(static_cast<std::size_t>(job));
  }
  void Progress(int job, const store::RunRecord* record) {
    ++progress_.done;
    progress_.configuration =
        &space_.configurations[static_cast<std::size_t>(Job(job).configuration)];
    progress_.repetition = Job(job).repetition;
    progress_.skipped = record == nullptr;
    progress_.run = record;
    if (options_.progress) options_.progress(progress_);
  }

  const tuning::RunnableModel& model_;
  const tuning::ConfigurationSpace& space_;
  tuning::SweepOptions options_;
  tuning::SweepPlan plan_;
  tuning::SweepProgress progress_;
  tuning::SweepOutcome outcome_;
};

class TrainingJobs : public Jobs {
 public:
  TrainingJobs(const tuning::RunnableModel& model, const run::PreparedRun& run,
               const run::RunObserver& observer)
      : model_(model),
        options_(run::TrainingRunOptions(run, observer)),
        jobs_(tuning::PlanTraining(model, run.space, options_)) {
    outcome_.planned = count();
  }
  int count() const override { return static_cast<int>(jobs_.size()); }
  std::string PlanId() const override {
    std::string keys;
    for (const auto& j : jobs_) keys += j.key + "\n";
    return "training " + Sha256Hex(keys).substr(0, 16) + " jobs=" + std::to_string(count());
  }
  bool Stored(const store::Database& database, int job) const override {
    return database.HasTrainingJob(Job(job).key);
  }
  SweepReport Run(int job) const override {
    tuning::TrainingJobResult result = tuning::RunTrainingJob(model_, Job(job), options_);
    SweepReport report;
    report.kind = result.cancelled ? Kind::kCancelled : Kind::kSamples;
    report.samples = std::move(result.samples);
    report.text = std::move(result.note);
    return report;
  }
  void Begin(store::Database& own) override {
    known_ = own.TrainingSamples(false);
    guard_ = tuning::CostModel::Fit(known_);
  }
  std::optional<std::string> TooSlow(int job) const override {
    return tuning::TooSlowNote(model_, Job(job), guard_, options_);
  }
  void Skipped(int job) override {
    ++outcome_.skipped;
    Progress(job, true);
  }
  void LeftOut(int job, const std::string& note) override {
    ++outcome_.too_slow;
    outcome_.notes.push_back(note);
    Progress(job, false);
  }
  void Store(store::Database& database, const SweepReport& report) override {
    if (!report.text.empty()) outcome_.notes.push_back(report.text);
    if (!report.samples.empty()) {
      database.InsertTrainingSamples(Job(report.job).key, report.samples);
      ++outcome_.ran;
      outcome_.samples += static_cast<int>(report.samples.size());
      known_.insert(known_.end(), report.samples.begin(), report.samples.end());
      guard_ = tuning::CostModel::Fit(known_);
    }
    Progress(report.job, false);
  }
  void Finish(const std::vector<const store::Database*>& /*databases*/, bool cancelled,
              double seconds, run::RunOutcome* out) override {
    outcome_.cancelled = cancelled;
    outcome_.seconds = seconds;
    out->training = std::move(outcome_);
    out->cancelled = cancelled;
    out->ok = !cancelled;
  }

 private:
  const tuning::TrainingJob& Job(int job) const { return jobs_.at(static_cast<std::size_t>(job)); }
  void Progress(int job, bool skipped) {
    ++done_;
    if (options_.progress) options_.progress(done_, count(), Job(job), skipped);
  }

  const tuning::RunnableModel& model_;
  tuning::TrainingOptions options_;
  std::vector<tuning::TrainingJob> jobs_;
  std::vector<store::TrainingSample> known_;  // the slow-job guard's samples
  tuning::CostModel guard_;
  int done_ = 0;
  tuning::TrainingOutcome outcome_;
};

// A rank other than 0: says it is ready (with its plan's id), runs what it is given, reports,
// until told to stop.
void Worker(MpiSession& session, const Jobs& jobs) {
  const store::MachineFingerprint& machine = RankMachine();
  SweepReport hello;
  hello.machine = machine;
  hello.text = jobs.PlanId();
  SendReport(hello);
  while (true) {
    int k = kStop;
    PMPI_Recv(&k, 1, MPI_INT, 0, kTagAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (k == kStop) {
      session.MarkPeersReleased();
      return;
    }
    SweepReport report;
    try {
      report = jobs.Run(k);
    } catch (const std::exception& e) {
      report = SweepReport();
      report.kind = Kind::kFailed;
      report.text = e.what();
    } catch (...) {
      report = SweepReport();
      report.kind = Kind::kFailed;
      report.text = "an unknown exception";
    }
    report.job = k;
    report.machine = machine;
    SendReport(report);
  }
}

// Rank 0's shared state: the dispatcher (the calling thread, the only one calling MPI and the
// database) and the local runner thread take jobs from `pending` and queue what finished in
// `finished`, under `mutex`.
struct Dispatch {
  std::mutex mutex;
  std::vector<int> pending;  // the jobs not stored yet, in plan order
  std::size_t next = 0;
  std::size_t done = 0;  // of `pending`: stored or left out
  bool stop = false;
  std::string error;  // the first failure on another rank
  std::exception_ptr local_error;
  struct Entry {
    SweepReport report;
    bool left_out = false;  // report.text is the too-slow note
  };
  std::vector<Entry> finished;
};

run::RunOutcome Lead(MpiSession& session, const tuning::RunnableModel& model,
                     const run::PreparedRun& run, const run::RunObserver& observer, Jobs& jobs) {
  const auto start = SteadyClock::now();
  const std::string name = run.plan.mode == run::Mode::kNormal ? "normal sweep" : "training";

  // Every other rank first says it is ready, with its machine and its plan.
  std::vector<store::MachineFingerprint> machines(static_cast<std::size_t>(session.size()));
  machines[0] = RankMachine();
  std::string refusal;
  const std::string plan_id = jobs.PlanId();
  for (int n = 1; n < session.size(); ++n) {
    std::string bytes;
    int from = 0;
    Receive(true, &bytes, &from);
    try {
      const SweepReport hello = DecodeSweepReport(bytes);
      machines[static_cast<std::size_t>(from)] = hello.machine;
      if (hello.kind != Kind::kReady) {
        if (refusal.empty()) refusal = "rank " + std::to_string(from) + " did not start alike";
      } else if (hello.text != plan_id && refusal.empty()) {
        refusal = "rank " + std::to_string(from) + " (" + Describe(hello.machine) +
                  ") plans other jobs (" + hello.text + ") than rank 0 (" + Describe(machines[0]) +
                  ": " + plan_id +
                  "); run the ranks on machines of one kind, or fix the space in the model's "
                  "scripts section (maxThreads, threads, backends) so that every rank plans the "
                  "same";
      }
    } catch (const Error& e) {
      if (refusal.empty()) refusal = "rank " + std::to_string(from) + ": " + e.what();
    }
  }

  // Rank 0's machine first, then one connection per other kind of machine.
  std::map<std::string, std::unique_ptr<store::Database>> by_key;
  std::vector<const store::Database*> databases;
  const auto database_of = [&](const store::MachineFingerprint& m) -> store::Database& {
    auto it = by_key.find(m.Key());
    if (it == by_key.end()) {
      auto db = std::make_unique<store::Database>(store::Database::Open(run.plan.database, m));
      databases.push_back(db.get());
      it = by_key.emplace(m.Key(), std::move(db)).first;
    }
    return *it->second;
  };
  Dispatch g;
  try {
    if (!refusal.empty()) throw Error(name + ": " + refusal);
    for (const auto& m : machines) database_of(m);
    store::Database& own = database_of(machines[0]);
    own.StoreModel(model.record());
    jobs.Begin(own);
    for (int k = 0; k < jobs.count(); ++k) {
      const bool stored =
          std::any_of(databases.begin(), databases.end(),
                      [&](const store::Database* db) { return jobs.Stored(*db, k); });
      if (stored) {
        jobs.Skipped(k);
      } else {
        g.pending.push_back(k);
      }
    }
  } catch (...) {
    for (int r = 1; r < session.size(); ++r) Assign(r, kStop);
    session.MarkPeersReleased();
    throw;
  }

  const auto cancelled = [&] { return observer.cancel != nullptr && observer.cancel->load(); };
  // The next job to hand out, or kStop; under g.mutex. Jobs too slow to time are left out here.
  const auto take = [&]() -> int {
    while (!g.stop && !cancelled() && g.next < g.pending.size()) {
      const int k = g.pending[g.next++];
      if (std::optional<std::string> note = jobs.TooSlow(k)) {
        Dispatch::Entry entry;
        entry.report.job = k;
        entry.report.text = std::move(*note);
        entry.left_out = true;
        g.finished.push_back(std::move(entry));
        continue;
      }
      return k;
    }
    return kStop;
  };
  // Stores what finished; under g.mutex, on this thread.
  const auto drain = [&] {
    std::vector<Dispatch::Entry> entries;
    entries.swap(g.finished);
    for (auto& e : entries) {
      ++g.done;
      if (e.left_out) {
        jobs.LeftOut(e.report.job, e.report.text);
      } else {
        jobs.Store(database_of(e.report.machine), e.report);
      }
    }
  };

  // The ready reports are answered first: each other rank its first job.
  int running = session.size() - 1;
  for (int r = 1; r < session.size(); ++r) {
    int k;
    {
      std::lock_guard<std::mutex> lock(g.mutex);
      k = take();
    }
    Assign(r, k);
    if (k == kStop) --running;
  }

  std::thread local([&] {
    const store::MachineFingerprint& machine = RankMachine();
    while (true) {
      int k;
      {
        std::lock_guard<std::mutex> lock(g.mutex);
        k = take();
      }
      if (k == kStop) return;
      try {
        SweepReport report = jobs.Run(k);
        report.job = k;
        report.machine = machine;
        std::lock_guard<std::mutex> lock(g.mutex);
        if (report.kind == Kind::kCancelled) {
          g.stop = true;
          return;
        }
        g.finished.push_back({std::move(report), false});
      } catch (...) {
        std::lock_guard<std::mutex> lock(g.mutex);
        if (!g.local_error) g.local_error = std::current_exception();
        g.stop = true;
        return;
      }
    }
  });

  // As the design study's dispatcher (distributed_study.cc): each other rank sends one report per
  // answer and has stopped once answered kStop; an exception here (a database that cannot be
  // written) stops the sweep, the ranks are still answered kStop, and it is rethrown once the
  // local thread is joined. A second one gives up on the ranks: main() then aborts the job.
  std::string bytes;
  std::exception_ptr dispatch_error;
  int unanswered = kStop;
  while (running > 0) {
    try {
      if (!dispatch_error) {
        std::lock_guard<std::mutex> lock(g.mutex);
        drain();
      }
      int rank = 0;
      if (!Receive(false, &bytes, &rank)) {
        // A nap rather than a blocking receive, which Open MPI spins on: the dispatcher must not
        // take the core the local runner needs.
        std::this_thread::sleep_for(std::chrono::microseconds(500));
        continue;
      }
      if (dispatch_error) {  // stopping: the report is dropped, the rank told to stop
        Assign(rank, kStop);
        --running;
        continue;
      }
      unanswered = rank;
      int k = kStop;
      {
        std::lock_guard<std::mutex> lock(g.mutex);
        const auto fail = [&](const std::string& what) {
          if (g.error.empty()) g.error = "rank " + std::to_string(rank) + ": " + what;
          g.stop = true;
        };
        try {
          SweepReport report = DecodeSweepReport(bytes);
          if (report.kind == Kind::kRun || report.kind == Kind::kSamples) {
            if (report.job < 0 || report.job >= jobs.count()) {
              fail("a report for job " + std::to_string(report.job) + " of " +
                   std::to_string(jobs.count()));
            } else {
              g.finished.push_back({std::move(report), false});
            }
          } else if (report.kind == Kind::kCancelled) {
            g.stop = true;
          } else if (report.kind == Kind::kFailed) {
            fail(report.text);
          } else {
            fail("a second ready report");
          }
        } catch (const Error& e) {
          fail(e.what());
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
        g.stop = true;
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
  local.join();
  if (dispatch_error) std::rethrow_exception(dispatch_error);
  {
    std::lock_guard<std::mutex> lock(g.mutex);
    drain();
  }
  if (g.local_error) std::rethrow_exception(g.local_error);
  if (!g.error.empty()) throw Error(name + ": " + g.error);
  run::RunOutcome out;
  out.mode = run.plan.mode;
  jobs.Finish(databases, g.done < g.pending.size(), SecondsSince(start), &out);
  return out;
}

}  // namespace

run::RunOutcome ExecuteRunOverRanks(MpiSession& session, const tuning::RunnableModel& model,
                                    const run::PreparedRun& run, const run::RunObserver& observer) {
  const run::Mode mode = run.plan.mode;
  if (!session.distributed() || (mode != run::Mode::kNormal && mode != run::Mode::kTraining)) {
    return run::ExecuteRun(model, run, observer);
  }
  std::unique_ptr<Jobs> jobs;
  if (mode == run::Mode::kNormal) {
    jobs = std::make_unique<NormalJobs>(model, run, observer);
  } else {
    jobs = std::make_unique<TrainingJobs>(model, run, observer);
  }
  if (session.rank() == 0) return Lead(session, model, run, observer, *jobs);
  Worker(session, *jobs);
  run::RunOutcome out;
  out.mode = mode;
  out.ok = true;
  return out;
}

}  // namespace gesim::distributed
