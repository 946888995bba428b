#include "gesim/distributed/distributed_levels.h"

#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gesim/core/argument_error.h"
#include "gesim/core/clock.h"
#include "gesim/core/machine.h"
#include "gesim/distributed/interconnect.h"
#include "gesim/distributed/level_assignment.h"
#include "gesim/distributed/level_cost_model.h"
#include "gesim/exec/backend_choice.h"
#include "gesim/exec/devices.h"
#include "gesim/exec/synthetic_workload.h"

namespace gesim::distributed {

namespace {

constexpr int kTagSolution = 21;
constexpr int kTagFailure = 22;
constexpr std::size_t kLine = 128;

// One group's timings, written only by the thread that solves it.
struct alignas(kLine) GroupSlot {
  RoutineTimes times;
  double wall = 0.0;
};

struct alignas(kLine) ThreadSlot {
  std::exception_ptr error;
};

// The collectives this run uses; without MPI (a session of one rank that never started it, as in
// the unit tests) each is the identity.
void SumDoubles(bool mpi, const double* in, double* out, int n) {
  if (mpi) {
    PMPI_Allreduce(in, out, n, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  } else {
    std::copy(in, in + n, out);
  }
}

void SumDoublesToRankZero(bool mpi, const double* in, double* out, int n) {
  if (mpi) {
    PMPI_Reduce(in, out, n, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
  } else {
    std::copy(in, in + n, out);
  }
}

int ReduceInt(bool mpi, int value, MPI_Op op) {
  int out = value;
  if (mpi) PMPI_Allreduce(&value, &out, 1, MPI_INT, op, MPI_COMM_WORLD);
  return out;
}

// A vector received after a level: group `group`'s solution from rank `from`, into the receive
// buffer at `offset`.
struct Receive {
  int group = 0;
  int from = 0;
  int doubles = 0;
  std::size_t offset = 0;
};

// What this rank does each step, made before the first one (the step loop allocates nothing).
struct RankPlan {
  int levels = 0;
  int threads = 1;
  std::vector<int> order;  // own groups by (level, thread)
  std::vector<int> begin;  // levels * threads + 1 offsets into order
  std::vector<LevelMessage> sends;
  std::vector<int> send_begin;  // levels + 1 offsets into sends
  std::vector<Receive> receives;
  std::vector<int> receive_begin;  // levels + 1 offsets into receives
  std::vector<double> buffer;      // every received vector
  std::vector<MPI_Request> requests;
};

RankPlan MakeRankPlan(const std::vector<exec::GroupNode>& groups, const std::vector<int>& owner,
                      const std::vector<double>& work, int rank, int threads) {
  RankPlan p;
  p.threads = threads;
  for (const auto& g : groups) p.levels = std::max(p.levels, g.level + 1);
  p.begin.push_back(0);
  for (int level = 0; level < p.levels; ++level) {
    std::vector<int> mine;
    std::vector<double> costs;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      if (groups[g].level == level && owner[g] == rank) {
        mine.push_back(static_cast<int>(g));
        costs.push_back(work[g]);
      }
    }
    const std::vector<int> thread = AssignBalanced(costs, threads);
    for (int t = 0; t < threads; ++t) {
      for (std::size_t i = 0; i < mine.size(); ++i) {
        if (thread[i] == t) p.order.push_back(mine[i]);
      }
      p.begin.push_back(static_cast<int>(p.order.size()));
    }
  }
  const std::vector<LevelMessage> messages = LevelMessages(groups, owner);
  p.send_begin.push_back(0);
  p.receive_begin.push_back(0);
  std::size_t offset = 0;
  std::size_t most = 0;
  for (int level = 0; level < p.levels; ++level) {
    for (const LevelMessage& m : messages) {
      if (groups[static_cast<std::size_t>(m.group)].level != level) continue;
      if (m.from == rank) p.sends.push_back(m);
      if (m.to == rank) {
        p.receives.push_back({m.group, m.from, m.doubles, offset});
        offset += static_cast<std::size_t>(m.doubles);
      }
    }
    p.send_begin.push_back(static_cast<int>(p.sends.size()));
    p.receive_begin.push_back(static_cast<int>(p.receives.size()));
    most = std::max(
        most, static_cast<std::size_t>((p.send_begin[level + 1] - p.send_begin[level]) +
                                       (p.receive_begin[level + 1] - p.receive_begin[level])));
  }
  p.buffer.assign(offset, 0.0);
  p.requests.assign(std::max<std::size_t>(most, 1), MPI_REQUEST_NULL);
  return p;
}

// After `level`: this rank's solved groups to the ranks that own their successors, theirs to it.
// Called by the session's thread only; the tags and the order (group order on both sides, MPI's
// non-overtaking rule) pair every send with its receive.
void Exchange(RankPlan& p, const exec::SyntheticWorkload& workload, int level) {
  int n = 0;
  for (int i = p.receive_begin[level]; i < p.receive_begin[level + 1]; ++i) {
    const Receive& r = p.receives[static_cast<std::size_t>(i)];
    PMPI_Irecv(p.buffer.data() + r.offset, r.doubles, MPI_DOUBLE, r.from, kTagSolution,
               MPI_COMM_WORLD, &p.requests[static_cast<std::size_t>(n++)]);
  }
  for (int i = p.send_begin[level]; i < p.send_begin[level + 1]; ++i) {
    const LevelMessage& m = p.sends[static_cast<std::size_t>(i)];
    const std::span<const double> x = workload.Solution(m.group);
    PMPI_Isend(x.data(), m.doubles, MPI_DOUBLE, m.to, kTagSolution, MPI_COMM_WORLD,
               &p.requests[static_cast<std::size_t>(n++)]);
  }
  if (n > 0) PMPI_Waitall(n, p.requests.data(), MPI_STATUSES_IGNORE);
}

struct LoopOutcome {
  int completed = 0;
  bool failed = false;     // on any rank
  bool cancelled = false;  // on any rank
  bool failed_here = false;
  int team = 1;
  double wall = 0.0;
  std::exception_ptr error;  // what this rank threw
};

// The time-step loop of this rank: one OpenMP team for the run, the session's thread its
// thread 0 (MPI_THREAD_FUNNELED).
LoopOutcome RunSteps(bool mpi, exec::SyntheticWorkload& workload,
                     const exec::ExecutionOptions& options, RankPlan& plan, int steps,
                     std::vector<GroupSlot>& slots) {
  const int threads = plan.threads;
  const bool timed = options.time_routines;
  std::vector<ThreadSlot> thread_slots(static_cast<std::size_t>(threads));
  std::atomic<bool> failed_here{false};
  LoopOutcome out;
  int stop = steps > 0 ? 0 : 1;
  const SteadyClock::time_point start = SteadyClock::now();
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const int team = omp_get_num_threads();
    ThreadSlot& mine = thread_slots[static_cast<std::size_t>(t)];
    if (t == 0) out.team = team;
    for (int step = 1; stop == 0; ++step) {
      if (t == 0) workload.BeginStep();
#pragma omp barrier
      for (int level = 0; level < plan.levels; ++level) {
        for (int slot = t; slot < threads; slot += team) {
          const std::size_t k = static_cast<std::size_t>(level) * threads + slot;
          for (int i = plan.begin[k]; i < plan.begin[k + 1]; ++i) {
            const int g = plan.order[static_cast<std::size_t>(i)];
            bool ok = false;
            try {
              if (timed) {
                GroupSlot& gs = slots[static_cast<std::size_t>(g)];
                const SteadyClock::time_point s = SteadyClock::now();
                ok = workload.SolveGroup(g, &gs.times);
                gs.wall += SecondsSince(s);
              } else {
                ok = workload.SolveGroup(g, nullptr);
              }
            } catch (...) {
              if (!mine.error) mine.error = std::current_exception();
            }
            if (!ok) failed_here.store(true, std::memory_order_relaxed);
          }
        }
#pragma omp barrier
        if (t == 0) Exchange(plan, workload, level);
#pragma omp barrier
      }
      if (t == 0) {
        // Failure and cancel, agreed by every rank: all stop after the same step.
        int flags = (failed_here.load(std::memory_order_relaxed) ? 1 : 0) |
                    (options.cancel != nullptr && options.cancel->load() ? 2 : 0);
        const int any = ReduceInt(mpi, flags, MPI_BOR);
        if ((any & 1) != 0) {
          out.failed = true;
          stop = 1;
        } else {
          out.completed = step;
          if (options.after_step) options.after_step(step);
          if (step >= steps) {
            stop = 1;
          } else if ((any & 2) != 0) {
            out.cancelled = true;
            stop = 1;
          }
        }
      }
#pragma omp barrier
    }
  }
  out.wall = SecondsSince(start);
  out.failed_here = failed_here.load();
  for (const ThreadSlot& s : thread_slots) {
    if (s.error && !out.error) out.error = s.error;
  }
  return out;
}

// One step of each of this rank's groups, timed (seconds; 0 for the others'): the fastest of
// three, or the first when it took over 0.1 s, so that a descheduled moment does not make a
// small group look large. Runs on this thread with the groups' implicit threads; the workload
// is Initialised again afterwards.
std::vector<double> TimeOwnGroups(exec::SyntheticWorkload& workload, const std::vector<int>& owner,
                                  int rank) {
  std::vector<double> seconds(owner.size(), 0.0);
  for (std::size_t g = 0; g < owner.size(); ++g) {
    if (owner[g] != rank) continue;
    for (int round = 0; round < 3; ++round) {
      const SteadyClock::time_point s = SteadyClock::now();
      workload.SolveGroup(static_cast<int>(g), nullptr);
      const double took = SecondsSince(s);
      seconds[g] = round == 0 ? took : std::min(seconds[g], took);
      if (took > 0.1) break;
    }
  }
  return seconds;
}

std::string Micro(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", seconds * 1e6);
  return text;
}

std::string GainText(double gain) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", gain);
  return text;
}

}  // namespace

