// usable_cores(): the cores this process may run on (its CPU affinity, as taskset or a
// container's cpuset set it; the machine's count where the affinity cannot be read), at least 1.
// parallel_for(n, work): work(i) for every i of 0 .. n-1, shared among those cores (one thread a
// core, at most n; the caller's thread is one of them), each i taken once, in no set order.
// Returns when all are done. work must be safe to call from several threads at once (each i
// writing only its own results).
#pragma once
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

#if defined(__linux__)
#include <sched.h>
#endif

namespace meshseq {

inline unsigned usable_cores() {
#if defined(__linux__)
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n > 0) return static_cast<unsigned>(n);
  }
#endif
  return std::max(1u, std::thread::hardware_concurrency());
}

template <class Work>
void parallel_for(std::size_t n, const Work& work) {
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < n; i = next++) work(i);
  };
  const unsigned threads = static_cast<unsigned>(std::min<std::size_t>(usable_cores(), n));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
}

}  // namespace meshseq
