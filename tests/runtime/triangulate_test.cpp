// Contracts of runtime/geometry/triangulate.hpp: a triangulation of a simple polygon
// is n-2 counter-clockwise triangles of its own vertices that use every
// polygon edge once and every interior edge twice, once each way. With all
// triangles positive, that edge pairing alone rules out overlaps (the
// triangles' coverage equals the polygon's winding number, 1 inside); the
// tests also sum areas and, for small cases, probe overlaps directly. Flips
// must keep all of that and end with no improving flip left.
#include "runtime/geometry/triangulate.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <random>
#include <string>

#include "runtime/geometry/polygon.hpp"
#include "runtime/geometry/predicates.hpp"
#include "tests/runtime/test_shapes.hpp"
#include "tests/support_realdata.hpp"

using namespace sdl;
using sdl::test::comb;
using sdl::test::random_star;
using sdl::test::regular_polygon;
using sdl::test::reversed;
using sdl::test::spiral;
using sdl::test::square_with_runs;
using sdl::test::transformed;

namespace {

using EdgeUse = std::map<std::pair<std::uint32_t, std::uint32_t>, int>;

// Every property of a triangulation of `ring`, as one boolean with a reason.
std::string triangulation_problem(const std::vector<Vec2>& ring, const std::vector<Tri>& tris,
                                  bool probe_overlaps) {
  const std::uint32_t n = static_cast<std::uint32_t>(ring.size());
  if (tris.size() != n - 2) return "expected n-2 triangles, got " + std::to_string(tris.size());
  const bool ccw = signed_area(ring) > 0;
  EdgeUse uses;
  double area = 0;
  for (const Tri& t : tris) {
    for (std::uint32_t v : t)
      if (v >= n) return "index out of range";
    if (orient2d(ring[t[0]], ring[t[1]], ring[t[2]]) <= 0) return "a triangle is not counter-clockwise";
    area += 0.5 * cross(ring[t[1]] - ring[t[0]], ring[t[2]] - ring[t[0]]);
    for (int k = 0; k < 3; ++k) ++uses[{t[k], t[(k + 1) % 3]}];
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    const auto boundary = ccw ? std::pair{i, j} : std::pair{j, i};
    if (uses[boundary] != 1) return "polygon edge " + std::to_string(i) + " not used exactly once";
    if (uses[{boundary.second, boundary.first}] != 0) return "polygon edge used from outside";
    uses.erase(boundary);
    uses.erase({boundary.second, boundary.first});
  }
  for (const auto& [e, k] : uses) {
    if (k != 1) return "a directed interior edge is used twice";
    const auto back = uses.find({e.second, e.first});
    if (back == uses.end() || back->second != 1) return "an interior edge has one side only";
  }
  const double expected = std::abs(signed_area(ring));
  if (std::abs(area - expected) > 1e-9 * expected) return "areas do not sum to the polygon's";
  if (probe_overlaps) {
    // No triangle's centroid lies inside another triangle. (The rounded
    // centroid of a sliver may fall outside its own triangle; those are skipped.)
    auto strictly_in = [&](Vec2 g, const Tri& t) {
      const Vec2 p = ring[t[0]], q = ring[t[1]], r = ring[t[2]];
      return orient2d(p, q, g) > 0 && orient2d(q, r, g) > 0 && orient2d(r, p, g) > 0;
    };
    for (std::size_t a = 0; a < tris.size(); ++a) {
      const Vec2 g = (1.0 / 3) * (ring[tris[a][0]] + ring[tris[a][1]] + ring[tris[a][2]]);
      if (!strictly_in(g, tris[a])) continue;
      for (std::size_t b = 0; b < tris.size(); ++b)
        if (a != b && strictly_in(g, tris[b])) return "triangles overlap";
    }
  }
  return {};
}

// Interior edges as (triangle, slot) pairs, for the flip postconditions.
struct Quad {
  std::uint32_t a, b, c, d;  // (a, b, c) and (b, a, d) share a-b
};
std::vector<Quad> interior_quads(const std::vector<Tri>& tris) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> opposite;
  for (const Tri& t : tris)
    for (int k = 0; k < 3; ++k) opposite[{t[k], t[(k + 1) % 3]}] = t[(k + 2) % 3];
  std::vector<Quad> out;
  for (const auto& [e, c] : opposite) {
    const auto back = opposite.find({e.second, e.first});
    if (back != opposite.end() && e.first < e.second) out.push_back({e.first, e.second, c, back->second});
  }
  return out;
}

// The flip rule as the header states it, checked from outside.
bool flip_would_improve(const std::vector<Vec2>& p, const Quad& q, const FlipScore& score) {
  const Vec2 a = p[q.a], b = p[q.b], c = p[q.c], d = p[q.d];
  const bool convex = orient2d(a, d, b) > 0 && orient2d(d, b, c) > 0 && orient2d(b, c, a) > 0 &&
                      orient2d(c, a, d) > 0;
  if (!convex) return false;
  const double before = std::max(score(a, b, c), score(b, a, d));
  const double after = std::max(score(c, a, d), score(d, b, c));
  return after < before * (1 - 2e-9);  // a hair looser than the implementation's margin
}

