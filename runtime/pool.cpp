#include "runtime/pool.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cassert>
#include <cstdint>
#include <cstdlib>

#include "runtime/heap.hpp"

namespace sdl {
namespace {

// Blocks double from 64 KB (a small input maps little) to 4 MB; from 2 MB
// on they are offered huge pages.
constexpr std::size_t kFirstBlock = 64 << 10;
constexpr std::size_t kLargestBlock = 4 << 20;
constexpr std::size_t kHugePage = 2 << 20;

// The storage a Reuse hands out on this thread.
struct Region {
  const BlockPool* pool = nullptr;
  std::uintptr_t next = 0, end = 0;
};
thread_local Region region;

}  // namespace

BlockPool::Reuse::Reuse(BlockPool& pool, void* base, std::size_t bytes) noexcept {
  assert(!region.pool);
  const auto at = reinterpret_cast<std::uintptr_t>(base);
  region = {&pool, at, at + bytes};
}

BlockPool::Reuse::~Reuse() { region = {}; }

BlockPool::~BlockPool() {
  for (const Mapping& m : mappings_) ::munmap(m.base, m.size);
  for (void* p : heap_blocks_) std::free(p);
}

BlockPool::Mapping BlockPool::map(std::size_t size) {
  void* p = ::mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  if (size >= kHugePage) ::madvise(p, size, MADV_HUGEPAGE);
#endif
  mappings_.push_back({static_cast<char*>(p), size});
  return mappings_.back();
}

void* BlockPool::allocate(std::size_t bytes, std::size_t align) {
  bytes = std::max<std::size_t>(bytes, 1);
  if (region.pool == this) {
    const std::uintptr_t at = (region.next + align - 1) & ~(std::uintptr_t{align} - 1);
    if (at + bytes <= region.end) {
      region.next = at + bytes;
      return reinterpret_cast<void*>(at);
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
#if !SDLC_TRIM_HEAP
  // Under a sanitizer: the heap's, block by block, so overruns are caught.
  (void)align;
  void* p = std::malloc(bytes);
  if (!p) throw std::bad_alloc();
  heap_blocks_.push_back(p);
  return p;
#else
  auto aligned = [&] { return (reinterpret_cast<std::uintptr_t>(next_) + align - 1) & ~(std::uintptr_t{align} - 1); };
  if (!next_ || aligned() + bytes > reinterpret_cast<std::uintptr_t>(end_)) {
    // A block alone for what is more than a quarter of the largest block.
    if (bytes > kLargestBlock / 4) return map((bytes + 4095) / 4096 * 4096).base;
    block_ = block_ ? std::min(2 * block_, kLargestBlock) : kFirstBlock;
    const Mapping m = map(block_);
    next_ = m.base;
    end_ = m.base + m.size;
  }
  const auto at = aligned();
  next_ = reinterpret_cast<char*>(at + bytes);
  return reinterpret_cast<void*>(at);
#endif
}

std::size_t BlockPool::mapped_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t n = 0;
  for (const Mapping& m : mappings_) n += m.size;
  return n;
}

}  // namespace sdl
