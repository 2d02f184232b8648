#pragma once
// OpenMP loops are split only when there is enough work: for a handful of particles (the impact and
// bond tests) the fork-join costs far more than the loop. Results never depend on this choice,
// because every loop writes each output slot from exactly one iteration; the thread-determinism test
// lowers the threshold to 1 so that every loop is split.
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

namespace dem {
inline std::size_t& parallel_threshold() {
  static std::size_t threshold = 512;
  return threshold;
}
// With one thread available there is nothing to split: the loop runs without entering OpenMP at all.
inline bool parallel_worthwhile(std::size_t iterations) {
  return iterations >= parallel_threshold() && omp_get_max_threads() > 1;
}

// body(i) for every i in [0, n), in static blocks over the OpenMP threads when that is worthwhile, else
// in order on this thread without entering OpenMP: an `omp parallel for if (...)` whose condition is
// false still enters libgomp, which costs several futex system calls per loop even on one thread. Each
// i must write only its own outputs, so the bits do not depend on the choice.
template <class Body>
void for_each_index(std::size_t n, Body&& body) {
  if (!parallel_worthwhile(n)) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) body(i);
}

// pass(begin, end) over [0, n) in one contiguous block per OpenMP thread (or in one block when the work
// is too small to split). For the kernels whose items are independent: their bits do not depend on the
// thread count.
template <class Pass>
void in_thread_blocks(std::size_t n, const Pass& pass) {
  if (!parallel_worthwhile(n)) return pass(std::size_t{0}, n);
#pragma omp parallel
  {
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num()), T = static_cast<std::size_t>(omp_get_num_threads());
    pass(n * t / T, n * (t + 1) / T);
  }
}

// The one thread pool of the project: runs job(k) for k in [0, n) on up to `threads` threads, each
// job on one thread (no OpenMP team of its own: teams of concurrent jobs spin against each other on a
// loaded machine), and returns the exception of every job that threw (empty where it did not). With
// stop_on_error, no job starts after the first failure. Results never depend on `threads`.
inline std::vector<std::exception_ptr> run_jobs(int threads, std::size_t n, const std::function<void(std::size_t)>& job,
                                                bool stop_on_error = false) {
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::vector<std::thread> workers;
  const int count = std::max(1, std::min<int>(threads, static_cast<int>(n)));
  for (int w = 0; w < count; ++w)
    workers.emplace_back([&] {
      omp_set_num_threads(1);
      for (std::size_t k = next++; k < n && !(stop_on_error && failed); k = next++) {
        try {
          job(k);
        } catch (...) {
          errors[k] = std::current_exception();
          failed = true;
        }
      }
    });
  for (auto& t : workers) t.join();
  return errors;
}
}  // namespace dem
