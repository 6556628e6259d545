// Contracts of runtime/parallel.hpp: every index once, on any thread count,
// with the caller working too; the first exception reaches the caller and
// stops the rest early.
#include "runtime/parallel.hpp"

#include <catch2/catch.hpp>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace sdl;

TEST_CASE("parallel_for runs each index exactly once, whatever the thread count", "[parallel]") {
  for (unsigned threads : {0u, 1u, 2u, 3u, 8u})
    for (std::size_t n : {0u, 1u, 2u, 7u, 1000u}) {
      std::vector<std::atomic<int>> runs(n);
      parallel_for(n, threads, [&](std::size_t i) { ++runs[i]; });
      INFO("threads " << threads << " n " << n);
      for (std::size_t i = 0; i < n; ++i) CHECK(runs[i] == 1);
    }
}

TEST_CASE("parallel_for returns only when every index is done", "[parallel]") {
  std::atomic<int> done{0};
  parallel_for(64, 4, [&](std::size_t) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    ++done;
  });
  CHECK(done == 64);
}

TEST_CASE("parallel_for rethrows an exception to its caller and stops early", "[parallel]") {
  for (unsigned threads : {1u, 2u, 4u}) {
    std::atomic<int> ran{0};
    auto throwing = [&](std::size_t i) {
      ++ran;
      if (i == 3) throw std::runtime_error("index 3");
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    };
    INFO("threads " << threads);
    CHECK_THROWS_WITH(parallel_for(100000, threads, throwing), "index 3");
    CHECK(ran < 1000);  // not all 100,000: the others stopped
  }
}
