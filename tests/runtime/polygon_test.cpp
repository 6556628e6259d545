// Contracts of runtime/geometry/polygon.hpp: area and orientation, the least-squares
// plane, exact self-intersection and crossing reports, containment.
#include "runtime/geometry/polygon.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <set>
#include <utility>

#include "runtime/geometry/predicates.hpp"
#include "tests/runtime/test_shapes.hpp"

using namespace sdl;
using sdl::test::comb;
using sdl::test::random_star;
using sdl::test::regular_polygon;
using sdl::test::reversed;
using sdl::test::spiral;
using sdl::test::square_with_runs;
using sdl::test::transformed;

namespace {

using Pairs = std::set<std::pair<std::uint32_t, std::uint32_t>>;

Pairs pairs_of(const std::vector<EdgeCrossing>& cs) {
  Pairs out;
  for (const auto& c : cs) out.insert({c.edge_a, c.edge_b});
  return out;
}

// Independent reference for integer coordinates (exact in 64-bit integers):
// all pairs, the textbook closed-segment test, adjacency by the header's rule.
long long orient_i(Vec2 a, Vec2 b, Vec2 c) {
  const long long v = static_cast<long long>((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
  return (v > 0) - (v < 0);
}
bool on_seg_i(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}
bool closed_segments_meet(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const auto o1 = orient_i(a, b, c), o2 = orient_i(a, b, d), o3 = orient_i(c, d, a), o4 = orient_i(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && on_seg_i(a, b, c)) || (o2 == 0 && on_seg_i(a, b, d)) ||
         (o3 == 0 && on_seg_i(c, d, a)) || (o4 == 0 && on_seg_i(c, d, b));
}
Pairs brute_force_self(const std::vector<Vec2>& r) {
  Pairs out;
  const std::uint32_t n = static_cast<std::uint32_t>(r.size());
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j) {
      const Vec2 a = r[i], b = r[(i + 1) % n], c = r[j], d = r[(j + 1) % n];
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      if (!adjacent) {
        if (closed_segments_meet(a, b, c, d)) out.insert({i, j});
        continue;
      }
      // Adjacent: they meet beyond the shared point only if both have length,
      // are collinear, and one's far end lies on the other.
      const Vec2 shared = j == i + 1 ? b : a;
      const Vec2 p = j == i + 1 ? a : b, q = j == i + 1 ? d : c;
      if (!(p == shared) && !(q == shared) && orient_i(p, shared, q) == 0 &&
          (on_seg_i(shared, p, q) || on_seg_i(shared, q, p)))
        out.insert({i, j});
    }
  return out;
}

Vec3 rotate(Vec3 p, Vec3 axis, double angle) {  // Rodrigues
  const Vec3 k = normalized(axis);
  return std::cos(angle) * p + std::sin(angle) * cross(k, p) + (1 - std::cos(angle)) * dot(k, p) * k;
}

}  // namespace

TEST_CASE("signed_area is positive counter-clockwise and exact in sign for reversals", "[polygon]") {
  const std::vector<Vec2> square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  CHECK(signed_area(square) == 4);
  CHECK(signed_area(reversed(square)) == -4);
  CHECK(signed_area(std::vector<Vec2>{{0, 0}, {1, 1}}) == 0);
  CHECK(signed_area(std::vector<Vec2>{}) == 0);
  // Far from the origin the area survives (plain shoelace would cancel).
  const auto far = transformed(square, 1, 0, {1e9, -3e9});
  CHECK(signed_area(far) == Approx(4).epsilon(1e-12));
  const auto c = comb(5, 10);
  CHECK(signed_area(c) == Approx(9 + 5 * 9));  // bar 9x1, five teeth 1x9
}

TEST_CASE("fit_plane recovers tilted planes at every scale", "[polygon][plane]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ang(0, 2 * 3.141592653589793);
  for (double scale : {1e-6, 1.0, 1e6}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Vec3 axis{std::cos(ang(rng)), std::sin(ang(rng)), std::cos(ang(rng))};
      const double angle = ang(rng) / 2;
      const Vec3 shift = scale * Vec3{3, -2, 5};
      const Vec3 true_normal = rotate({0, 0, 1}, axis, angle);
      std::vector<Vec3> pts;
      for (Vec2 q : random_star(50, static_cast<std::uint32_t>(trial)))
        pts.push_back(rotate(scale * Vec3{q.x, q.y, 0}, axis, angle) + shift);
      const PlaneFit fit = fit_plane(pts);
      const ir::Plane& pl = fit.plane;
      INFO("scale " << scale << " trial " << trial);
      // The ring is counter-clockwise about true_normal, so rule 1 picks it.
      CHECK(dot(pl.normal, true_normal) == Approx(1).epsilon(1e-12));
      CHECK(norm(pl.normal) == Approx(1).epsilon(1e-14));
      CHECK(norm(pl.u) == Approx(1).epsilon(1e-14));
      CHECK(std::abs(dot(pl.u, pl.normal)) < 1e-14);
      CHECK(norm(cross(pl.u, pl.v) - pl.normal) < 1e-14);
      CHECK(fit.max_deviation < 1e-12 * fit.extent);
      CHECK(fit.rms_deviation <= fit.max_deviation);
      CHECK(fit.extent > scale);
      CHECK(std::abs(pl.distance(shift)) < 1e-12 * fit.extent);
      CHECK(signed_area(project(pl, pts)) > 0);
    }
  }
}

