// check-tiling's linear-time certificate (runtime/mesh/band_certificate.hpp)
// against the exact test of every pair of triangles: a band it accepts has no
// crossing pair, on random, folded and near-degenerate bands alike; it accepts
// the bands of ordinary tubes, holes included, so check-tiling skips its
// sweep there; and it leaves tilted sections and broken walks to the sweep.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <random>
#include <sstream>
#include <utility>
#include <vector>

#include "bench/wavy_tube.hpp"
#include "compiler/pipeline.hpp"
#include "grammar/parser.hpp"
#include "runtime/mesh/band_certificate.hpp"
#include "runtime/tiling/tiling.hpp"
#include "runtime/geometry/tri_intersect.hpp"
#include "support_pipeline.hpp"
#include "support_shapes.hpp"

using namespace sdl;

namespace {

// Pairs of non-degenerate triangles meeting other than at what they share.
std::size_t crossing_pairs(const std::vector<Vec3>& P, const std::vector<Vec3>& Q, const std::vector<Triangle>& tris) {
  std::vector<Vec3> pos(P);
  pos.insert(pos.end(), Q.begin(), Q.end());
  auto points = [&](const Triangle& t) { return detail::TrianglePoints{pos[t[0]], pos[t[1]], pos[t[2]]}; };
  std::size_t found = 0;
  for (std::size_t a = 0; a < tris.size(); ++a) {
    if (detail::is_collinear(points(tris[a]))) continue;
    for (std::size_t b = a + 1; b < tris.size(); ++b)
      if (!detail::is_collinear(points(tris[b])) &&
          detail::triangles_intersect_improperly(points(tris[a]), tris[a], points(tris[b]), tris[b]))
        ++found;
  }
  return found;
}

bool has_flat_triangle(const std::vector<Vec3>& P, const std::vector<Vec3>& Q, const std::vector<Triangle>& tris) {
  const auto m = static_cast<std::uint32_t>(P.size());
  auto at = [&](std::uint32_t v) { return v < m ? P[v] : Q[v - m]; };
  return std::any_of(tris.begin(), tris.end(),
                     [&](const Triangle& t) { return detail::is_collinear({at(t[0]), at(t[1]), at(t[2])}); });
}

// Any walk round the torus: from a random span, m steps along P and n along
// Q in random order. Most of them fold.
std::vector<Triangle> random_walk(std::uint32_t m, std::uint32_t n, std::mt19937& rng) {
  std::vector<bool> along_p(m + n, false);
  std::fill(along_p.begin(), along_p.begin() + m, true);
  std::shuffle(along_p.begin(), along_p.end(), rng);
  std::uint32_t i = static_cast<std::uint32_t>(rng() % m), j = static_cast<std::uint32_t>(rng() % n);
  std::vector<Triangle> tris;
  for (bool p : along_p) {
    if (p) {
      tris.push_back({i, (i + 1) % m, m + j});
      i = (i + 1) % m;
    } else {
      tris.push_back({i, m + (j + 1) % n, m + j});
      j = (j + 1) % n;
    }
  }
  return tris;
}

// A ring of n points around `centre` at height z: star-shaped with radii
// varying by `wobble`, or, when `wild`, points anywhere in the box (often
// not simple); on a grid of step `grid` when > 0 (exact collinearities).
std::vector<Vec3> random_ring(std::uint32_t n, Vec3 centre, double radius, double wobble, bool wild, double grid,
                              std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> angles(n);
  for (double& a : angles) a = 2 * std::numbers::pi * u(rng);
  std::sort(angles.begin(), angles.end());
  std::vector<Vec3> ring;
  for (std::uint32_t i = 0; i < n; ++i) {
    double x, y;
    if (wild) {
      x = radius * (2 * u(rng) - 1);
      y = radius * (2 * u(rng) - 1);
    } else {
      const double r = radius * (1 + wobble * (2 * u(rng) - 1));
      x = r * std::cos(angles[i]);
      y = r * std::sin(angles[i]);
    }
    if (grid > 0) x = grid * std::round(x / grid), y = grid * std::round(y / grid);
    ring.push_back({centre.x + x, centre.y + y, centre.z});
  }
  return ring;
}

// The same points with the coordinates turned round: the planes z = const become x = const.
std::vector<Vec3> rotate_axes(std::vector<Vec3> ring) {
  for (Vec3& p : ring) p = {p.z, p.x, p.y};
  return ring;
}

}  // namespace

