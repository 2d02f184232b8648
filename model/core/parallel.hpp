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

// The threads of one run_jobs call, shared out among its running jobs: a job whose companions have
// finished takes their threads for its own OpenMP loops (three tests on two threads: the third runs on
// both once the second is done). Results never depend on the count, so the share may change at any step.
struct JobShare {
  int threads = 1;
  std::atomic<int> running{0};
  std::atomic<int> widest{1};  // the largest team a job ran with
};
inline thread_local JobShare* current_job_share = nullptr;

// Sets this job's OpenMP team to its fair share, threads / running jobs (at least one); outside
// run_jobs it does nothing. Cheap: System::step calls it every 256 steps.
inline void take_fair_share_of_threads() {
  JobShare* s = current_job_share;
  if (!s) return;
  const int n = std::max(1, s->threads / std::max(1, s->running.load(std::memory_order_relaxed)));
  if (n != omp_get_max_threads()) omp_set_num_threads(n);
  for (int w = s->widest.load(); n > w && !s->widest.compare_exchange_weak(w, n);) {
  }
}

// The one thread pool of the project: runs job(k) for k in [0, n) on up to `threads` threads, each job
// on its fair share of them (take_fair_share_of_threads: one thread while every worker is busy, so that
// concurrent jobs' OpenMP teams never spin against each other; more when workers fall idle), and returns
// the exception of every job that threw (empty where it did not). With stop_on_error, no job starts
// after the first failure. *widest_team, when given, receives the largest team a job ran with.
// Results never depend on `threads`.
inline std::vector<std::exception_ptr> run_jobs(int threads, std::size_t n, const std::function<void(std::size_t)>& job,
                                                bool stop_on_error = false, int* widest_team = nullptr) {
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::vector<std::thread> workers;
  const int count = std::max(1, std::min<int>(threads, static_cast<int>(n)));
  JobShare share;
  share.threads = std::max(1, threads);
  for (int w = 0; w < count; ++w)
    workers.emplace_back([&] {
      current_job_share = &share;
      omp_set_num_threads(1);
      for (std::size_t k = next++; k < n && !(stop_on_error && failed); k = next++) {
        ++share.running;
        try {
          take_fair_share_of_threads();
          job(k);
        } catch (...) {
          errors[k] = std::current_exception();
          failed = true;
        }
        --share.running;
      }
      current_job_share = nullptr;
    });
  for (auto& t : workers) t.join();
  if (widest_team) *widest_team = share.widest.load();
  return errors;
}
}  // namespace dem
