// Freed memory between phases: given back to the system, or kept.
// Giving it back (malloc_trim) lowers the peak when the next phase allocates
// blocks of other sizes; but under --fit, whose subdivision allocates several
// times the mesh right after the checker, touching fresh pages costs more
// than the subdivision itself, so there the pages are kept.
#pragma once
#include <atomic>
#ifdef __GLIBC__
#include <malloc.h>
#endif

// Under AddressSanitizer the heap is its allocator, not glibc's: trimming
// glibc's arenas there is pointless, and with worker threads (--all) it
// broke glibc's arena bookkeeping at thread exit.
#if defined(__SANITIZE_ADDRESS__)
#define SDLC_TRIM_HEAP 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SDLC_TRIM_HEAP 0
#endif
#endif
#if !defined(SDLC_TRIM_HEAP) && defined(__GLIBC__)
#define SDLC_TRIM_HEAP 1
#endif
#ifndef SDLC_TRIM_HEAP
#define SDLC_TRIM_HEAP 0
#endif

namespace sdl {

inline std::atomic<bool>& freed_memory_kept() {
  static std::atomic<bool> kept{false};
  return kept;
}

// Process-wide, as glibc's own settings are (compiler/heap_setup.hpp).
inline void keep_freed_memory() { freed_memory_kept() = true; }

inline void give_back_freed_memory() {
#if SDLC_TRIM_HEAP
  if (!freed_memory_kept()) malloc_trim(0);
#endif
}

}  // namespace sdl