run::SyntheticExecution ExecuteDistributedLevels(MpiSession& session, exec::Workload& workload,
                                                 const exec::ExecutionOptions& options,
                                                 LevelsPolicy policy) {
  auto* synthetic = dynamic_cast<exec::SyntheticWorkload*>(&workload);
  if (synthetic == nullptr) {
    throw ArgumentError("distributed levels run synthetic scenarios only; '" + workload.name() +
                        "' is a mechanism");
  }
  const exec::Configuration& config = options.configuration;
  if (config.gpus > 0) {
    throw ArgumentError("configuration '" + config.Key() +
                        "': distributed levels run on the CPU; set gpus to 0");
  }
  const int ranks = session.size();
  const int rank = session.rank();
  const bool mpi = session.started();
  exec::CheckMachineFits(config, ThisMachine().logical_cores, 0, options.allow_oversubscription);
  const std::vector<exec::GroupNode>& groups = workload.groups();
  model::CheckDag(groups);
  const exec::BackendChoice choice = exec::BackendChoice::Parse({config.backend});
  choice.Validate(groups);
  const std::vector<std::string> backends = choice.Assign(groups);

  // Ownership by predicted work: the same on every rank without a message.
  const synthetic::SyntheticSystem& system = synthetic->system();
  const std::vector<Routine> routines = system.routines();
  std::vector<double> work(groups.size());
  for (std::size_t g = 0; g < groups.size(); ++g) {
    work[g] = PredictedGroupWork(groups[g].size, groups[g].sparsity, routines,
                                 system.scenario().n_int_iter);
  }
  const std::vector<int> owner = AssignGroupsToRanks(groups, work, ranks);

  // Set up on every rank, then measure: each rank its own groups, all the interconnect.
  workload.set_cancel(options.cancel);
  const SteadyClock::time_point init_start = SteadyClock::now();
  workload.Prepare(backends, config.implicit_threads, std::vector<int>(groups.size(), -1));
  const auto cancelled_now = [&] { return options.cancel != nullptr && options.cancel->load(); };
  int cancelled = cancelled_now() ? 1 : 0;
  std::vector<double> own(groups.size(), 0.0);
  if (cancelled == 0) {
    workload.Initialise();
    // One rank at a time: each group's seconds as on a rank with the machine to itself (what the
    // cost model assumes), not slowed by the other ranks' timing on shared cores.
    for (int r = 0; r < ranks; ++r) {
      if (r == rank && !cancelled_now()) own = TimeOwnGroups(*synthetic, owner, rank);
      if (mpi) PMPI_Barrier(MPI_COMM_WORLD);
    }
    workload.Initialise();  // back to t = 0 after the timed step
    cancelled = cancelled_now() ? 1 : 0;
  }
  const double initialise_seconds = SecondsSince(init_start);
  std::vector<double> seconds(groups.size(), 0.0);
  SumDoubles(mpi, own.data(), seconds.data(), static_cast<int>(own.size()));
  const Interconnect interconnect = MeasureInterconnect(session);
  const LevelPrediction prediction =
      PredictLevels(groups, seconds, owner, ranks, config.explicit_threads, interconnect);
  int distribute = policy == LevelsPolicy::kAlways || prediction.gain() >= kMinimumGain ? 1 : 0;
  // Rank 0's decision for all (the inputs are equal, the arithmetic too; this makes it sure).
  if (mpi) PMPI_Bcast(&distribute, 1, MPI_INT, 0, MPI_COMM_WORLD);
  const int any_cancelled = ReduceInt(mpi, cancelled, MPI_MAX);

  nlohmann::ordered_json owners = nlohmann::ordered_json::array();
  for (const int r : owner) owners.push_back(r);
  nlohmann::ordered_json measured = nlohmann::ordered_json::array();
  for (const double s : seconds) measured.push_back(s * 1e6);
  nlohmann::ordered_json json = {
      {"form", "levels"},
      {"ranks", ranks},
      {"policy", policy == LevelsPolicy::kAlways ? "always" : "when it pays"},
      {"distributed", distribute != 0},
      {"interconnect",
       {{"latency_us", interconnect.latency_s * 1e6},
        {"bandwidth_MB_per_s", interconnect.bandwidth_bytes_per_s / 1e6}}},
      {"predicted",
       {{"local_us_per_step", prediction.local_step_s * 1e6},
        {"distributed_us_per_step", prediction.distributed_step_s * 1e6},
        {"messages_us_per_step", prediction.message_step_s * 1e6},
        {"gain", prediction.gain()}}},
      {"measured_group_us_per_step", measured},
      {"owners", owners}};

  const std::string numbers = "(predicted " + Micro(prediction.local_step_s) +
                              " us/step on one rank, " + Micro(prediction.distributed_step_s) +
                              " us/step on " + std::to_string(ranks) + " ranks, of which " +
                              Micro(prediction.message_step_s) + " us messages)";
  run::SyntheticExecution out;
  if (distribute == 0) {
    session.MarkPeersReleased();  // no rank waits for another from here on
    out.note = "distributed levels do not pay on " + std::to_string(ranks) +
               " ranks: predicted gain " + GainText(prediction.gain()) + " " + numbers +
               "; ran on rank 0 alone (--distribute levels-always distributes anyway)";
    out.distribution_json = json.dump();
    if (rank == 0 && any_cancelled == 0) {
      workload.set_cancel(nullptr);
      out.result = exec::Execute(workload, options);  // exactly the one-rank run
      out.result.initialise_seconds += initialise_seconds;
    } else {
      out.result.configuration = config;
      out.result.backends = backends;
      out.result.cancelled = any_cancelled != 0;
    }
    out.checksums = workload.State();
    return out;
  }
  out.note = (policy == LevelsPolicy::kAlways && prediction.gain() < kMinimumGain
                  ? "distributed levels forced on " + std::to_string(ranks) +
                        " ranks although the predicted gain is only " + GainText(prediction.gain())
                  : "distributed levels on " + std::to_string(ranks) + " ranks: predicted gain " +
                        GainText(prediction.gain())) +
             " " + numbers;

  exec::ExecutionResult& result = out.result;
  result.configuration = config;
  result.backends = backends;
  result.chosen_backends = backends;
  if (const std::vector<std::string> chosen = workload.ChosenBackends();
      chosen.size() == groups.size()) {
    result.chosen_backends = chosen;
  }
  result.devices.assign(groups.size(), -1);
  result.initialise_seconds = initialise_seconds;
  result.explicit_threads_used = config.explicit_threads;
  result.implicit_threads_used = config.implicit_threads;
  result.group_times.assign(groups.size(), RoutineTimes{});
  result.group_wall_seconds.assign(groups.size(), 0.0);

  LoopOutcome loop;
  if (any_cancelled == 0) {
    RankPlan plan = MakeRankPlan(groups, owner, work, rank, config.explicit_threads);
    std::vector<GroupSlot> slots(groups.size());
    const int steps = options.steps < 0 ? workload.step_count() : options.steps;
    loop = RunSteps(mpi, *synthetic, options, plan, steps, slots);
    for (std::size_t g = 0; g < groups.size(); ++g) {
      result.group_times[g] = slots[g].times;
      result.group_wall_seconds[g] = slots[g].wall;
    }
  } else {
    loop.cancelled = true;
  }
  workload.set_cancel(nullptr);

  // Rank 0 gathers: each group's checksum, routine seconds and calls and wall from its owner
  // (every other rank contributes zeros, so the sums are the owner's bits).
  constexpr int kPer = 2 * kRoutineCount + 2;
  const std::vector<double> state = workload.State();
  std::vector<double> mine(groups.size() * kPer, 0.0), all(groups.size() * kPer, 0.0);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (owner[g] != rank) continue;
    double* row = mine.data() + g * kPer;
    row[0] = g < state.size() ? state[g] : 0.0;
    row[1] = result.group_wall_seconds[g];
    for (int k = 0; k < kRoutineCount; ++k) {
      row[2 + k] = result.group_times[g].seconds[static_cast<std::size_t>(k)];
      row[2 + kRoutineCount + k] =
          static_cast<double>(result.group_times[g].calls[static_cast<std::size_t>(k)]);
    }
  }
  SumDoublesToRankZero(mpi, mine.data(), all.data(), static_cast<int>(mine.size()));
  // The failure message of the lowest rank that failed, to rank 0.
  const int first_failed = ReduceInt(mpi, loop.failed_here ? rank : ranks, MPI_MIN);
  std::string failure = loop.failed_here ? workload.FailureMessage() : std::string();
  if (first_failed < ranks && first_failed != 0) {
    if (rank == first_failed) {
      PMPI_Send(failure.data(), static_cast<int>(failure.size()), MPI_CHAR, 0, kTagFailure,
                MPI_COMM_WORLD);
    } else if (rank == 0) {
      MPI_Status status;
      PMPI_Probe(first_failed, kTagFailure, MPI_COMM_WORLD, &status);
      int length = 0;
      PMPI_Get_count(&status, MPI_CHAR, &length);
      failure.assign(static_cast<std::size_t>(length), '\0');
      PMPI_Recv(failure.data(), length, MPI_CHAR, first_failed, kTagFailure, MPI_COMM_WORLD,
                MPI_STATUS_IGNORE);
    }
  }
  session.MarkPeersReleased();
  if (loop.error) std::rethrow_exception(loop.error);

  result.steps = loop.completed;
  result.cancelled = loop.cancelled;
  result.wall_seconds = loop.wall;
  result.explicit_threads_used = loop.team;
  if (loop.failed) {
    result.ok = false;
    result.failure = failure.empty() ? "a group failed on another rank" : failure;
  }
  out.checksums.assign(groups.size(), 0.0);
  if (rank == 0) {
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const double* row = all.data() + g * kPer;
      out.checksums[g] = row[0];
      result.group_wall_seconds[g] = row[1];
      for (int k = 0; k < kRoutineCount; ++k) {
        result.group_times[g].seconds[static_cast<std::size_t>(k)] = row[2 + k];
        result.group_times[g].calls[static_cast<std::size_t>(k)] =
            static_cast<long>(row[2 + kRoutineCount + k]);
      }
    }
  }
  out.distribution_json = json.dump();
  return out;
}

run::SyntheticExecutor DistributedLevelsExecutor(MpiSession& session, LevelsPolicy policy) {
  return [&session, policy](exec::Workload& workload, const exec::ExecutionOptions& options) {
    return ExecuteDistributedLevels(session, workload, options, policy);
  };
}

}  // namespace gesim::distributed