std::vector<std::pair<std::string, std::vector<Vec2>>> shapes() {
  std::vector<std::pair<std::string, std::vector<Vec2>>> out{
      {"triangle", {{0, 0}, {1, 0}, {0, 1}}},
      {"square", {{0, 0}, {1, 0}, {1, 1}, {0, 1}}},
      {"convex 64", regular_polygon(64)},
      {"comb 12", comb(12)},
      {"spiral", spiral(150)},
      {"collinear runs", square_with_runs(7)},
      {"triangle with a run", {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}, {2, 3}}},
      {"run opposite a reflex vertex", {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}, {4, 4}, {2, 1}, {0, 4}}},
  };
  for (std::uint32_t seed = 0; seed < 12; ++seed)
    out.push_back({"star " + std::to_string(seed), random_star(10 + 17 * seed, seed)});
  return out;
}

}  // namespace

TEST_CASE("triangulate_polygon: n-2 CCW triangles covering the polygon once", "[triangulate]") {
  for (const auto& [name, base] : shapes()) {
    for (double scale : {1e-6, 1.0, 1e6}) {
      for (bool flip : {false, true}) {
        const auto ring0 = transformed(base, scale, scale == 1 ? 0 : 0.7, {2 * scale, -5 * scale});
        const auto ring = flip ? reversed(ring0) : ring0;
        INFO(name << " at scale " << scale << (flip ? " reversed" : ""));
        const auto tris = triangulate_polygon(ring);
        CHECK(triangulation_problem(ring, tris, ring.size() <= 200) == "");
      }
    }
  }
}

TEST_CASE("triangulate_polygon keeps exact collinear runs out of degenerate triangles", "[triangulate]") {
  // Every point on the axis-aligned sides is exactly collinear; a triangle of
  // three of them would have zero area and fail the CCW check.
  for (int k : {1, 10, 100}) {
    const auto ring = square_with_runs(k);
    INFO("k = " << k);
    CHECK(triangulation_problem(ring, triangulate_polygon(ring), k <= 10) == "");
  }
}

TEST_CASE("triangulate_polygon refuses rings that are not simple", "[triangulate]") {
  CHECK(triangulate_polygon(std::vector<Vec2>{{0, 0}, {1, 1}, {1, 0}, {0, 1}}).empty());
  CHECK(triangulate_polygon(std::vector<Vec2>{{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}}).empty());
  CHECK(triangulate_polygon(std::vector<Vec2>{{0, 0}, {1, 0}, {2, 0}}).empty());
  CHECK(triangulate_polygon(std::vector<Vec2>{{0, 0}, {1, 0}}).empty());
  CHECK(triangulate_polygon(std::vector<Vec2>{{0, 0}, {1, 0}, {1, 0}, {0, 1}}).empty());
  CHECK(triangulate_polygon(std::vector<Vec2>{{0, 0}, {1, 0}, {NAN, 1}}).empty());
}

TEST_CASE("circumradius_score", "[triangulate][flip]") {
  CHECK(circumradius_score({0, 0}, {1, 0}, {0.5, std::sqrt(3.0) / 2}) == Approx(1 / std::sqrt(3.0)));
  CHECK(circumradius_score({0, 0}, {4, 0}, {0, 3}) == Approx(2.5));
  CHECK(circumradius_score({0, 0}, {1, 0}, {2, 0}) == std::numeric_limits<double>::infinity());
  CHECK(circumradius_score({0, 0}, {1e-7, 0}, {0, 1e-7}) == Approx(std::sqrt(2.0) * 0.5e-7));
}

TEST_CASE("improve_by_flips picks the better diagonal of a quad", "[triangulate][flip]") {
  // A rhombus split along its long diagonal flips to the short one.
  const std::vector<Vec2> rhombus{{-1, 0}, {0, -0.5}, {1, 0}, {0, 0.5}};
  std::vector<Tri> tris{{0, 1, 2}, {0, 2, 3}};
  CHECK(improve_by_flips(rhombus, tris) == 1);
  CHECK(triangulation_problem(rhombus, tris, true) == "");
  for (const Tri& t : tris) CHECK(((t[0] == 1 || t[1] == 1 || t[2] == 1) && (t[0] == 3 || t[1] == 3 || t[2] == 3)));
  // An infinite score (a sliver whose rounded area is 0) loses to any finite one.
  const FlipScore long_diagonal_is_infinite = [](Vec2 a, Vec2 b, Vec2 c) {
    const auto has = [&](Vec2 p) { return a == p || b == p || c == p; };
    return has({-1, 0}) && has({1, 0}) ? std::numeric_limits<double>::infinity() : 1.0;
  };
  std::vector<Tri> inf_tris{{0, 1, 2}, {0, 2, 3}};
  CHECK(improve_by_flips(rhombus, inf_tris, long_diagonal_is_infinite) == 1);
  // A square is a tie: no flip either way.
  const std::vector<Vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::vector<Tri> sq{{0, 1, 2}, {0, 2, 3}};
  CHECK(improve_by_flips(square, sq) == 0);
  // A non-convex quad never flips, whatever the score says.
  const std::vector<Vec2> dart{{0, 0}, {2, 1}, {0, 2}, {0.5, 1}};
  std::vector<Tri> dt{{0, 1, 3}, {1, 2, 3}};
  const FlipScore centroid_x = [](Vec2 a, Vec2 b, Vec2 c) { return (a.x + b.x + c.x) / 3; };
  CHECK(improve_by_flips(dart, dt, centroid_x) == 0);  // the other diagonal would score lower
}

