#include "cluster/mpi_backend.hpp"

#include <mpi.h>
#include <omp.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <set>
#include <stdexcept>
#include <thread>

#include "io/state_codec.hpp"

namespace dem::cluster {

namespace {
// Rank 0 to a worker: a job, a request to stop it, or the release. A worker to rank 0, about its job:
// progress, a snapshot, a checkpoint, then exactly one of result or error.
enum Tag : int { prepare_job = 1, test_job, stop_job, quit, progress, snapshot, checkpoint, result, error };
enum class Failure : std::uint8_t { simulation, interrupted, invalid_argument, other };

struct Packer {
  std::string b;
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    b.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    b.append(s);
  }
};
struct Unpacker {
  const std::string& b;
  std::size_t at = 0;
  void need(std::size_t n) const {
    if (at + n > b.size()) throw std::runtime_error("a truncated MPI message");
  }
  template <class T>
  T pod() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, b.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  std::string str() {
    const auto n = pod<std::uint64_t>();
    need(n);
    std::string s = b.substr(at, n);
    at += n;
    return s;
  }
};

void send_bytes(int rank, int tag, const std::string& bytes) {
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error("an MPI message of " + std::to_string(bytes.size()) + " bytes is beyond MPI's int count");
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, rank, tag, MPI_COMM_WORLD);
}

