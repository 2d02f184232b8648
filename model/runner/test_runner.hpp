#pragma once
// The one way the workflows run shear tests: a Simulator turns (packing configurations, loads) into
// recorded curves; TestRunner does it on the project's thread pool (core/parallel.hpp, run_jobs), keeps
// every settled sample it has prepared, and asks an optional store (the commands' probe journal) for
// tests run before. calibrate, diagnose and synth shear through it; series runs its samples and its
// checkpointed tests on the runner's threads (for_each).
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "experiments/shear_box.hpp"
#include "runner/backend.hpp"

namespace dem::runner {

struct Curve {
  std::vector<double> displacement_m, shear_force_N;
  std::vector<double> dilation_m;  // filled by TestRunner (not kept by every simulator)
};

class Simulator {
 public:
  virtual ~Simulator() = default;
  // The prepared (settled, bonded as configured) sample of a configuration; c.seed is the packing.
  virtual Sample sample(const ShearBoxConfig& c) = 0;
  // For every configuration (a packing) and every load: the shear force against displacement, as the
  // instruments record them (through the configuration's load train, load_train.hpp).
  virtual std::vector<std::vector<Curve>> shear(const std::vector<ShearBoxConfig>& packings,
                                                const std::vector<double>& loads) = 0;
};

// Runs the tests of one call on `threads` threads (one OpenMP thread each), or on the slots of the
// default backend when it has its own (runner/backend.hpp: other processes); keeps the settled,
// unbonded sample of every (seed, settling stiffness, contact radius, friction, rolling resistance) it
// has prepared, so that probes that change only the bonds or the shear modulus of the test do not
// settle again. Results do not depend on `threads`.
class TestRunner : public Simulator {
 public:
  // A store of finished tests (the commands' probe journal): `recall` fills the curve of a test it
  // has and says so; `keep` is called (one at a time) as each test finishes, so that a stop or a
  // failing test loses only the tests still running.
  struct Store {
    std::function<bool(const ShearBoxConfig&, double load, Curve&)> recall;
    std::function<void(const ShearBoxConfig&, double load, const Curve&)> keep;
  };
  // stop: when it becomes true, running tests throw Interrupted (nullptr: never).
  explicit TestRunner(int threads, const std::atomic<bool>* stop = nullptr)
      : threads_(threads), stop_(stop), backend_(&default_backend()) {}
  void set_store(Store s) { store_ = std::move(s); }
  // Called (one at a time) as each test of a batch finishes: tests done and run in this batch, the
  // batch's size, the seconds since it started, and the tests run before it. Empty: silent.
  using Progress = std::function<void(std::size_t done, std::size_t batch, double elapsed_s, std::size_t before)>;
  void set_progress(Progress p) { progress_ = std::move(p); }
  Sample sample(const ShearBoxConfig& c) override;
  std::vector<std::vector<Curve>> shear(const std::vector<ShearBoxConfig>& packings,
                                        const std::vector<double>& loads) override;
  // job(k) for k in [0, n) on the runner's threads, each to its end; the exception of every job that
  // threw (empty where none did). For workflows that run their own kind of test (series: checkpoints).
  std::vector<std::exception_ptr> for_each(std::size_t n, const std::function<void(std::size_t)>& job) const;
  int threads() const { return threads_; }
  // Jobs run side by side: the backend's slots, or the threads when it has none of its own.
  int side_by_side() const { return backend_->slots() > 0 ? backend_->slots() : threads_; }
  // Where preparations and tests run (series: its samples and checkpointed tests).
  Backend& backend() const { return *backend_; }
  std::size_t tests_run() const { return tests_; }
  std::size_t tests_recalled() const { return recalled_; }

 private:
  const Sample& settled(const ShearBoxConfig& c);
  void settle_missing(const std::vector<ShearBoxConfig>& packings, const std::vector<bool>& needed);
  int threads_;
  const std::atomic<bool>* stop_;
  Backend* backend_;
  Store store_;
  Progress progress_;
  std::vector<std::pair<std::string, Sample>> cache_;
  std::size_t tests_ = 0, recalled_ = 0;
};

}  // namespace dem::runner
