// Growing a large array with its first touch shared among threads.
//
// Why: a page's first touch costs the kernel a fault and a zeroing, and on a
// virtual machine whose host takes back the guest's free memory (the 2-core
// VM of the README's figures), about 1.6 ms a MB of huge pages: the host
// backs each page anew. A std::vector resized on one thread pays that alone
// while the other threads wait (the tube's triangles: 32 MB, 50 ms). Two
// threads touching halves pay half each; the resize then writes pages
// already there.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstring>
#include <type_traits>
#include <vector>

#include "runtime/parallel.hpp"

namespace sdl {

// v.resize(n), its new elements value-initialised as resize makes them; for
// n of a few MB and more, their storage is first written by `threads`
// threads (0 = all cores) in chunks.
template <class T, class A>
void resize_touched(std::vector<T, A>& v, std::size_t n, unsigned threads) {
  static_assert(std::is_trivially_copyable_v<T>);
  constexpr std::size_t kChunk = std::size_t{2} << 20, kWorthIt = 2 * kChunk;
  const std::size_t old = v.size();
  if (n > old && (n - old) * sizeof(T) >= kWorthIt && resolve_threads(threads) > 1) {
    v.reserve(n);
    // Bytes of storage with no element in them yet: written as bytes only.
    auto* raw = reinterpret_cast<unsigned char*>(v.data() + old);
    const std::size_t bytes = (n - old) * sizeof(T), chunks = (bytes + kChunk - 1) / kChunk;
    parallel_for(chunks, threads, [&](std::size_t c) {
      const std::size_t at = c * kChunk;
      std::memset(raw + at, 0, std::min(kChunk, bytes - at));
    });
  }
  v.resize(n);
}

}  // namespace sdl
