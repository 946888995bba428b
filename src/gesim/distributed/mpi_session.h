// This process's part in an MPI job: MPI_Init on construction when started by a launcher
// (mpi_launch.h), MPI_Finalize on destruction; otherwise a session of one rank that never calls
// MPI. Only the thread that made the session calls MPI (MPI_THREAD_FUNNELED): the threads that
// run variants or jobs never do. One session per process, made in main() before any command.
#ifndef GESIM_DISTRIBUTED_MPI_SESSION_H_
#define GESIM_DISTRIBUTED_MPI_SESSION_H_

namespace gesim::distributed {

class MpiSession {
 public:
  // Starts MPI when StartedByMpiLauncher(); argc/argv as main() has them (MPI_Init may read
  // them). Throws gesim::Error when MPI_Init_thread fails or cannot give funneled threads.
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool started() const { return started_; }  // MPI_Init was called
  int rank() const { return rank_; }         // 0 when not started
  int size() const { return size_; }         // 1 when not started
  bool distributed() const { return size_ > 1; }

  // Ends every rank of the job at once (MPI_Abort), for an error after which the others would
  // wait forever; a no-op when MPI was not started.
  void Abort(int exit_code) const;

  // Whether every rank has been told that the distributed work is over (rank 0: it answered
  // each other rank "stop"; another rank: it was answered "stop"). A rank that ends with an error
  // before that point may leave the others waiting for it: main() then aborts the job.
  bool peers_released() const { return peers_released_; }
  void MarkPeersReleased() { peers_released_ = true; }

  // The least and the greatest of `value` over the ranks (MPI_Allreduce): every rank calls it at
  // the same point, from the thread that made the session. `value` itself without MPI.
  int MinOverRanks(int value) const;
  int MaxOverRanks(int value) const;

  // The live session of this process, or nullptr when none was made.
  static MpiSession* Current();

 private:
  bool started_ = false;
  bool peers_released_ = false;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace gesim::distributed

#endif  // GESIM_DISTRIBUTED_MPI_SESSION_H_
