// How sdlc sets up glibc's heap. It executes itself again with the
// huge-page heap only for a large input, under glibc's allocator with THP on
// request, and never when the user or another tool has chosen the heap; it
// sets glibc's thresholds for large inputs and --fit. The end-to-end check
// (the same bytes either way) is tests/tools/heap_setup_test.py.
#include "compiler/heap_setup.hpp"

#include <climits>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

std::string file_of(std::size_t bytes, const char* name) {
  const auto path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path, std::ios::binary) << std::string(bytes, ' ');
  return path;
}

}  // namespace

TEST_CASE("a large input under glibc with THP on request gets glibc.malloc.hugetlb=1", "[huge-pages]") {
  const std::string big = file_of(1 << 20, "sdlc_huge_pages_big.sdl");
  sdl::HugePagesContext c;
  c.thp_mode = "madvise";
  c.free_huge_bytes = 16ull << 20;  // 16x the input
  c.args = {big, "-o", "out.ply"};
  CHECK(sdl::huge_page_tunables(c) == "glibc.malloc.hugetlb=1");

  SECTION("the user's other tunables are kept") {
    c.glibc_tunables = "glibc.malloc.arena_max=2";
    CHECK(sdl::huge_page_tunables(c) == "glibc.malloc.arena_max=2:glibc.malloc.hugetlb=1");
  }
  SECTION("once: a process that has the tunable, the user's or ours, runs as it is") {
    c.glibc_tunables = "glibc.malloc.hugetlb=0";
    CHECK_FALSE(sdl::huge_page_tunables(c));
    c.glibc_tunables = "glibc.malloc.hugetlb=1";
    CHECK_FALSE(sdl::huge_page_tunables(c));
  }
  SECTION("SDLC_HUGE_PAGES=0 and SDLC_HEAP=glibc turn it off; other values do not") {
    c.sdlc_huge_pages = "0";
    CHECK_FALSE(sdl::huge_page_tunables(c));
    c.sdlc_huge_pages = "1";
    CHECK(sdl::huge_page_tunables(c));
    c.sdlc_heap = "glibc";
    CHECK_FALSE(sdl::huge_page_tunables(c));
    c.sdlc_heap = "";
    CHECK(sdl::huge_page_tunables(c));
  }
  SECTION("another allocator or valgrind (LD_PRELOAD), or a sanitizer's heap") {
    c.ld_preload = "/usr/lib/x86_64-linux-gnu/valgrind/vgpreload_core-amd64-linux.so";
    CHECK_FALSE(sdl::huge_page_tunables(c));
    c.ld_preload = "";
    CHECK(sdl::huge_page_tunables(c));
    c.glibc_heap = false;
    CHECK_FALSE(sdl::huge_page_tunables(c));
  }
  SECTION("memory too fragmented for huge pages without compaction") {
    c.free_huge_bytes = (16ull << 20) - 1;
    CHECK_FALSE(sdl::huge_page_tunables(c));
  }
  SECTION("THP always (nothing to gain) or never (nothing to have)") {
    for (const char* mode : {"always", "never", ""}) {
      c.thp_mode = mode;
      CHECK_FALSE(sdl::huge_page_tunables(c));
    }
  }
}

TEST_CASE("small inputs, standard input and missing files run as started", "[huge-pages]") {
  sdl::HugePagesContext c;
  c.thp_mode = "madvise";
  c.free_huge_bytes = 1ull << 40;
  c.args = {file_of((1 << 20) - 1, "sdlc_huge_pages_small.sdl")};
  CHECK_FALSE(sdl::huge_page_tunables(c));
  c.args = {"-", "--emit=ply"};
  CHECK_FALSE(sdl::huge_page_tunables(c));
  c.args = {"/nonexistent/sdlc/input.sdl"};
  CHECK_FALSE(sdl::huge_page_tunables(c));
  c.args = {std::filesystem::temp_directory_path().string()};  // a folder (sdlc DIR --all)
  CHECK_FALSE(sdl::huge_page_tunables(c));
  // A large file that is only written over is not read.
  const std::string big = file_of(1 << 20, "sdlc_huge_pages_big_output.ply");
  c.args = {file_of(100, "sdlc_huge_pages_tiny.sdl"), "-o", big};
  CHECK_FALSE(sdl::huge_page_tunables(c));
  c.args = {file_of(100, "sdlc_huge_pages_tiny.sdl"), "--output", big};
  CHECK_FALSE(sdl::huge_page_tunables(c));
  c.args = {big, "-o", file_of(100, "sdlc_huge_pages_tiny.ply")};
  CHECK(sdl::huge_page_tunables(c));
}

