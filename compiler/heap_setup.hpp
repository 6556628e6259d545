// How sdlc sets up glibc's heap for a compile, before it reads the input.
//
// Why: on the 2-core VMs we measure on, a first touch of a fresh 4 KiB page
// costs 5-9 us, and sdlc's large compiles spend much of their time there
// (8,000 faults on the vessel tree, against 0.3 s of work). Two settings cut
// them, and neither changes an output byte (tests compare):
//
// - Thresholds (set_heap_thresholds, by mallopt): by default glibc maps
//   every array over its dynamic threshold afresh and unmaps it on free, and
//   returns the heap's free top to the kernel; each phase's arrays then fault
//   in pages the phase before just gave back. For an input of 1 MiB or more
//   sdlc takes arrays up to 32 MiB from the heap, keeps 8 MiB of its free
//   top, and grows it 4 MiB at a time. The anonymous vessel tree's faults go
//   from 8,200 to 3,000 and its wall time down by a sixth; the bundle's peak
//   falls by 8 MB, the tree's stays within its 2 MB spread from run to run
//   (README, session 11). --fit takes every array from the heap and keeps
//   all freed memory (subdivision allocates several times the mesh right
//   after the checker).
//
// - Huge pages (reexec_with_huge_pages): glibc backs its heap with them when
//   the tunable glibc.malloc.hugetlb=1 is set, which halves the faults again.
//   glibc reads its tunables only from the environment at process start, so
//   sdlc sets the variable and executes itself again, once, before doing
//   anything. Only where it pays and changes nothing else: an input file of
//   at least 1 MiB, the kernel's THP mode `madvise` (with `always` the heap
//   already gets huge pages; with `never` it cannot), glibc's own allocator
//   (not under a sanitizer, LD_PRELOAD or valgrind), and the user not having
//   said otherwise (SDLC_HUGE_PAGES=0, or their own glibc.malloc.hugetlb).
//   And only while the kernel has free 2 MB blocks for 16x the input (a
//   compile peaks near 5x): where memory is fragmented, a huge-page fault
//   compacts memory first (THP defrag `madvise`, Debian's default), which
//   under other builds' load cost more kernel time than the faults saved.
//
// SDLC_HEAP=glibc leaves glibc's heap as it comes: neither of the two.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sdl {

struct HugePagesContext {
  const char* glibc_tunables = nullptr;  // getenv("GLIBC_TUNABLES")
  const char* ld_preload = nullptr;
  const char* sdlc_huge_pages = nullptr;  // "0" turns the re-execution off
  const char* sdlc_heap = nullptr;        // "glibc" turns it off, and the thresholds
  std::string thp_mode;                   // the bracketed word of .../transparent_hugepage/enabled
  bool glibc_heap = true;                 // false under a sanitizer or without glibc
  unsigned long long free_huge_bytes = 0; // free memory in blocks of 2 MB or more (/proc/buddyinfo)
  std::vector<std::string> args;          // argv[1..]
};

// The value GLIBC_TUNABLES should have for the re-executed process, or none
// when sdlc should run as it was started. Reads nothing but the sizes of the
// files the arguments name: tests call it directly.
std::optional<std::string> huge_page_tunables(const HugePagesContext& context);

// The size of the regular file an argument names, else 0 (an option, "-"
// for standard input, a folder, a missing file): what both settings go by.
unsigned long long input_file_size(const std::string& arg);

// Free memory in blocks of at least 2 MB, from /proc/buddyinfo's text.
unsigned long long free_huge_bytes(const std::string& buddyinfo);

// The context of this process. Reads the environment, /sys and /proc.
HugePagesContext current_huge_pages_context(int argc, char** argv);

// Executes /proc/self/exe again with huge-page tunables when
// huge_page_tunables says so; returns (and sdlc runs as it is) when it does
// not or the execution fails.
void reexec_with_huge_pages(int argc, char** argv);

// glibc's mallopt settings for one compile; -1 leaves glibc's own.
struct HeapThresholds {
  int mmap_threshold = -1;  // M_MMAP_THRESHOLD: larger arrays are mapped afresh
  int trim_threshold = -1;  // M_TRIM_THRESHOLD: a free top beyond it goes back
  int top_pad = -1;         // M_TOP_PAD: what the heap grows by beyond a request
  int mmap_max = -1;        // M_MMAP_MAX: 0 maps nothing afresh
  bool keep_freed = false;  // skip sdlc's own trims (runtime/heap.hpp)
  bool operator==(const HeapThresholds&) const = default;
};

// The settings for a compile of an input of `input_bytes` (0 when unknown:
// standard input, a folder), with or without --fit; `sdlc_heap` and
// `glibc_tunables` are getenv("SDLC_HEAP") and getenv("GLIBC_TUNABLES"),
// whose settings sdlc leaves as the user chose them. Pure: tests call it.
HeapThresholds heap_thresholds(std::uintmax_t input_bytes, bool fitting, const char* sdlc_heap,
                               const char* glibc_tunables = nullptr);

// Applies them (mallopt; nothing under a sanitizer's heap). Process-wide and
// once: a later call is ignored. The driver calls it once a compile; under
// --all the input is a folder, so glibc keeps its own unless --fit.
void set_heap_thresholds(const HeapThresholds& t);

// For --time-passes: "huge pages (glibc.malloc.hugetlb=1)", "the kernel's
// pages (THP always)" or "4 KiB pages", then the thresholds when they were
// set ("; 32 MiB arrays and less from the heap, 8 MiB of its free top kept").
std::string heap_page_note();

}  // namespace sdl
