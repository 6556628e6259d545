// resize_touched is resize: the elements kept, the new ones value-initialised,
// on one thread or several, below and above the size where threads touch.
#include "runtime/first_touch.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "runtime/mesh/mesh.hpp"

using namespace sdl;

TEST_CASE("resize_touched keeps the elements and value-initialises the new ones", "[first-touch]") {
  for (const unsigned threads : {1u, 2u, 3u}) {
    for (const std::size_t n : {std::size_t{0}, std::size_t{10}, std::size_t{1} << 18, (std::size_t{3} << 20) + 7}) {
      INFO("threads " << threads << ", n " << n);
      std::vector<TriangleOrigin> v(5, TriangleOrigin(TrianglePass::Tile, 7, 9));
      std::vector<TriangleOrigin> w = v;
      resize_touched(v, n, threads);
      w.resize(n);
      REQUIRE(v.size() == w.size());
      bool same = true;
      for (std::size_t i = 0; i < n; ++i)
        same = same && v[i].tube == w[i].tube && v[i].pass == w[i].pass && v[i].section_pair == w[i].section_pair;
      CHECK(same);
    }
    std::vector<std::uint8_t> bytes;
    resize_touched(bytes, std::size_t{9} << 20, threads);  // over fresh pages, some chunks partial
    CHECK(bytes.size() == std::size_t{9} << 20);
    bool zero = true;
    for (auto b : bytes) zero = zero && b == 0;
    CHECK(zero);
  }
}
