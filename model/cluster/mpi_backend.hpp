#pragma once
// Shear tests over MPI (docs/cluster.md). Rank 0 runs the command as on one machine: it plans the tests
// in the same deterministic order, keeps the journal and checkpoints and writes every output; each test
// (or preparation) is handed, as it comes, to the next free rank among the others, which runs it and
// sends back the state, bit for bit (io/state_codec.hpp). The other ranks read no command line and
// write no file: they serve until rank 0 releases them.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "runner/backend.hpp"

namespace dem::cluster {

// Counts of the messages rank 0 exchanged, for the overhead per test.
struct Traffic {
  std::uint64_t jobs = 0, messages = 0, bytes = 0;
  double wait_s = 0.0;      // rank 0's threads waiting for a result (the time the jobs took, seen from rank 0)
  double handling_s = 0.0;  // rank 0 encoding and sending the jobs, decoding their results: its cost a job
};

// MPI_Init when the process was started by an MPI launcher (mpirun, srun: its environment says so),
// MPI_Finalize at the end; otherwise nothing (a plain run never touches MPI).
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  // Ranks > 0: runs what rank 0 sends until it releases them; returns the exit status.
  int serve(const std::atomic<bool>* stop);

 private:
  bool active_ = false;
  int rank_ = 0, size_ = 1;
};

// Rank 0's side: each of the other ranks is one slot.
class MpiBackend final : public runner::Backend {
 public:
  explicit MpiBackend(int ranks);
  ~MpiBackend() override;  // releases the other ranks
  int slots() const override { return static_cast<int>(ranks_) - 1; }
  Sample prepare(const ShearBoxConfig& c, const std::atomic<bool>* stop, const SnapshotFn& snapshot,
                 double snapshot_interval) override;
  void run(ShearTestState& state, const ShearBoxConfig& c, const ShearHooks& hooks, double checkpoint_every_s) override;
  Traffic traffic() const;

 private:
  int acquire();
  void release(int rank);
  void send(int rank, int tag, const std::string& bytes);
  void handled(std::chrono::steady_clock::time_point since);
  int ranks_;
  mutable std::mutex mutex_;
  std::condition_variable freed_;
  std::vector<int> free_;
  Traffic traffic_;
};

}  // namespace dem::cluster