TEST_CASE("a band the certificate accepts has no two triangles that cross", "[check-tiling][property]") {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> u(0, 1);
  constexpr int kKinds = 8;
  std::size_t accepted[kKinds] = {}, crossing = 0, accepted_hole = 0, accepted_x = 0;
  for (int trial = 0; trial < 8000; ++trial) {
    const int kind = trial % kKinds;
    const auto m = static_cast<std::uint32_t>(3 + rng() % (kind == 7 ? 40 : 12));
    const auto n = kind == 4 ? m : static_cast<std::uint32_t>(3 + rng() % (kind == 7 ? 40 : 12));
    // 1: small integers, many exact zeros; 7: finely rounded, nearly collinear runs.
    const double grid = kind == 1 ? 1.0 : kind == 7 ? 1e-2 : 0.0;
    const bool wild = kind == 2;  // points anywhere: rings that are not simple
    const double radius = kind == 1 ? 2 + static_cast<double>(rng() % 4) : 1 + 4 * u(rng);
    const double wobble = kind == 7 ? 0.01 * u(rng) : 0.4 * u(rng) * u(rng);
    const double height = kind == 3 ? 1e-9 : (rng() % 2 ? 1 : -1) * (0.05 + 2 * u(rng));
    // 6: far from the origin, where the centroids and differences round.
    const Vec3 base = kind == 6 ? Vec3{1e6, -3e6, 7e5} : Vec3{};
    // Offsets from none to several radii: the far ones fold.
    const double shift = rng() % 3 == 0 ? 0 : radius * 3 * u(rng) * u(rng);
    const double angle = 2 * std::numbers::pi * u(rng);
    std::vector<Vec3> P = random_ring(m, base, radius, wobble, wild, grid, rng);
    std::vector<Vec3> Q;
    if (kind == 4) {
      Q = P;  // the same outline again, a hair to the side
      for (Vec3& q : Q) q = {q.x + 1e-14, q.y - 1e-14, q.z + height};
    } else {
      Q = random_ring(n, base + Vec3{shift * std::cos(angle), shift * std::sin(angle), height},
                      radius * (0.3 + u(rng)), wobble, wild && rng() % 2, grid, rng);
    }
    const bool hole = rng() % 3 == 0;  // clockwise, as holes run
    if (hole) std::reverse(P.begin(), P.end()), std::reverse(Q.begin(), Q.end());
    if (kind == 5) std::reverse(Q.begin(), Q.end());  // rings turning opposite ways
    const bool x_planes = rng() % 4 == 0;
    if (x_planes) P = rotate_axes(P), Q = rotate_axes(Q);

    std::vector<Triangle> tris;
    if (rng() % 3) {
      TilingOptions o;
      o.metric = static_cast<TilingMetric>(rng() % 3);
      o.search = rng() % 2 ? TilingSearch::Exact : TilingSearch::FixedStart;
      o.normalize = rng() % 2;
      tris = tile_contours(P, Q, o).triangles;
    } else {
      tris = random_walk(m, n, rng);
    }
    if (rng() % 10 == 0 && !tris.empty()) {  // not a walk any more
      Triangle& t = tris[rng() % tris.size()];
      t[2] = m + static_cast<std::uint32_t>(rng() % n);
    }
    const std::size_t pairs = crossing_pairs(P, Q, tris);
    crossing += pairs > 0;
    if (!band_certified_uncrossed(P, Q, tris)) continue;
    ++accepted[kind];
    accepted_hole += hole;
    accepted_x += x_planes;
    INFO("trial " << trial << ", m " << m << ", n " << n << ", kind " << kind);
    CHECK(pairs == 0);
    CHECK_FALSE(has_flat_triangle(P, Q, tris));
  }
  // Neither side of the property is empty: most kinds of band are accepted
  // often (not the wild rings or those turning opposite ways).
  for (int kind : {0, 1, 3, 4, 6, 7}) {
    INFO("kind " << kind);
    CHECK(accepted[kind] > 20);
  }
  CHECK(crossing > 1000);
  CHECK(accepted_hole > 100);
  CHECK(accepted_x > 100);
}

TEST_CASE("the certificate accepts the bands of ordinary tubes, holes included", "[check-tiling]") {
  std::vector<test::Shape> shapes{
      test::cylinder(24, 6, 2, 5),     test::sliced_ellipsoid(20, 9, 3, 2, 4), test::twisted(16, 8, 0.25),
      test::bent(16, 9, 6),            test::small_over_large(40, 6),          test::mixed_counts(8, 200, 4),
      test::scaled(test::cylinder(30, 3, 1, 1), 1e-6),
  };
  for (int s = 0; s < 2000; s += 250) {  // pairs of neighbours along the bench tube
    test::Shape pair{fmt::format("bench tube at {}", s), {}};
    for (int k : {s, s + 1}) pair.sections.push_back(sdl::bench::wavy_tube_ring(k, 2000, 400));
    shapes.push_back(pair);
  }
  const std::size_t plain = shapes.size();
  for (std::size_t i = 0; i < plain; ++i) shapes.push_back(test::reversed(shapes[i]));  // as holes run
  for (const test::Shape& shape : shapes)
    for (TilingSearch search : {TilingSearch::Exact, TilingSearch::FixedStart})
      for (std::size_t k = 0; k + 1 < shape.sections.size(); ++k) {
        const auto& P = shape.sections[k];
        const auto& Q = shape.sections[k + 1];
        TilingOptions o;
        o.search = search;
        const Tiling t = tile_contours(P, Q, o);
        INFO(shape.name << ", sections " << k << " and " << k + 1);
        CHECK(band_certified_uncrossed(P, Q, t.triangles));
        CHECK(band_certified_uncrossed(rotate_axes(P), rotate_axes(Q), t.triangles));
      }
}

