// The predicates' signs are the signs of the exact determinants, at any
// scale: the filter must never mistake underflow for zero.
#include <catch2/catch.hpp>
#include <cmath>

#include "runtime/geometry/predicates.hpp"

using namespace sdl;

TEST_CASE("orientation is exact at every scale", "[predicates]") {
  for (double s : {1.0, 1e-170, 1e-120, 1e-60, 1e60, 1e150}) {
    INFO("scale " << s);
    CHECK(orient2d({0, 0}, {s, 0}, {0, s}) == 1);
    CHECK(orient2d({0, 0}, {0, s}, {s, 0}) == -1);
    CHECK(orient2d({0, 0}, {s, s}, {2 * s, 2 * s}) == 0);
    CHECK(orient3d({0, 0, 0}, {s, 0, 0}, {0, s, 0}, {0, 0, -s}) == 1);
    CHECK(orient3d({0, 0, 0}, {s, 0, 0}, {0, s, 0}, {0, 0, s}) == -1);
    CHECK(orient3d({0, 0, 0}, {s, 0, 0}, {0, s, 0}, {s, s, 0}) == 0);
  }
  for (double s : {1.0, 1e-70, 1e40}) {
    CHECK(incircle({s, 0}, {0, s}, {-s, 0}, {0, 0}) == 1);
    CHECK(incircle({s, 0}, {0, s}, {-s, 0}, {0, -s}) == 0);
    CHECK(incircle({s, 0}, {0, s}, {-s, 0}, {0, -2 * s}) == -1);
  }
}

TEST_CASE("near-degenerate orientation is decided exactly", "[predicates]") {
  // c lies a hair off the line a-b; the naive determinant rounds to 0.
  Vec2 a{0.5, 0.5}, b{12, 12}, c{24, 24};
  CHECK(orient2d(a, b, c) == 0);
  c.y = std::nextafter(24.0, 25.0);
  CHECK(orient2d(a, b, c) == 1);
  c.y = std::nextafter(24.0, 23.0);
  CHECK(orient2d(a, b, c) == -1);
}