TEST_CASE("improve_by_flips leaves a valid, locally optimal triangulation", "[triangulate][flip]") {
  for (const auto& [name, base] : shapes()) {
    for (double scale : {1e-6, 1.0, 1e6}) {
      const auto ring = transformed(base, scale, 0.3, {scale, scale});
      INFO(name << " at scale " << scale);
      auto tris = triangulate_polygon(ring);
      REQUIRE(tris.size() == ring.size() - 2);
      improve_by_flips(ring, tris);
      CHECK(triangulation_problem(ring, tris, ring.size() <= 200) == "");
      for (const Quad& q : interior_quads(tris)) {
        CHECK(!flip_would_improve(ring, q, circumradius_score));
        // The larger-circumradius rule is Delaunay's: no opposite vertex lies
        // inside a triangle's circumcircle (bar ties within the margin).
        if (incircle(ring[q.a], ring[q.b], ring[q.c], ring[q.d]) > 0) {
          const double before = std::max(circumradius_score(ring[q.a], ring[q.b], ring[q.c]),
                                         circumradius_score(ring[q.b], ring[q.a], ring[q.d]));
          const double after = std::max(circumradius_score(ring[q.c], ring[q.a], ring[q.d]),
                                        circumradius_score(ring[q.d], ring[q.b], ring[q.c]));
          CHECK(after >= before * (1 - 1e-8));
        }
      }
    }
  }
}

TEST_CASE("improve_by_flips takes a custom score and still terminates", "[triangulate][flip]") {
  // Shortest longest edge: a different criterion, same guarantees.
  const FlipScore longest_edge = [](Vec2 a, Vec2 b, Vec2 c) {
    return std::max({norm(b - a), norm(c - b), norm(a - c)});
  };
  for (std::uint32_t seed = 0; seed < 10; ++seed) {
    const auto ring = random_star(300, seed);
    auto tris = triangulate_polygon(ring);
    improve_by_flips(ring, tris, longest_edge);
    CHECK(triangulation_problem(ring, tris, false) == "");
    for (const Quad& q : interior_quads(tris)) CHECK(!flip_would_improve(ring, q, longest_edge));
  }
  // A NaN score never flips.
  const auto ring = regular_polygon(30);
  auto tris = triangulate_polygon(ring);
  const auto before = tris;
  CHECK(improve_by_flips(ring, tris, [](Vec2, Vec2, Vec2) { return std::nan(""); }) == 0);
  CHECK(tris == before);
}

TEST_CASE("triangulation and flips handle contour-sized input", "[triangulate]") {
  // The benchmark cap is 2000 points; real contours have 400-600.
  const std::vector<std::vector<Vec2>> rings{random_star(2000, 1), spiral(999), comb(500),
                                             regular_polygon(2000)};
  for (const auto& ring : rings) {
    std::vector<Tri> tris = triangulate_polygon(ring);
    CHECK(tris.size() == ring.size() - 2);
    improve_by_flips(ring, tris);
    CHECK(tris.size() == ring.size() - 2);
  }
}

TEST_CASE("every contour of the RT phantom triangulates and flips cleanly", "[triangulate][realdata]") {
  const auto path = sdl::test::realdata("RS.1.2.246.352.71.4.2088656855.2404649.20110920153449.dcm");
  if (!path) return;
  const auto contours = sdl::test::rtstruct_contours(*path);
  REQUIRE(contours.size() == 210);  // BODY 92, bladder 21, rectum 40, PTV 20, femoral heads 18 + 19
  for (std::size_t i = 0; i < contours.size(); ++i) {
    INFO("contour " << i << " (" << contours[i].size() << " points)");
    const PlaneFit fit = fit_plane(contours[i]);
    CHECK(std::abs(fit.plane.normal.z) == 1);  // axial slices
    CHECK(fit.max_deviation <= 1e-12 * fit.extent);
    const auto ring = project(fit.plane, contours[i]);
    CHECK(signed_area(ring) > 0);
    std::vector<Tri> tris = triangulate_polygon(ring);
    improve_by_flips(ring, tris);
    CHECK(triangulation_problem(ring, tris, false) == "");
    for (const Quad& q : interior_quads(tris)) CHECK(!flip_would_improve(ring, q, circumradius_score));
  }
}
