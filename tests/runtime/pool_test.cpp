// Contracts of runtime/pool.hpp, and that the arrays it is for come from it:
// the parser's points from the syntax tree's pool, lowering's from the
// stack's, and the pool's memory back to the system when it goes.
#include "runtime/pool.hpp"

#include <catch2/catch.hpp>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <thread>
#include <vector>

#include "runtime/ir.hpp"
#include "tests/grammar/test_support.hpp"
#include "tests/support_pipeline.hpp"

using namespace sdl;

namespace {

// Resident bytes of this process (/proc/self/statm), 0 when unknown.
std::size_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0, resident = 0;
  if (!(statm >> pages >> resident)) return 0;
  return resident * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
}

}  // namespace

TEST_CASE("BlockPool gives aligned, disjoint blocks to many threads at once", "[pool]") {
  BlockPool pool;
  struct Got {
    std::uintptr_t at;
    std::size_t bytes;
  };
  std::vector<std::vector<Got>> got(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 5000; ++i) {
        const std::size_t bytes = 1 + static_cast<std::size_t>((i * 37 + t * 11) % 3000);
        const std::size_t align = std::size_t{1} << (i % 5);  // 1 to 16
        auto* p = static_cast<unsigned char*>(pool.allocate(bytes, align));
        std::fill(p, p + bytes, static_cast<unsigned char>(t));
        got[t].push_back({reinterpret_cast<std::uintptr_t>(p), bytes});
        CHECK(reinterpret_cast<std::uintptr_t>(p) % align == 0);
      }
    });
  for (auto& th : threads) th.join();
  std::vector<Got> all;
  for (int t = 0; t < 4; ++t) {
    for (const Got& g : got[t]) {
      const auto* p = reinterpret_cast<const unsigned char*>(g.at);
      CHECK(std::all_of(p, p + g.bytes, [&](unsigned char b) { return b == t; }));  // nobody wrote over it
    }
    all.insert(all.end(), got[t].begin(), got[t].end());
  }
  std::sort(all.begin(), all.end(), [](const Got& a, const Got& b) { return a.at < b.at; });
  for (std::size_t i = 1; i < all.size(); ++i) CHECK(all[i - 1].at + all[i - 1].bytes <= all[i].at);
}

TEST_CASE("PooledVector: moves keep the pool, copies go to the heap, empty is the heap's", "[pool]") {
  BlockPool pool;
  PooledVector<int> v = pooled_vector<int>(&pool);
  for (int i = 0; i < 1000; ++i) v.push_back(i);
  CHECK(v.get_allocator().pool() == &pool);
  const PooledVector<int> copy = v;
  CHECK(copy.get_allocator().pool() == nullptr);
  CHECK(copy == v);
  PooledVector<int> moved = std::move(v);
  CHECK(moved.get_allocator().pool() == &pool);
  CHECK(moved.size() == 1000);
  CHECK(moved[999] == 999);
  CHECK(PooledVector<int>().get_allocator().pool() == nullptr);
}

TEST_CASE("a pool maps little for little, and its memory goes back when it goes", "[pool]") {
  {
    BlockPool small;
    small.allocate(100, 8);
    CHECK(small.mapped_bytes() <= (64u << 10));
  }
  auto pool = std::make_unique<BlockPool>();
  pool->allocate(1, 1);
  if (pool->mapped_bytes() == 0) {
    WARN("the pool hands blocks to the heap here (a sanitizer build): nothing mapped to give back");
    return;
  }
  const std::size_t before = resident_bytes();
  for (int i = 0; i < 64 * 16; ++i) {  // 64 MB in 64 KB pieces, touched
    auto* p = static_cast<char*>(pool->allocate(64 << 10, 16));
    std::fill(p, p + (64 << 10), 'x');
  }
  CHECK(pool->mapped_bytes() >= (64u << 20));
  CHECK(pool->mapped_bytes() <= (72u << 20));  // blocks of up to 4 MB: little waste
  const std::size_t full = resident_bytes();
  pool.reset();
  const std::size_t after = resident_bytes();
  if (before == 0) return;  // no /proc
  CHECK(full >= before + (60u << 20));
  CHECK(after + (60u << 20) <= full);
}

TEST_CASE("the parser's points come from the tree's pool, lowering's from the stack's", "[pool]") {
  std::string text;
  for (int s = 0; s < 3; ++s) {
    text += "{ SECTION S" + std::to_string(s) + " 1\n  { CONTOUR a 4 { 0 0 " + std::to_string(s) + " } { 1 0 " +
            std::to_string(s) + " } { 1 1 " + std::to_string(s) + " } { 0 1 " + std::to_string(s) + " } }\n}\n";
  }
  auto parsed = test::parse(text);
  REQUIRE(parsed->file.pool);
  for (const auto& sec : parsed->file.sections)
    for (const auto& c : sec.contours) CHECK(c.points.get_allocator().pool() == parsed->file.pool.get());

  PipelineOptions keep;  // the tree and the points kept, to look at them
  const auto compiled = test::compile_in_process(text, {}, keep);
  REQUIRE(compiled.ok);
  const ir::Stack& st = compiled.unit.stack;
  REQUIRE(st.contour_pool);
  for (const auto& sec : st.sections)
    for (const auto& c : sec.contours) {
      CHECK(c.points.get_allocator().pool() == st.contour_pool.get());
      CHECK(c.file_index.get_allocator().pool() == st.contour_pool.get());
      CHECK(c.point_offsets.get_allocator().pool() == st.contour_pool.get());
    }

  PipelineOptions release;
  release.release_contour_points = true;
  const auto released = test::compile_in_process(text, {}, release);
  REQUIRE(released.ok);
  CHECK(released.unit.stack.contour_points_released);
  CHECK(!released.unit.stack.contour_pool);  // gone with the points, before the checker
  CHECK(released.unit.stack.mesh.triangles.size() > 0);
}

TEST_CASE("a Reuse gives its storage out again on its thread, then the pool's blocks", "[pool]") {
  BlockPool pool, other;
  auto* storage = static_cast<unsigned char*>(pool.allocate(100, 8));
  const auto in_storage = [&](const void* p, std::size_t bytes) {
    const auto* c = static_cast<const unsigned char*>(p);
    return c >= storage && c + bytes <= storage + 100;
  };
  void* elsewhere = nullptr;
  {
    BlockPool::Reuse reuse(pool, storage, 100);
    void* a = pool.allocate(60, 8);
    CHECK(a == storage);
    void* b = pool.allocate(30, 4);
    CHECK(b == storage + 60);
    CHECK(other.allocate(8, 8) != nullptr);  // another pool's allocations go on as before
    void* c = pool.allocate(20, 8);          // does not fit in what is left
    CHECK(!in_storage(c, 20));
    std::thread([&] { elsewhere = pool.allocate(4, 4); }).join();  // another thread: the pool's blocks
    CHECK(!in_storage(elsewhere, 4));
    void* d = pool.allocate(4, 4);  // what is left still serves what fits: 92..96, aligned
    CHECK(d == storage + 92);
  }
  CHECK(!in_storage(pool.allocate(1, 1), 1));  // the Reuse over, its storage is not given out again
}