TEST_CASE("fit_plane normal sign follows the ring's turning sense", "[polygon][plane]") {
  std::vector<Vec3> ccw, cw;
  for (Vec2 q : regular_polygon(8)) ccw.push_back({q.x, q.y, 4});
  cw.assign(ccw.rbegin(), ccw.rend());
  const PlaneFit a = fit_plane(ccw), b = fit_plane(cw);
  CHECK(a.plane.normal == Vec3{0, 0, 1});
  CHECK(a.plane.u == Vec3{1, 0, 0});
  CHECK(a.plane.v == Vec3{0, 1, 0});
  CHECK(a.plane.origin.z == Approx(4));
  CHECK(b.plane.normal == Vec3{0, 0, -1});
  CHECK(norm(cross(b.plane.u, b.plane.v) - b.plane.normal) == 0);
  // Either way the projection is counter-clockwise: the plane never mirrors.
  CHECK(signed_area(project(a.plane, ccw)) > 0);
  CHECK(signed_area(project(b.plane, cw)) > 0);
  CHECK(project(a.plane, ccw)[0].x == Approx(1));
}

// The sign rule as first written: the ring's vector area about the normal,
// judged against the sum of |a| |b| over its edges, both on the points
// centred and scaled as fit_plane scales them (rule 1); else the largest
// component positive (rule 2). fit_plane now takes those square roots only
// when a cheaper bound, the sum of |p|^2, cannot decide: the verdict must be
// the same. The sums, for a test to aim between the two bounds.
struct SignRule {
  double along = 0, bound = 0, squares = 0;
  Vec3 normal;
};

SignRule sign_by_exact_bound(const std::vector<Vec3>& pts, Vec3 normal) {
  Vec3 c{};
  for (Vec3 p : pts) c += p;
  c = (1.0 / static_cast<double>(pts.size())) * c;
  double scale = 0;
  for (Vec3 p : pts) scale = std::max({scale, std::abs(p.x - c.x), std::abs(p.y - c.y), std::abs(p.z - c.z)});
  auto d = [&](std::size_t k) { return (1 / scale) * (pts[k] - c); };
  SignRule r;
  Vec3 area{};
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Vec3 a = d(k), b = d((k + 1) % pts.size());
    area += cross(a, b);
    r.bound += norm(a) * norm(b);
    r.squares += dot(a, a);
  }
  r.along = dot(area, normal);
  if (std::abs(r.along) > 1e-12 * r.bound) {
    r.normal = r.along < 0 ? -normal : normal;
    return r;
  }
  const double comp[3] = {normal.x, normal.y, normal.z};
  int big = 2;
  for (int i = 1; i >= 0; --i)
    if (std::abs(comp[i]) > std::abs(comp[big])) big = i;
  r.normal = comp[big] < 0 ? -normal : normal;
  return r;
}

// Two lobes from the origin, the first counter-clockwise, the second
// clockwise and 1 + delta times the first's area; in a tilted plane.
std::vector<Vec3> figure_eight(double delta, int half, double tx, double ty) {
  const double r1 = std::sqrt(1 + delta);
  std::vector<Vec3> pts;
  for (int lobe = 0; lobe < 2; ++lobe)
    for (int i = 0; i < half; ++i) {
      const double t = 2 * 3.141592653589793 * i / half;
      const double x = lobe == 0 ? -1 + std::cos(t) : r1 - r1 * std::cos(t);
      const double y = lobe == 0 ? std::sin(t) : r1 * std::sin(t);
      pts.push_back({x, y, tx * x + ty * y + 3});
    }
  return pts;
}

