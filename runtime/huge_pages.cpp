// Large blocks on transparent huge pages. A compile of millions of
// triangles touches hundreds of MB of fresh memory once; with 4 KB pages
// every first touch is a page fault, and on a virtual machine those cost
// about as much as the work done on the memory (the 2000 x 400 tube under
// --fit: 0.45 s of system time in 2.7 s). Where the kernel's policy is
// "madvise" (Debian's default), a block of 2 MB or more is advised as
// huge-page memory before anyone touches it, so its aligned interior faults
// in 2 MB at a time. The block stays glibc's (malloc'd, freed by the default
// operator delete); nothing else changes. Not under the sanitizers, which
// bring their own operator new.
#if defined(__linux__) && !defined(SDLC_NO_HUGE_PAGES)
#if defined(__SANITIZE_ADDRESS__)
#define SDLC_NO_HUGE_PAGES 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer)
#define SDLC_NO_HUGE_PAGES 1
#endif
#endif
#endif

#if defined(__linux__) && !defined(SDLC_NO_HUGE_PAGES)
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <new>

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;

void advise_huge(void* p, std::size_t n) {
  const auto begin = reinterpret_cast<std::uintptr_t>(p), end = begin + n;
  const std::uintptr_t lo = (begin + kHugePage - 1) & ~(kHugePage - 1), hi = end & ~(kHugePage - 1);
  if (lo < hi) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);  // advice: failure changes nothing
}

void* allocate(std::size_t n) {
  void* p = std::malloc(n > 0 ? n : 1);
  while (!p) {  // as the default operator new: the handler may free memory
    std::new_handler h = std::get_new_handler();
    if (!h) throw std::bad_alloc();
    h();
    p = std::malloc(n > 0 ? n : 1);
  }
  if (n >= kHugePage) advise_huge(p, n);
  return p;
}

}  // namespace

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
#endif
