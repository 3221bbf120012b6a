#include "core/parallel.h"

#include <algorithm>
#include <exception>
#include <mutex>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace platoon {

int hardware_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

void parallel_for(std::int64_t n, int threads, const std::function<void(std::int64_t)>& body,
                  const std::atomic<bool>* cancel) {
  if (n <= 0) return;
  // No more threads than indices (issue 4): a sweep of 10,000 one-sample jobs forked a 2-thread
  // team per job and ran several times slower than with one thread on a busy 2-core machine.
  const int t =
      static_cast<int>(std::min<std::int64_t>(threads > 0 ? threads : hardware_threads(), n));
  std::exception_ptr first_error;
  std::mutex error_mutex;
  std::atomic<bool> failed{false};
  auto stop = [&] {
    return failed.load(std::memory_order_relaxed) ||
           (cancel && cancel->load(std::memory_order_relaxed));
  };
  // Each thread claims the next index itself and leaves as soon as the loop is stopped: with an
  // OpenMP `for` the team had to walk past every index left (issue 21: 10^8 chunks of a
  // 2^40-sample run took 12-17 s to skip after Ctrl-C).
  std::atomic<std::int64_t> next{0};
#pragma omp parallel num_threads(t)
  for (;;) {
    if (stop()) break;
    const std::int64_t i = next.fetch_add(1, std::memory_order_relaxed);
    if (i >= n) break;
    try {
      body(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!first_error) first_error = std::current_exception();
      failed.store(true, std::memory_order_relaxed);
    }
  }
  if (first_error) std::rethrow_exception(first_error);
}

}  // namespace platoon