TEST_CASE("fit_plane's normal sign is the exact bound's verdict, at the threshold too", "[polygon][plane]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> tilt(-0.3, 0.3), where(0.05, 0.95);
  int between = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double tx = tilt(rng), ty = tilt(rng);
    const int half = 8 + trial % 24;
    // The vector area grows with delta: aim it between 1e-12 of the two
    // bounds (where the cheap one cannot decide and the exact one can),
    // below both, and above both.
    const auto probe = figure_eight(1e-9, half, tx, ty);
    const SignRule at = sign_by_exact_bound(probe, fit_plane(probe).plane.normal);
    const double per_delta = std::abs(at.along) / 1e-9;
    const double lo = 1e-12 * at.bound / per_delta, hi = 1e-12 * at.squares / per_delta;
    const double w = where(rng);
    const double delta = trial % 3 == 0 ? lo + w * (hi - lo) : trial % 3 == 1 ? lo / 4 : 4 * hi;
    const auto pts = figure_eight(trial % 2 ? delta : -delta, half, tx, ty);
    const PlaneFit fit = fit_plane(pts);
    const SignRule rule = sign_by_exact_bound(pts, fit.plane.normal);
    INFO("trial " << trial << " delta " << delta);
    CHECK(fit.plane.normal == rule.normal);
    between += std::abs(rule.along) > 1e-12 * rule.bound && std::abs(rule.along) <= 1e-12 * rule.squares;
  }
  CHECK(between > 50);  // the exact bound was needed, and agreed
  // Random stars, tilted, either way round.
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<Vec3> pts;
    for (Vec2 q : random_star(20 + trial, static_cast<std::uint32_t>(trial)))
      pts.push_back({q.x, q.y, 0.2 * q.x - 0.1 * q.y});
    if (trial % 2) std::reverse(pts.begin(), pts.end());
    const PlaneFit fit = fit_plane(pts);
    CHECK(fit.plane.normal == sign_by_exact_bound(pts, fit.plane.normal).normal);
  }
}

TEST_CASE("fit_plane measures deviation and survives degenerate input", "[polygon][plane]") {
  SECTION("known out-of-plane offsets") {
    std::vector<Vec3> pts;
    const auto ring = regular_polygon(16);
    for (std::size_t i = 0; i < ring.size(); ++i)
      pts.push_back({ring[i].x, ring[i].y, i % 2 ? 0.01 : -0.01});
    const PlaneFit fit = fit_plane(pts);
    CHECK(fit.max_deviation == Approx(0.01));
    CHECK(fit.rms_deviation == Approx(0.01));
    CHECK(std::abs(fit.plane.normal.z) == Approx(1));
  }
  SECTION("collinear points give a plane containing the line") {
    std::vector<Vec3> pts;
    for (int i = 0; i < 10; ++i) pts.push_back({1.0 * i, 2.0 * i, 0.5 * i});
    const PlaneFit fit = fit_plane(pts);
    const Vec3 dir = normalized(Vec3{1, 2, 0.5});
    CHECK(std::isfinite(fit.plane.normal.x));
    CHECK(norm(fit.plane.normal) == Approx(1));
    CHECK(std::abs(dot(fit.plane.normal, dir)) < 1e-12);
    CHECK(fit.max_deviation < 1e-12);
    CHECK(fit.plane.normal.z > 0);  // rule 2: largest component positive
    // A line in a z plane gets that z plane.
    const PlaneFit flat = fit_plane(std::vector<Vec3>{{0, 0, 3}, {1, 0, 3}, {5, 0, 3}});
    CHECK(flat.plane.normal == Vec3{0, 0, 1});
  }
  SECTION("identical points and empty input") {
    const PlaneFit same = fit_plane(std::vector<Vec3>{{1, 2, 3}, {1, 2, 3}, {1, 2, 3}});
    CHECK(same.plane.normal == Vec3{0, 0, 1});
    CHECK(same.plane.origin == Vec3{1, 2, 3});
    CHECK(same.max_deviation == 0);
    CHECK(same.extent == 0);
    const PlaneFit none = fit_plane(std::vector<Vec3>{});
    CHECK(none.plane.normal == Vec3{0, 0, 1});
  }
}

