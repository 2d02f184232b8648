// Whole time steps: (A) the settled shear-box sample without bonds, (B) the bonded sample during shear,
// (C) dense packings of 1e3 ... 1e6 spheres; each with 1 and 2 threads. Counter: particle-steps per second.
#include <benchmark/benchmark.h>
#include <omp.h>

#include "experiments/workloads.hpp"

namespace {

void report(benchmark::State& state, std::size_t n, int steps_per_iteration) {
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      static_cast<double>(n) * steps_per_iteration, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["particles"] = static_cast<double>(n);
}

void BM_ShearBoxStep(benchmark::State& state) {
  const bool bonded = state.range(0) == 1;
  omp_set_num_threads(static_cast<int>(state.range(1)));
  dem::System s = dem::workloads::shear_box_sample(bonded).system;
  if (bonded) {  // workload B: shearing
    s.walls[dem::rig::upper_ring].velocity.x() = 0.83e-3;
    s.walls[dem::rig::upper_rim].velocity.x() = 0.83e-3;
  }
  for (auto _ : state) s.run(100);
  report(state, s.particles.size(), 100);
  omp_set_num_threads(omp_get_num_procs());
}
// Arguments: (bonded 0 = workload A / 1 = workload B, threads)
BENCHMARK(BM_ShearBoxStep)->Args({0, 1})->Args({0, 2})->Args({1, 1})->Args({1, 2})->Unit(benchmark::kMillisecond);

void BM_DenseStep(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(1)));
  dem::System s = dem::workloads::dense_packing(static_cast<std::size_t>(state.range(0)));
  const int steps = state.range(0) >= 100000 ? 2 : 20;
  for (auto _ : state) s.run(steps);
  report(state, s.particles.size(), steps);
  state.SetComplexityN(state.range(0));
  omp_set_num_threads(omp_get_num_procs());
}
BENCHMARK(BM_DenseStep)
    ->ArgsProduct({{1000, 10000, 100000, 1000000}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
