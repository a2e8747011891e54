// Campaigns past one machine: under `mpirun -n N`, rank 0 owns the database and hands out runs;
// the other ranks run them as child processes and send their results back; rank 0 writes them.
//
// Messages (rank 0 <-> worker): the worker asks (kAsk), rank 0 answers with a task or with an
// empty message (no runs left); the worker sends each result (kResult) as it ends and, once told
// there are no runs left and its own have ended, kDone. Rank 0 returns when every worker is done.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "interfaces/campaign/runner.hpp"

namespace pinblast {

// MPI initialised for the process's lifetime when it was started by mpirun (and the build has MPI);
// otherwise rank 0 of 1.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // Started by mpirun with more than one rank, in a build without MPI.
  bool launched_without_mpi() const { return launched_without_mpi_; }

 private:
  int rank_ = 0;
  int size_ = 1;
  bool initialised_ = false;
  bool launched_without_mpi_ = false;
};

// Rank 0: answers the workers from `next`, records their results with `started` and `finished`.
void mpi_coordinate(const MpiSession& mpi, const std::function<std::optional<RunTask>()>& next,
                    const std::function<void(const std::string&)>& started,
                    const std::function<void(const RunResult&)>& finished);

// Ranks above 0: runs what rank 0 hands out, `jobs` at once, until it has no more.
void mpi_work(const MpiSession& mpi, const PoolOptions& options);

// A result as one text message and back (also for tests).
std::string encode(const RunResult& r);
RunResult decode_result(const std::string& text);

}  // namespace pinblast
