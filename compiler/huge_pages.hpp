// Transparent huge pages for glibc's heap, chosen at start-up.
//
// Why: sdlc's large compiles spend much of their time on first touches of
// fresh heap pages (on the 2-core VMs we measure on, 5-9 us a 4 KiB page,
// against 0.3 s of work on the vessel tree). glibc backs its heap with huge
// pages when the tunable glibc.malloc.hugetlb=1 is set, which halves those
// faults (tree 20 k to 11 k, tube 39 k to 14 k) at the same peak. glibc
// reads its tunables only from the environment at process start, so sdlc
// sets the variable and executes itself again, once, before doing anything.
//
// It does so only where it pays and changes nothing else: an input file of
// at least 1 MiB, the kernel's THP mode `madvise` (with `always` the heap
// already gets huge pages; with `never` it cannot), glibc's own allocator
// (not under a sanitizer, LD_PRELOAD or valgrind), and the user not having
// said otherwise (SDLC_HUGE_PAGES=0, or their own glibc.malloc.hugetlb).
// And only while the kernel has free 2 MB blocks for 16x the input (a
// compile peaks near 5x): where memory is fragmented, a huge-page fault
// compacts memory first (THP defrag `madvise`, Debian's default), which
// under other builds' load cost more kernel time than the faults saved.
// The outputs are byte-identical either way (a test compares).
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace sdl {

struct HugePagesContext {
  const char* glibc_tunables = nullptr;  // getenv("GLIBC_TUNABLES")
  const char* ld_preload = nullptr;
  const char* sdlc_huge_pages = nullptr;  // "0" turns the re-execution off
  std::string thp_mode;                   // the bracketed word of .../transparent_hugepage/enabled
  bool glibc_heap = true;                 // false under a sanitizer or without glibc
  unsigned long long free_huge_bytes = 0; // free memory in blocks of 2 MB or more (/proc/buddyinfo)
  std::vector<std::string> args;          // argv[1..]
};

// The value GLIBC_TUNABLES should have for the re-executed process, or none
// when sdlc should run as it was started. Reads nothing but the sizes of the
// files the arguments name: tests call it directly.
std::optional<std::string> huge_page_tunables(const HugePagesContext& context);

// Free memory in blocks of at least 2 MB, from /proc/buddyinfo's text.
unsigned long long free_huge_bytes(const std::string& buddyinfo);

// The context of this process. Reads the environment, /sys and /proc.
HugePagesContext current_huge_pages_context(int argc, char** argv);

// Executes /proc/self/exe again with huge-page tunables when
// huge_page_tunables says so; returns (and sdlc runs as it is) when it does
// not or the execution fails.
void reexec_with_huge_pages(int argc, char** argv);

// For --time-passes: "huge pages (glibc.malloc.hugetlb=1)", "the kernel's
// pages (THP always)" or "4 KiB pages".
std::string heap_page_note();

}  // namespace sdl
