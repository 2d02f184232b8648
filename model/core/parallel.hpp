#pragma once
// OpenMP loops are split only when there is enough work: for a handful of particles (the impact and
// bond tests) the fork-join costs far more than the loop. Results never depend on this choice,
// because every loop writes each output slot from exactly one iteration; the thread-determinism test
// lowers the threshold to 1 so that every loop is split.
#include <omp.h>

#include <cstddef>

namespace dem {
inline std::size_t& parallel_threshold() {
  static std::size_t threshold = 512;
  return threshold;
}
// With one thread available there is nothing to split: the loop runs without entering OpenMP at all.
inline bool parallel_worthwhile(std::size_t iterations) {
  return iterations >= parallel_threshold() && omp_get_max_threads() > 1;
}
}  // namespace dem