TEST_CASE("find_self_intersections reports crossings, touches and overlaps", "[polygon][simple]") {
  SECTION("figure eight") {
    const std::vector<Vec2> ring{{0, 0}, {1, 1}, {1, 0}, {0, 1}};
    const auto cs = find_self_intersections(ring);
    REQUIRE(cs.size() == 1);
    CHECK(cs[0].edge_a == 0);
    CHECK(cs[0].edge_b == 2);
    CHECK(cs[0].where.x == Approx(0.5));
    CHECK(cs[0].where.y == Approx(0.5));
  }
  SECTION("a vertex touching a non-adjacent edge") {
    const std::vector<Vec2> ring{{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}};
    const auto cs = find_self_intersections(ring, 0);
    CHECK(pairs_of(cs) == Pairs{{0, 2}, {0, 3}});
    for (const auto& c : cs) CHECK(c.where == Vec2{2, 0});
  }
  SECTION("a repeated vertex") {
    const std::vector<Vec2> ring{{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {1, 1}};
    CHECK(pairs_of(find_self_intersections(ring, 0)) == Pairs{{1, 4}, {1, 5}, {2, 4}, {2, 5}});
  }
  SECTION("collinear overlap with a non-adjacent edge") {
    const std::vector<Vec2> ring{{0, 0}, {4, 0}, {4, 1}, {3, 1}, {3, 0}, {1, 0}, {1, 1}, {0, 1}};
    CHECK(pairs_of(find_self_intersections(ring, 0)) == Pairs{{0, 3}, {0, 4}, {0, 5}});
  }
  SECTION("adjacent edges folding back on each other") {
    const std::vector<Vec2> spike{{0, 0}, {4, 0}, {4, 4}, {2, 4}, {2, 6}, {2, 5}, {0, 4}};
    CHECK(pairs_of(find_self_intersections(spike, 0)).count({3, 4}) == 1);
    const std::vector<Vec2> flat_triangle{{0, 0}, {2, 0}, {1, 0}};
    CHECK(!find_self_intersections(flat_triangle).empty());
    // Edge 3 runs back over edge 0 across the closing point and through point 1.
    const std::vector<Vec2> closing_fold{{1, 0}, {2, 0}, {2, 1}, {3, 0}};
    CHECK(pairs_of(find_self_intersections(closing_fold, 0)) == Pairs{{0, 3}, {1, 3}});
  }
  SECTION("edges with a non-finite end are skipped, not a crash") {
    const std::vector<Vec2> ring{{0, 0}, {1, 1}, {1, 0}, {0, 1}, {NAN, 0}, {INFINITY, 2}};
    CHECK(pairs_of(find_self_intersections(ring, 0)) == Pairs{{0, 2}});
  }
  SECTION("max_reports caps the answer; 0 means all") {
    const std::vector<Vec2> ring{{0, 0}, {4, 0}, {4, 1}, {3, 1}, {3, 0}, {1, 0}, {1, 1}, {0, 1}};
    CHECK(find_self_intersections(ring, 1).size() == 1);
    CHECK(find_self_intersections(ring, 0).size() == 3);
  }
}

TEST_CASE("find_self_intersections finds nothing in simple polygons", "[polygon][simple]") {
  CHECK(find_self_intersections(regular_polygon(100)).empty());
  CHECK(find_self_intersections(comb(30)).empty());
  CHECK(find_self_intersections(spiral(400)).empty());
  CHECK(find_self_intersections(square_with_runs(5)).empty());  // flat vertices are fine
  CHECK(find_self_intersections(std::vector<Vec2>{{0, 0}, {1, 0}, {0, 1}}).empty());
  for (double scale : {1e-6, 1.0, 1e6}) {
    for (std::uint32_t seed = 0; seed < 20; ++seed) {
      const auto ring = transformed(random_star(200, seed), scale, 0.1 * seed, {scale * 3, -scale});
      INFO("scale " << scale << " seed " << seed);
      CHECK(find_self_intersections(ring).empty());
      CHECK(find_self_intersections(reversed(ring)).empty());
    }
  }
}

TEST_CASE("find_self_intersections agrees with all-pairs on random integer rings", "[polygon][simple]") {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 3 + trial % 25;
    const int range = trial % 3 == 0 ? 3 : 20;  // small grids force touches and overlaps
    std::uniform_int_distribution<int> coord(0, range);
    std::vector<Vec2> ring;
    for (int i = 0; i < n; ++i) ring.push_back({1.0 * coord(rng), 1.0 * coord(rng)});
    INFO("trial " << trial);
    CHECK(pairs_of(find_self_intersections(ring, 0)) == brute_force_self(ring));
  }
}

// Smooth curves that loop over themselves: their edges come in few monotone
// runs along each axis (the sweep's sort merges runs on such input).
TEST_CASE("find_self_intersections agrees with all-pairs on looping curves", "[polygon][simple]") {
  for (int trial = 0; trial < 24; ++trial) {
    const int n = 40 + 17 * trial, a = 1 + trial % 4, b = 2 + trial % 3;
    std::vector<Vec2> ring;
    for (int i = 0; i < n; ++i) {
      const double t = 2 * M_PI * i / n;
      ring.push_back({std::round(1000 * std::cos(a * t + 0.3)), std::round(1000 * std::sin(b * t))});
    }
    INFO("trial " << trial);
    CHECK(pairs_of(find_self_intersections(ring, 0)) == brute_force_self(ring));
  }
}

