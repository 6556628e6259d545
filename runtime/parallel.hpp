// Runs f(0) .. f(n-1) on up to `threads` threads (0 = all cores), each
// index exactly once, in no particular order; the first exception thrown
// stops the others early and is rethrown to the caller. Callers write results
// into per-index slots, so the output does not depend on the thread count.
#pragma once
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace sdl {

// `threads` when `work` is at least twice `min_work` per thread's share is
// worth it, else 1: starting threads costs more than small inputs take.
inline unsigned threads_for(std::size_t work, std::size_t min_work, unsigned threads) {
  return work < 2 * min_work ? 1u : threads;
}

// A thread count as options give it (0 = all cores) as a number of threads.
inline unsigned resolve_threads(unsigned threads) {
  return threads ? threads : std::max(1u, std::thread::hardware_concurrency());
}

template <typename F>
void parallel_for(std::size_t n, unsigned threads, F&& f) {
  threads = resolve_threads(threads);
  threads = static_cast<unsigned>(std::clamp<std::size_t>(threads, 1, std::max<std::size_t>(n, 1)));
  if (threads == 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(threads);
  auto work = [&](unsigned t) {
    try {
      for (std::size_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < n;) f(i);
    } catch (...) {
      errors[t] = std::current_exception();
      next.store(n);  // stop the others early
    }
  };
  // The caller works too: one thread fewer to start, and its share
  // allocates on the main heap, which grows in large steps on huge pages
  // where a thread's arena grows a page at a time.
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace sdl
