#include "compiler/huge_pages.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>

#include "runtime/heap.hpp"

namespace sdl {
namespace {

constexpr std::string_view kTunable = "glibc.malloc.hugetlb";
constexpr long long kWorthIt = 1 << 20;  // the size at which inputs are mapped, too
constexpr unsigned long long kHeadroom = 16;  // free 2 MB blocks wanted, in input sizes
constexpr int kHugeOrder = 9;                 // 2^9 pages of 4 KiB: 2 MB

long long file_size(const std::string& arg) {
  if (arg.empty() || arg[0] == '-') return 0;
  struct stat st {};
  return ::stat(arg.c_str(), &st) == 0 && S_ISREG(st.st_mode) ? st.st_size : 0;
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

std::optional<std::string> huge_page_tunables(const HugePagesContext& c) {
  if (!c.glibc_heap || c.thp_mode != "madvise") return std::nullopt;
  if (c.sdlc_huge_pages && std::string_view(c.sdlc_huge_pages) == "0") return std::nullopt;
  if (c.ld_preload && *c.ld_preload) return std::nullopt;  // another allocator, or valgrind's
  const std::string_view tunables = c.glibc_tunables ? c.glibc_tunables : "";
  if (tunables.find(kTunable) != std::string_view::npos) return std::nullopt;  // the user's, or ours
  long long largest = 0;
  for (const auto& a : c.args) largest = std::max(largest, file_size(a));
  if (largest < kWorthIt) return std::nullopt;
  if (c.free_huge_bytes < kHeadroom * static_cast<unsigned long long>(largest)) return std::nullopt;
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

std::string heap_page_note() {
  const char* t = std::getenv("GLIBC_TUNABLES");
  if (SDLC_TRIM_HEAP && t && std::string_view(t).find(std::string(kTunable) + "=1") != std::string_view::npos)
    return "huge pages (glibc.malloc.hugetlb=1)";
  if (thp_mode() == "always") return "the kernel's pages (THP always)";
  return "4 KiB pages";
}

}  // namespace sdl