TEST_CASE("find_crossings reports edges of two rings that meet", "[polygon][simple]") {
  const std::vector<Vec2> a{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const auto moved = [&](Vec2 d) { return transformed(a, 1, 0, d); };
  CHECK(pairs_of(find_crossings(a, moved({1, 1}), 0)) == Pairs{{1, 0}, {2, 3}});
  CHECK(find_crossings(a, moved({3, 0})).empty());
  CHECK(find_crossings(a, transformed(a, 0.25, 0, {0.5, 0.5})).empty());  // nested
  CHECK(!find_crossings(a, moved({2, 2})).empty());                       // corner touch
  const auto cs = find_crossings(a, moved({1, 1}), 0);
  for (const auto& c : cs) CHECK((c.where == Vec2{2, 1} || c.where == Vec2{1, 2}));
}

TEST_CASE("point_in_polygon is exact, with the boundary as 0", "[polygon][inside]") {
  const std::vector<Vec2> sq{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  for (const auto& ring : {sq, reversed(sq)}) {
    CHECK(point_in_polygon({1, 1}, ring) == 1);
    CHECK(point_in_polygon({3, 1}, ring) == -1);
    CHECK(point_in_polygon({-1, 0}, ring) == -1);  // on the line of an edge, outside
    CHECK(point_in_polygon({-1, 2}, ring) == -1);
    CHECK(point_in_polygon({2, 1}, ring) == 0);
    CHECK(point_in_polygon({0, 0}, ring) == 0);
    CHECK(point_in_polygon({1, 2}, ring) == 0);
    CHECK(point_in_polygon({1, std::nextafter(2.0, 3.0)}, ring) == -1);
    CHECK(point_in_polygon({1, std::nextafter(2.0, 1.0)}, ring) == 1);
  }
  // Rays through vertices of a comb.
  const auto c = comb(4, 3);
  CHECK(point_in_polygon({0.5, 1}, c) == 1);
  CHECK(point_in_polygon({1.5, 1}, c) == 0);
  CHECK(point_in_polygon({1.5, 2}, c) == -1);
  CHECK(point_in_polygon({-1, 1}, c) == -1);
  CHECK(point_in_polygon({-1, 3}, c) == -1);
  CHECK(point_in_polygon({6.5, 3}, c) == 0);
  CHECK(point_in_polygon({6.5, 2.9}, c) == 1);
  // Every vertex of a random star is on its boundary; the centre is inside.
  const auto star = transformed(random_star(300, 5), 1e-3, 0.3, {7, 7});
  for (Vec2 p : star) CHECK(point_in_polygon(p, star) == 0);
  CHECK(point_in_polygon({7, 7}, star) == 1);
}

TEST_CASE("ring_inside: nested rings only", "[polygon][inside]") {
  const std::vector<Vec2> big{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  const std::vector<Vec2> small{{2, 2}, {4, 2}, {4, 4}, {2, 4}};
  const std::vector<Vec2> touching{{0, 2}, {4, 2}, {4, 4}, {0, 4}};
  CHECK(ring_inside(small, big));
  CHECK(!ring_inside(big, small));
  CHECK(ring_inside(touching, big));
  CHECK(!ring_inside(big, big));
  CHECK(!ring_inside(transformed(small, 1, 0, {20, 0}), big));
}

TEST_CASE("self-intersection check finds nothing on large simple rings", "[polygon][simple]") {
  // Contour-like rings: edges short against the extent, so the sweep meets
  // O(n) candidate pairs. All-pairs would be 12.5M segment tests each.
  std::vector<Vec2> wobbly = regular_polygon(5000);
  for (std::size_t i = 0; i < wobbly.size(); ++i) wobbly[i] = (1 + 0.01 * std::sin(0.37 * static_cast<double>(i))) * wobbly[i];
  const auto spir = spiral(2500);
  const auto teeth = comb(1250);
  for (const std::vector<Vec2>* ring : {&std::as_const(wobbly), &spir, &teeth}) {
    CHECK(find_self_intersections(*ring).empty());
  }
  // A spiky random star is the bad case for box pruning (long edges overlap
  // in x); it is still far from all-pairs.
  const auto star = random_star(5000, 3);
  CHECK(find_self_intersections(star).empty());
}
