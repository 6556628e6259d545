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

namespace sdl {

inline std::atomic<bool>& freed_memory_kept() {
  static std::atomic<bool> kept{false};
  return kept;
}

// Process-wide, as glibc's own settings are (see tune_heap_for_fitting).
inline void keep_freed_memory() { freed_memory_kept() = true; }

inline void give_back_freed_memory() {
#ifdef __GLIBC__
  if (!freed_memory_kept()) malloc_trim(0);
#endif
}

}  // namespace sdl