TEST_CASE("free memory in 2 MB blocks is read from /proc/buddyinfo's orders 9 and 10", "[huge-pages]") {
  const std::string buddy =
      "Node 0, zone      DMA      0      0      0      0      0      0      0      0      1      1      3 \n"
      "Node 0, zone    DMA32      3      3      4      3      5      3      2      1      1      2    753 \n"
      "Node 0, zone   Normal    112    385   2037   2499   7517   3416   1704    905    374     38    372 \n";
  const unsigned long long mb2 = 2ull << 20, mb4 = 4ull << 20;
  CHECK(sdl::free_huge_bytes(buddy) == (1 + 2 + 38) * mb2 + (3 + 753 + 372) * mb4);
  CHECK(sdl::free_huge_bytes("") == 0);
  CHECK(sdl::free_huge_bytes("Node 0, zone Normal 5 5 5\n") == 0);
}

TEST_CASE("a large input takes arrays to 32 MiB from the heap and keeps 8 MiB of its free top", "[heap]") {
  const auto t = sdl::heap_thresholds(1 << 20, false, nullptr);
  CHECK(t.mmap_threshold == 32 << 20);
  CHECK(t.trim_threshold == 8 << 20);
  CHECK(t.top_pad == 4 << 20);
  CHECK(t.mmap_max == -1);  // larger arrays are still mapped, and unmapped when freed
  CHECK_FALSE(t.keep_freed);  // sdlc's own trims still run
  CHECK(sdl::heap_thresholds(1ull << 34, false, "") == t);
}

TEST_CASE("small inputs, standard input and folders keep glibc's heap as it comes", "[heap]") {
  CHECK(sdl::heap_thresholds((1 << 20) - 1, false, nullptr) == sdl::HeapThresholds{});
  CHECK(sdl::heap_thresholds(0, false, nullptr) == sdl::HeapThresholds{});
  // What the driver passes for them.
  CHECK(sdl::input_file_size("-") == 0);
  CHECK(sdl::input_file_size(std::filesystem::temp_directory_path().string()) == 0);
  CHECK(sdl::input_file_size("/nonexistent/sdlc/input.sdl") == 0);
  CHECK(sdl::input_file_size(file_of(1 << 20, "sdlc_heap_big.sdl")) == 1u << 20);
}

TEST_CASE("--fit takes every array from the heap and keeps what is freed, at any size", "[heap]") {
  for (std::uintmax_t bytes : {0ull, 100ull, 1ull << 30}) {
    const auto t = sdl::heap_thresholds(bytes, true, nullptr);
    CHECK(t.mmap_max == 0);
    CHECK(t.trim_threshold == INT_MAX);
    CHECK(t.keep_freed);
  }
}

TEST_CASE("SDLC_HEAP=glibc leaves the heap as it comes, --fit or not", "[heap]") {
  CHECK(sdl::heap_thresholds(1ull << 30, false, "glibc") == sdl::HeapThresholds{});
  CHECK(sdl::heap_thresholds(1ull << 30, true, "glibc") == sdl::HeapThresholds{});
  CHECK(sdl::heap_thresholds(1ull << 30, false, "other") != sdl::HeapThresholds{});
}

TEST_CASE("a setting the user chose in GLIBC_TUNABLES stays theirs", "[heap]") {
  const auto t = sdl::heap_thresholds(1 << 20, false, nullptr, "glibc.malloc.hugetlb=1:glibc.malloc.top_pad=0");
  CHECK(t.top_pad == -1);
  CHECK(t.mmap_threshold == 32 << 20);
  const auto f = sdl::heap_thresholds(0, true, nullptr, "glibc.malloc.mmap_max=8");
  CHECK(f.mmap_max == -1);
  CHECK(f.trim_threshold == INT_MAX);
  // Only ours: huge pages alone leave every threshold to sdlc.
  CHECK(sdl::heap_thresholds(1 << 20, false, nullptr, "glibc.malloc.hugetlb=1") ==
        sdl::heap_thresholds(1 << 20, false, nullptr));
}