// The next message from `rank` (any tag), polled with short sleeps rather than MPI's busy wait, so that
// a rank waiting does not take a core from one that computes. between(): called while none is there.
template <class Between>
std::string receive(int rank, int& tag, Between&& between) {
  MPI_Message msg;
  MPI_Status status;
  int found = 0;
  for (;;) {
    MPI_Improbe(rank, MPI_ANY_TAG, MPI_COMM_WORLD, &found, &msg, &status);
    if (found) break;
    between();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  std::string bytes(static_cast<std::size_t>(count), '\0');
  MPI_Mrecv(bytes.data(), count, MPI_BYTE, &msg, &status);
  tag = status.MPI_TAG;
  return bytes;
}

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

// The phase names of Progress are string literals; a received one is kept for the run.
const char* interned(const std::string& name) {
  static std::mutex m;
  static std::set<std::string> names;
  const std::lock_guard<std::mutex> lock(m);
  return names.insert(name).first->c_str();
}

std::string encode_system(const System& s) { return io::encode_sample(Sample{s, {}}, ""); }

// A job's failure: what it was, its message as thrown, and (a shear test stopped by a guard) its state.
void send_failure(Failure kind, const std::string& what, const std::string& state = "") {
  Packer k;
  k.pod(kind);
  k.str(what);
  k.str(state);
  send_bytes(0, error, k.b);
}

// The worker's side of one job: runs it and sends its messages; a failure becomes an error message.
class Job {
 public:
  explicit Job(const std::atomic<bool>* signal) : signal_(signal) {}

  void prepare(const std::string& payload) {
    Unpacker u{payload};
    const ShearBoxConfig c = io::decode_config(u.str(), "a preparation sent by rank 0");
    const double interval = u.pod<double>();
    const bool frames = u.pod<bool>();
    const SnapshotFn frame = [&](const System& s, double t) { send_snapshot(0, t, s); };
    // A stop asked while it runs (by rank 0 or a signal) is watched beside it: the preparation is
    // interrupted as on one machine (and redone on resume).
    std::atomic<bool> done{false};
    std::thread watch([&] {
      while (!done && !stopped_) {
        poll_stop();
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    });
    Sample sample;
    try {
      sample = prepare_sample(c, &stopped_, frames ? frame : SnapshotFn{}, interval);
    } catch (...) {
      done = true;
      watch.join();
      throw;
    }
    done = true;
    watch.join();
    send_bytes(0, result, io::encode_sample(sample, ""));
  }

  void test(const std::string& payload) {
    Unpacker u{payload};
    const ShearBoxConfig c = io::decode_config(u.str(), "a test sent by rank 0");
    ShearTestState st = io::decode_shear_state(u.str(), "a test sent by rank 0", nullptr);
    const double checkpoint_every = u.pod<double>();
    const double interval = u.pod<double>();
    const auto wants = u.pod<std::uint8_t>();
    using clock = std::chrono::steady_clock;
    ShearHooks hooks;
    auto last_progress = clock::now() - std::chrono::hours(1);
    if (wants & 1)
      hooks.progress = [&](const Progress& p) {
        if (clock::now() - last_progress < std::chrono::seconds(1)) return;
        last_progress = clock::now();
        Packer k;
        k.str(p.phase);
        for (double v : {p.fraction, p.steps_per_s, p.eta_s, p.shear_force_N, p.normal_force_N}) k.pod(v);
        send_bytes(0, progress, k.b);
      };
    if (wants & 2) hooks.snapshot = [&](const System& s, double t) { send_snapshot(0, t, s); };
    if (wants & 4) hooks.load_snapshot = [&](const System& s, double t) { send_snapshot(1, t, s); };
    hooks.snapshot_interval = interval;
    const auto every = std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(checkpoint_every));
    auto next = clock::now() + every;
    std::uint64_t calls = 0;
    hooks.checkpoint_due = [&] {
      if (++calls % 256 != 0) return false;
      poll_stop();
      if (stopped_) return false;  // the next pause point sees the stop: one checkpoint, then Interrupted
      if (!(checkpoint_every > 0.0) || clock::now() < next) return false;
      next = clock::now() + every;
      return true;
    };
    if (wants & 8) hooks.checkpoint = [&](const ShearTestState& s) { send_bytes(0, checkpoint, io::encode_shear_state(s, "")); };
    hooks.stop = &stopped_;
    try {
      continue_shear_test(st, c, hooks);
    } catch (const SimulationError& e) {  // a guard stopped it: the records up to the stop go back too
      send_failure(Failure::simulation, e.what(), io::encode_shear_state(st, ""));
      return;
    }
    send_bytes(0, result, io::encode_shear_state(st, ""));
  }

 private:
  void send_snapshot(std::uint8_t which, double t, const System& s) {
    Packer k;
    k.pod(which);
    k.pod(t);
    k.str(encode_system(s));
    send_bytes(0, snapshot, k.b);
  }
  // A stop asked by rank 0, or by a signal to this process.
  void poll_stop() {
    if (signal_ && signal_->load()) stopped_ = true;
    int found = 0;
    MPI_Iprobe(0, stop_job, MPI_COMM_WORLD, &found, MPI_STATUS_IGNORE);
    if (found) {
      MPI_Recv(nullptr, 0, MPI_BYTE, 0, stop_job, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      stopped_ = true;
    }
  }
  const std::atomic<bool>* signal_;
  std::atomic<bool> stopped_{false};
};

}  // namespace

Session::Session(int& argc, char**& argv) {
  if (!launched_by_mpi()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_MULTIPLE, &provided);
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (provided < MPI_THREAD_MULTIPLE && size_ > 1) {
    if (rank_ == 0)
      std::fprintf(stderr, "shearbox: this MPI library gives thread level %d; rank 0 needs MPI_THREAD_MULTIPLE (%d) to "
                           "wait for several ranks at once\n", provided, MPI_THREAD_MULTIPLE);
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
}

Session::~Session() {
  if (active_) MPI_Finalize();
}

int Session::serve(const std::atomic<bool>* stop) {
  // One thread a job, as on one machine (core/parallel.hpp, run_jobs): ranks share the cores by
  // processes, not by OpenMP teams that would spin against each other.
  omp_set_num_threads(1);
  for (;;) {
    int tag = 0;
    const std::string payload = receive(0, tag, [] {});
    if (tag == quit) return 0;
    if (tag == stop_job) continue;  // for a job that had finished before it arrived
    Job job(stop);
    try {
      if (tag == prepare_job) job.prepare(payload);
      else if (tag == test_job) job.test(payload);
      else throw std::runtime_error("an MPI message with tag " + std::to_string(tag) + ", which no job has");
    } catch (const SimulationError& e) {
      send_failure(Failure::simulation, e.what());
    } catch (const Interrupted& e) {
      send_failure(Failure::interrupted, e.what());
    } catch (const std::invalid_argument& e) {
      send_failure(Failure::invalid_argument, e.what());
    } catch (const std::exception& e) {
      send_failure(Failure::other, e.what());
    } catch (...) {
      send_failure(Failure::other, "rank " + std::to_string(rank_) + ": a job failed with an unknown error");
    }
  }
}

MpiBackend::MpiBackend(int ranks) : ranks_(ranks) {
  for (int r = ranks - 1; r >= 1; --r) free_.push_back(r);
}

MpiBackend::~MpiBackend() {
  for (int r = 1; r < ranks_; ++r) MPI_Send(nullptr, 0, MPI_BYTE, r, quit, MPI_COMM_WORLD);
}

Traffic MpiBackend::traffic() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return traffic_;
}

int MpiBackend::acquire() {
  std::unique_lock<std::mutex> lock(mutex_);
  freed_.wait(lock, [&] { return !free_.empty(); });
  const int r = free_.back();
  free_.pop_back();
  ++traffic_.jobs;
  return r;
}

void MpiBackend::release(int rank) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(rank);
  }
  freed_.notify_one();
}

void MpiBackend::handled(std::chrono::steady_clock::time_point since) {
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
  const std::lock_guard<std::mutex> lock(mutex_);
  traffic_.handling_s += s;
}

void MpiBackend::send(int rank, int tag, const std::string& bytes) {
  send_bytes(rank, tag, bytes);
  const std::lock_guard<std::mutex> lock(mutex_);
  ++traffic_.messages;
  traffic_.bytes += bytes.size();
}