TEST_CASE("check-tiling sees its bands as the certificate wants them", "[check-tiling]") {
  // The bands tile-contours leaves in the mesh: one contour each side,
  // contiguous vertex ids, triangles in walk order.
  test::Shape bench{"bench tube", {}};
  for (int s = 0; s < 6; ++s) bench.sections.push_back(sdl::bench::wavy_tube_ring(s, 2000, 400));
  for (const test::Shape& shape : {bench, test::reversed(test::twisted(16, 8, 0.25))}) {
    PipelineOptions pipeline;
    pipeline.stop_after = "tile-contours";
    CompileOptions options;
    options.tiling.search = TilingSearch::FixedStart;
    const test::Compiled c = test::compile_in_process(test::to_sdl(shape), options, pipeline);
    INFO(c.diagnostics);
    REQUIRE(c.ok);
    const ir::Stack& stack = c.unit.stack;
    REQUIRE(stack.links.size() == shape.sections.size() - 1);
    for (const ir::Link& link : stack.links) {
      const ir::Contour& lo = stack.sections[link.lower_section].contours[link.lower[0]];
      const ir::Contour& hi = stack.sections[link.lower_section + 1].contours[link.upper[0]];
      const auto m = static_cast<std::uint32_t>(lo.points.size());
      std::vector<Vec3> P, Q;
      for (std::uint32_t i = 0; i < m; ++i) P.push_back(stack.mesh.positions[lo.first_vertex + i]);
      for (std::uint32_t j = 0; j < hi.points.size(); ++j) Q.push_back(stack.mesh.positions[hi.first_vertex + j]);
      std::vector<Triangle> tris;
      for (std::size_t t = 0; t < stack.mesh.triangles.size(); ++t) {
        if (stack.mesh.triangle_origins[t].section_pair != link.lower_section) continue;
        Triangle l;
        for (int e = 0; e < 3; ++e) {
          const std::uint32_t v = stack.mesh.triangles[t][e];
          l[e] = v - lo.first_vertex < m ? v - lo.first_vertex : v - hi.first_vertex + m;
        }
        tris.push_back(l);
      }
      INFO(shape.name << ", link from section " << link.lower_section);
      CHECK(band_certified_uncrossed(P, Q, tris));
    }
  }
}

TEST_CASE("the certificate leaves tilted sections, broken walks and folds to the sweep", "[check-tiling]") {
  const auto P = test::ellipse(12, 2, 1, {0, 0, 0});
  const auto Q = test::ellipse(10, 2, 1.2, {0.1, 0, 1}, 0.2);
  const Tiling t = tile_contours(P, Q);
  REQUIRE(band_certified_uncrossed(P, Q, t.triangles));

  SECTION("a point off its plane by the least amount") {
    auto R = Q;
    R[3].z = std::nextafter(R[3].z, 2.0);
    CHECK_FALSE(band_certified_uncrossed(P, R, t.triangles));
  }
  SECTION("both rings in one plane") {
    auto R = Q;
    for (Vec3& q : R) q.z = 0;
    CHECK_FALSE(band_certified_uncrossed(P, R, t.triangles));
  }
  SECTION("triangles that are not one walk round the band") {
    auto tris = t.triangles;
    std::swap(tris[2], tris[7]);
    CHECK_FALSE(band_certified_uncrossed(P, Q, tris));
    tris = t.triangles;
    tris.pop_back();
    CHECK_FALSE(band_certified_uncrossed(P, Q, tris));
  }
  SECTION("a tiling that winds the wrong way round a ring") {
    // Q's indices shifted by half a turn: every span crosses the axis.
    auto tris = t.triangles;
    const auto m = static_cast<std::uint32_t>(P.size()), n = static_cast<std::uint32_t>(Q.size());
    for (Triangle& tri : tris)
      for (std::uint32_t& v : tri)
        if (v >= m) v = m + (v - m + n / 2) % n;
    CHECK(crossing_pairs(P, Q, tris) > 0);
    CHECK_FALSE(band_certified_uncrossed(P, Q, tris));
  }
}
