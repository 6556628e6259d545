#include "compiler/heap_setup.hpp"

#include <malloc.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>

#include "runtime/heap.hpp"

namespace sdl {
namespace {

constexpr std::string_view kTunable = "glibc.malloc.hugetlb";
constexpr unsigned long long kWorthIt = 1 << 20;  // the size at which inputs are mapped, too
constexpr unsigned long long kHeadroom = 16;  // free 2 MB blocks wanted, in input sizes
constexpr int kHugeOrder = 9;                 // 2^9 pages of 4 KiB: 2 MB
// For a large input. 2-16 MiB of free top kept were as fast; keeping all of
// it raised the anonymous bundle's peak by 6 MB, 8 MiB lowered it by 7.
constexpr int kFromHeap = 32 << 20;  // glibc's largest allowed threshold (64-bit)
constexpr int kKeptTop = 8 << 20;
constexpr int kTopPad = 4 << 20;     // 1 and 2 MiB were no faster; 16 raised the tree's peak by 2 MB

bool heap_left_as_it_comes(const char* sdlc_heap) { return sdlc_heap && std::string_view(sdlc_heap) == "glibc"; }

// What set_heap_thresholds applied; glibc's own (all -1) until then.
HeapThresholds& thresholds_applied() {
  static HeapThresholds applied;
  return applied;
}

// "32 MiB arrays and less from the heap, 8 MiB of its free top kept": for --time-passes.
std::string describe(const HeapThresholds& t) {
  std::string s;
  auto add = [&](const std::string& part) { s += (s.empty() ? "" : ", ") + part; };
  if (t.mmap_max == 0) add("every array from the heap");
  else if (t.mmap_threshold >= 0) add(std::to_string(t.mmap_threshold >> 20) + " MiB arrays and less from the heap");
  if (t.trim_threshold == INT_MAX) add("freed memory kept");
  else if (t.trim_threshold >= 0) add(std::to_string(t.trim_threshold >> 20) + " MiB of its free top kept");
  return s;
}

// The kernel's THP mode: the bracketed word of its `enabled` file
// ("always [madvise] never"), or nothing.
std::string thp_mode() {
  std::ifstream enabled("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  if (!std::getline(enabled, line)) return {};
  const auto open = line.find('['), close = line.find(']');
  if (open == std::string::npos || close == std::string::npos || close < open) return {};
  return line.substr(open + 1, close - open - 1);
}

}  // namespace

unsigned long long input_file_size(const std::string& arg) {
  if (arg.empty() || arg[0] == '-') return 0;
  struct stat st {};
  return ::stat(arg.c_str(), &st) == 0 && S_ISREG(st.st_mode) ? static_cast<unsigned long long>(st.st_size) : 0;
}

std::optional<std::string> huge_page_tunables(const HugePagesContext& c) {
  if (!c.glibc_heap || c.thp_mode != "madvise") return std::nullopt;
  if (c.sdlc_huge_pages && std::string_view(c.sdlc_huge_pages) == "0") return std::nullopt;
  if (heap_left_as_it_comes(c.sdlc_heap)) return std::nullopt;
  if (c.ld_preload && *c.ld_preload) return std::nullopt;  // another allocator, or valgrind's
  const std::string_view tunables = c.glibc_tunables ? c.glibc_tunables : "";
  if (tunables.find(kTunable) != std::string_view::npos) return std::nullopt;  // the user's, or ours
  unsigned long long largest = 0;
  // The files read: not an output that exists already (-o OUT).
  for (std::size_t i = 0; i < c.args.size(); ++i)
    if (c.args[i] == "-o" || c.args[i] == "--output") ++i;
    else largest = std::max(largest, input_file_size(c.args[i]));
  if (largest < kWorthIt) return std::nullopt;
  if (c.free_huge_bytes < kHeadroom * largest) return std::nullopt;
  std::string value(tunables);
  if (!value.empty()) value += ':';
  return value + std::string(kTunable) + "=1";
}

unsigned long long free_huge_bytes(const std::string& buddyinfo) {
  // "Node 0, zone   Normal  n0 n1 ... n10": free blocks of 2^k pages.
  unsigned long long bytes = 0;
  std::istringstream lines(buddyinfo);
  for (std::string line; std::getline(lines, line);) {
    const auto zone = line.find("zone");
    if (zone == std::string::npos) continue;
    std::istringstream fields(line.substr(zone + 4));
    std::string name;
    fields >> name;
    unsigned long long count = 0;
    for (int order = 0; fields >> count; ++order)
      if (order >= kHugeOrder) bytes += count * (4096ull << order);
  }
  return bytes;
}

HugePagesContext current_huge_pages_context(int argc, char** argv) {
  HugePagesContext c;
  c.glibc_tunables = std::getenv("GLIBC_TUNABLES");
  c.ld_preload = std::getenv("LD_PRELOAD");
  c.sdlc_huge_pages = std::getenv("SDLC_HUGE_PAGES");
  c.sdlc_heap = std::getenv("SDLC_HEAP");
  c.glibc_heap = SDLC_TRIM_HEAP != 0;  // glibc's heap, not a sanitizer's
  c.thp_mode = thp_mode();
  std::ifstream buddy("/proc/buddyinfo");
  c.free_huge_bytes = free_huge_bytes({std::istreambuf_iterator<char>(buddy), std::istreambuf_iterator<char>()});
  for (int i = 1; i < argc; ++i) c.args.emplace_back(argv[i]);
  return c;
}

void reexec_with_huge_pages(int argc, char** argv) {
  const HugePagesContext context = current_huge_pages_context(argc, argv);
  const auto tunables = huge_page_tunables(context);
  if (!tunables) return;
  const char* before = context.glibc_tunables;
  const std::string saved = before ? before : "";
  if (::setenv("GLIBC_TUNABLES", tunables->c_str(), 1) != 0) return;
  ::execv("/proc/self/exe", argv);
  // Not executed (no /proc, say): run as started, with the environment as it was.
  if (before)
    ::setenv("GLIBC_TUNABLES", saved.c_str(), 1);
  else
    ::unsetenv("GLIBC_TUNABLES");
}

HeapThresholds heap_thresholds(std::uintmax_t input_bytes, bool fitting, const char* sdlc_heap,
                               const char* glibc_tunables) {
  HeapThresholds t;
  if (heap_left_as_it_comes(sdlc_heap)) return t;
  if (fitting) {
    // Subdivision's arrays, several times the mesh, come right after the
    // checker's: fresh mappings cost more than its work on them.
    t.mmap_max = 0;
    t.trim_threshold = INT_MAX;
    t.keep_freed = true;
  } else if (input_bytes >= kWorthIt) {
    t.mmap_threshold = kFromHeap;
    t.trim_threshold = kKeptTop;
    t.top_pad = kTopPad;
  }
  // What the user set in GLIBC_TUNABLES stays theirs.
  const std::string_view user = glibc_tunables ? glibc_tunables : "";
  auto chosen = [&](std::string_view name) { return user.find(name) != std::string_view::npos; };
  if (chosen("glibc.malloc.mmap_threshold")) t.mmap_threshold = -1;
  if (chosen("glibc.malloc.trim_threshold")) t.trim_threshold = -1;
  if (chosen("glibc.malloc.top_pad")) t.top_pad = -1;
  if (chosen("glibc.malloc.mmap_max")) t.mmap_max = -1;
  return t;
}

void set_heap_thresholds(const HeapThresholds& t) {
#if SDLC_TRIM_HEAP
  if (t == HeapThresholds{} || thresholds_applied() != HeapThresholds{}) return;  // once
  thresholds_applied() = t;
  if (t.keep_freed) keep_freed_memory();
  if (t.mmap_max >= 0) mallopt(M_MMAP_MAX, t.mmap_max);
  if (t.mmap_threshold >= 0) mallopt(M_MMAP_THRESHOLD, t.mmap_threshold);
  if (t.trim_threshold >= 0) mallopt(M_TRIM_THRESHOLD, t.trim_threshold);
  if (t.top_pad >= 0) mallopt(M_TOP_PAD, t.top_pad);
#else
  (void)t;  // a sanitizer's heap: glibc's settings do not reach it
#endif
}

std::string heap_page_note() {
  const char* t = std::getenv("GLIBC_TUNABLES");
  std::string note = "4 KiB pages";
  if (SDLC_TRIM_HEAP && t && std::string_view(t).find(std::string(kTunable) + "=1") != std::string_view::npos)
    note = "huge pages (glibc.malloc.hugetlb=1)";
  else if (thp_mode() == "always")
    note = "the kernel's pages (THP always)";
  if (const std::string set = describe(thresholds_applied()); !set.empty()) note += "; " + set;
  return note;
}

}  // namespace sdl