namespace {
std::string origin(int rank) { return "a message from rank " + std::to_string(rank); }

// Rank 0's side of one job on `rank`: every message until the result, each handed to `on`; asks the
// rank to stop its job once *stop is set; a failure there is thrown here as what it was.
// If `on` fails (a checkpoint that cannot be written), the job is stopped and its end awaited, so that
// the rank is free when it is given the next one, and the failure is thrown.
// A shear test that a guard stopped fills *partial with its state (its records up to the stop).
template <class On>
std::string converse(int rank, const std::atomic<bool>* stop, Traffic& traffic, std::mutex& m, On&& on,
                     ShearTestState* partial = nullptr) {
  const auto t0 = std::chrono::steady_clock::now();
  bool asked = false;
  std::exception_ptr failed;
  for (;;) {
    int tag = 0;
    std::string bytes;
    try {
      bytes = receive(rank, tag, [&] {
        if (stop && stop->load() && !asked) {
          MPI_Send(nullptr, 0, MPI_BYTE, rank, stop_job, MPI_COMM_WORLD);
          asked = true;
        }
      });
    } catch (const std::exception& e) {  // the rank's job is in an unknown state: it cannot be given another
      std::fprintf(stderr, "shearbox: rank 0 could not receive a message from rank %d (%s); ending the job (continue "
                           "it with --resume)\n", rank, e.what());
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
    {
      const std::lock_guard<std::mutex> lock(m);
      ++traffic.messages;
      traffic.bytes += bytes.size();
      if (tag == result || tag == error)
        traffic.wait_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    if (failed && (tag == result || tag == error)) std::rethrow_exception(failed);
    if (tag == result) return bytes;
    if (tag == error) {
      Unpacker u{bytes};
      const auto kind = u.pod<Failure>();
      const std::string what = u.str();
      const std::string state = u.str();
      if (partial && !state.empty()) *partial = io::decode_shear_state(state, origin(rank), nullptr);
      switch (kind) {
        case Failure::simulation: throw SimulationError(what);
        case Failure::interrupted: throw Interrupted(what);
        case Failure::invalid_argument: throw std::invalid_argument(what);
        default: throw std::runtime_error(what);
      }
    }
    if (failed) continue;
    try {
      on(tag, bytes);
    } catch (...) {
      failed = std::current_exception();
      if (!asked) MPI_Send(nullptr, 0, MPI_BYTE, rank, stop_job, MPI_COMM_WORLD);
      asked = true;
    }
  }
}
}  // namespace

Sample MpiBackend::prepare(const ShearBoxConfig& c, const std::atomic<bool>* stop, const SnapshotFn& frame,
                           double interval) {
  const int r = acquire();
  try {
    const auto t0 = std::chrono::steady_clock::now();
    Packer k;
    k.str(io::encode_config(c));
    k.pod(interval);
    k.pod(static_cast<bool>(frame));
    send(r, prepare_job, k.b);
    handled(t0);
    std::string bytes = converse(r, stop, traffic_, mutex_, [&](int tag, const std::string& m) {
      if (tag != snapshot) return;
      Unpacker u{m};
      u.pod<std::uint8_t>();
      const double t = u.pod<double>();
      frame(io::decode_sample(u.str(), origin(r), nullptr).system, t);
    });
    const auto t1 = std::chrono::steady_clock::now();
    Sample s = io::decode_sample(std::move(bytes), origin(r), nullptr);
    handled(t1);
    release(r);
    return s;
  } catch (...) {
    release(r);
    throw;
  }
}

void MpiBackend::run(ShearTestState& state, const ShearBoxConfig& c, const ShearHooks& hooks, double checkpoint_every_s) {
  const int r = acquire();
  try {
    const auto t0 = std::chrono::steady_clock::now();
    Packer k;
    k.str(io::encode_config(c));
    k.str(io::encode_shear_state(state, ""));
    k.pod(checkpoint_every_s);
    k.pod(hooks.snapshot_interval);
    k.pod(static_cast<std::uint8_t>((hooks.progress ? 1 : 0) | (hooks.snapshot ? 2 : 0) | (hooks.load_snapshot ? 4 : 0) |
                                    (hooks.checkpoint ? 8 : 0)));
    send(r, test_job, k.b);
    handled(t0);
    std::string bytes = converse(r, hooks.stop, traffic_, mutex_, [&](int tag, const std::string& m) {
      Unpacker u{m};
      if (tag == progress) {
        Progress p{};
        p.phase = interned(u.str());
        for (double* v : {&p.fraction, &p.steps_per_s, &p.eta_s, &p.shear_force_N, &p.normal_force_N}) *v = u.pod<double>();
        hooks.progress(p);
      } else if (tag == snapshot) {
        const auto which = u.pod<std::uint8_t>();
        const double t = u.pod<double>();
        const System s = io::decode_sample(u.str(), origin(r), nullptr).system;
        (which == 1 ? hooks.load_snapshot : hooks.snapshot)(s, t);
      } else if (tag == checkpoint) {
        hooks.checkpoint(io::decode_shear_state(m, origin(r), nullptr));
      }
    }, &state);
    const auto t1 = std::chrono::steady_clock::now();
    state = io::decode_shear_state(std::move(bytes), origin(r), nullptr);
    handled(t1);
    release(r);
  } catch (...) {
    release(r);
    throw;
  }
}

}  // namespace dem::cluster
