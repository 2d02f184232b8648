#pragma once
// Where the shear tests of a workflow run. The local backend runs them on this process's threads; a
// backend over several processes (cluster/mpi_backend.hpp) runs each on another process and hands back
// the same bits. The workflows (TestRunner, the series) call it once per preparation and once per test,
// never per step or per contact, and plan, journal and write everything themselves.
#include <atomic>

#include "experiments/shear_box.hpp"

namespace dem::runner {

class Backend {
 public:
  virtual ~Backend() = default;
  // How many preparations or tests it runs at once: the workflows run that many jobs side by side
  // (0: as many as the workflow's own threads).
  virtual int slots() const = 0;
  // prepare_sample(c, stop, snapshot, snapshot_interval), wherever it runs; snapshot is called here.
  virtual Sample prepare(const ShearBoxConfig& c, const std::atomic<bool>* stop, const SnapshotFn& snapshot,
                         double snapshot_interval) = 0;
  // continue_shear_test(state, c, hooks), wherever it runs; every hook is called here, in order.
  // checkpoint_every_s: where the test runs elsewhere, hooks.checkpoint is called that often (wall
  // clock, and when it stops); locally hooks.checkpoint_due decides, as always.
  virtual void run(ShearTestState& state, const ShearBoxConfig& c, const ShearHooks& hooks, double checkpoint_every_s) = 0;
};

// This process: prepare_sample and continue_shear_test themselves.
class LocalBackend final : public Backend {
 public:
  int slots() const override { return 0; }
  Sample prepare(const ShearBoxConfig& c, const std::atomic<bool>* stop, const SnapshotFn& snapshot,
                 double snapshot_interval) override {
    return prepare_sample(c, stop, snapshot, snapshot_interval);
  }
  void run(ShearTestState& state, const ShearBoxConfig& c, const ShearHooks& hooks, double) override {
    continue_shear_test(state, c, hooks);
  }
};

// The backend every TestRunner made afterwards uses (the local one unless a program sets another, as
// shearbox does under mpirun). The backend must outlive those runners.
Backend& default_backend();
void set_default_backend(Backend* backend);  // nullptr: the local one again

}  // namespace dem::runner
