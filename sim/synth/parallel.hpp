#pragma once
// Independent evaluations of the ground synthesis spread over the cores (ground code).
#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace spinhold::synth {

/// Threads parallel_for uses by default: one per core.
inline unsigned default_threads() { return std::max(1u, std::thread::hardware_concurrency()); }

/// Calls fn(i) for i = 0 … n − 1, in contiguous blocks on up to `threads` threads (the caller
/// is one of them). fn must write only to its own i's results: then the results, and any
/// reduction the caller makes over them in index order afterwards, are the same for every
/// thread count. The first exception thrown by fn is rethrown here after all threads end.
template <typename F>
void parallel_for(std::size_t n, F fn, unsigned threads = default_threads()) {
  const std::size_t workers = std::min<std::size_t>(std::max(1u, threads), n);
  if (workers <= 1) {
    for (std::size_t i = 0; i < n; ++i) {
      fn(i);
    }
    return;
  }
  std::vector<std::exception_ptr> errors(workers);
  auto block = [&](std::size_t w) {
    try {
      for (std::size_t i = n * w / workers; i < n * (w + 1) / workers; ++i) {
        fn(i);
      }
    } catch (...) {
      errors[w] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (std::size_t w = 1; w < workers; ++w) {
    pool.emplace_back(block, w);
  }
  block(0);
  for (std::thread& t : pool) {
    t.join();
  }
  for (const std::exception_ptr& e : errors) {
    if (e) {
      std::rethrow_exception(e);
    }
  }
}

}  // namespace spinhold::synth
