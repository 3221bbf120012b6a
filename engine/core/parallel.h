#pragma once
//! The one place that owns threads (OpenMP). Everything parallel in the engine goes through here.

#include <atomic>
#include <cstdint>
#include <functional>

namespace platoon {

//! Threads a parallel loop uses when asked for 0 ("all"): OpenMP's default, i.e. the cores.
int hardware_threads();

//! Runs body(i) for i in [0, n) on `threads` threads (0 = all), handing out indices dynamically.
//! Indices are claimed in increasing order; once `cancel` is set no new index starts. An exception
//! thrown by any body is caught in its worker, the loop drains, and the first one is rethrown here.
void parallel_for(std::int64_t n, int threads, const std::function<void(std::int64_t)>& body,
                  const std::atomic<bool>* cancel = nullptr);

}  // namespace platoon
