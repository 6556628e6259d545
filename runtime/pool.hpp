// A pool for the per-contour arrays that are made together and freed
// together: the syntax tree's points and the IR's points, file indices and
// source offsets (freed before verify-mesh; lowering writes them over the
// tree's points when the tree is dropped after it, see Reuse).
//
// Why: from the heap, those are tens of thousands of blocks of about a
// kilobyte, made by several threads between longer-lived ones. Freed, they
// left holes that the later passes' and the checker's large arrays could
// not reuse (18 MB of the anonymous tree's heap at verify-mesh, in 1,700
// holes), so the peak stood on them until malloc_trim gave their pages back
// one madvise at a time, and the pages faulted in again afterwards. From a
// pool they sit in a few mappings, on huge pages where the kernel gives
// them, and go back to the system with one munmap each when the pool goes.
//
// A block is never given back alone: deallocate does nothing, so a vector
// that grows in a pool leaves its old buffers there until the pool goes.
// The arrays pooled are made at their final size: the parser reads a
// contour's points on the heap and keeps them in the pool once read (so an
// overstated count reserves nothing there), lowering sizes by the tree.
// Under AddressSanitizer the pool hands every block to the heap instead, so
// that overruns are still caught.
#pragma once
#include <cstddef>
#include <memory>
#include <mutex>
#include <new>
#include <type_traits>
#include <vector>

namespace sdl {

class BlockPool {
 public:
  BlockPool() = default;
  BlockPool(const BlockPool&) = delete;
  BlockPool& operator=(const BlockPool&) = delete;
  ~BlockPool();

  // Thread-safe.
  void* allocate(std::size_t bytes, std::size_t align);
  // The bytes of the system's memory the pool holds: its mappings.
  std::size_t mapped_bytes() const;

  // Storage this pool gave out, whose objects are done with, given out
  // again: while a Reuse lives, this thread's allocations from the pool are
  // carved from [base, base + bytes) while they fit, and from the pool's
  // blocks after that. Lowering writes a contour's IR arrays over its
  // syntax tree's points so (passes/input/lower_to_ir.cpp): the pages are
  // already resident, and the tree is dropped right after. One at a time
  // on a thread.
  class Reuse {
   public:
    Reuse(BlockPool& pool, void* base, std::size_t bytes) noexcept;
    ~Reuse();
    Reuse(const Reuse&) = delete;
    Reuse& operator=(const Reuse&) = delete;
  };

 private:
  struct Mapping {
    char* base = nullptr;
    std::size_t size = 0;
  };
  Mapping map(std::size_t size);

  mutable std::mutex mutex_;
  std::vector<Mapping> mappings_;
  char* next_ = nullptr;  // in the last block mapping
  char* end_ = nullptr;
  std::size_t block_ = 0;  // the size of the last block mapped
  std::vector<void*> heap_blocks_;  // under AddressSanitizer
};

// A std::allocator that takes its blocks from a BlockPool, or from the heap
// when it has none (default-constructed, and every copy of a container:
// copies outlive the pool as often as not).
template <class T>
class PoolAllocator {
 public:
  using value_type = T;
  using propagate_on_container_move_assignment = std::true_type;
  using propagate_on_container_swap = std::true_type;
  using propagate_on_container_copy_assignment = std::false_type;

  PoolAllocator() noexcept = default;
  explicit PoolAllocator(BlockPool* pool) noexcept : pool_(pool) {}
  template <class U>
  PoolAllocator(const PoolAllocator<U>& o) noexcept : pool_(o.pool()) {}

  T* allocate(std::size_t n) {
    if (!pool_) return std::allocator<T>().allocate(n);
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(pool_->allocate(n * sizeof(T), alignof(T)));
  }
  // Pooled blocks go when the pool does; this never touches the pool, so a
  // container may outlive its pool as long as nothing reads it.
  void deallocate(T* p, std::size_t n) noexcept {
    if (!pool_) std::allocator<T>().deallocate(p, n);
  }
  PoolAllocator select_on_container_copy_construction() const noexcept { return PoolAllocator(); }

  BlockPool* pool() const noexcept { return pool_; }
  template <class U>
  bool operator==(const PoolAllocator<U>& o) const noexcept {
    return pool_ == o.pool();
  }

 private:
  BlockPool* pool_ = nullptr;
};

template <class T>
using PooledVector = std::vector<T, PoolAllocator<T>>;

// An empty vector whose blocks come from `pool` (the heap when null).
template <class T>
PooledVector<T> pooled_vector(BlockPool* pool) {
  return PooledVector<T>(PoolAllocator<T>(pool));
}

}  // namespace sdl
