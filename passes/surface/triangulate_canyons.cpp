// triangulate-canyons: closes each canyon (the planar polygon between two
// bridges that the composite skips) with triangles in its section's plane,
// data points only. As in the paper, first the open-curve graph search over
// the canyon's two walls (every triangle one wall edge and two spans, the
// spans inside the canyon); where no valid tiling exists that way (paper,
// Figure 7), a general simple-polygon triangulation, with a canyon-polygon
// remark. Either result is then improved by edge flips under a pluggable
// per-triangle evaluation function, lower is better (improve_by_flips in
// runtime/geometry/triangulate.hpp; CompileOptions::canyon_score, --canyon-score):
// an edge is flipped when the worse of its two triangles would score lower
// with the other diagonal. The scores:
//   delaunay      the larger circumradius (Delaunay's criterion; default);
//   cross-canyon  the same, but a triangle with all three corners on one
//                 wall scores three times its circumradius, so flips favour
//                 triangles that reach across the canyon over chords that
//                 close a bay of one wall.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "passes/pass.hpp"
#include "runtime/geometry/polygon.hpp"
#include "runtime/geometry/predicates.hpp"
#include "runtime/geometry/triangulate.hpp"

namespace sdl {
namespace {

// True when the segment ring[i]-ring[j] is a diagonal of the simple polygon
// `ring` (counter-clockwise): it lies inside and crosses no edge.
bool is_diagonal(const std::vector<Vec2>& ring, std::size_t i, std::size_t j) {
  const std::size_t n = ring.size();
  if ((i + 1) % n == j || (j + 1) % n == i) return true;  // a polygon edge
  Vec2 a = ring[i], b = ring[j];
  if (a == b) return false;
  // Inside the cone at i: between the edges to its neighbours.
  Vec2 prev = ring[(i + n - 1) % n], next = ring[(i + 1) % n];
  bool convex = orient2d(prev, a, next) > 0;
  bool in_cone = convex ? orient2d(a, next, b) > 0 && orient2d(prev, a, b) > 0
                        : !(orient2d(a, next, b) <= 0 && orient2d(prev, a, b) <= 0);
  if (!in_cone) return false;
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t l = (k + 1) % n;
    if (k == i || k == j || l == i || l == j) continue;
    Vec2 c = ring[k], d = ring[l];
    int o1 = orient2d(a, b, c), o2 = orient2d(a, b, d), o3 = orient2d(c, d, a), o4 = orient2d(c, d, b);
    if (o1 * o2 <= 0 && o3 * o4 <= 0) {
      if (o1 == 0 && o2 == 0) {  // collinear: overlap only if the projections meet
        auto lo = [](double p, double q) { return std::min(p, q); };
        auto hi = [](double p, double q) { return std::max(p, q); };
        if (hi(c.x, d.x) < lo(a.x, b.x) || hi(a.x, b.x) < lo(c.x, d.x) || hi(c.y, d.y) < lo(a.y, b.y) ||
            hi(a.y, b.y) < lo(c.y, d.y))
          continue;
      }
      return false;
    }
  }
  return true;
}

double tri_area(Vec2 a, Vec2 b, Vec2 c) { return 0.5 * std::fabs(cross(b - a, c - a)); }

// The open-curve search: walls W0 = ring[0..m] and W1 = ring[n-1 .. m]
// reversed, i.e. the ring is split at the two bridge edges (ring[n-1],
// ring[0]) and (ring[m], ring[m+1]). Minimum total area over tilings whose
// spans are all diagonals; empty when none exists.
std::vector<Tri> open_curve_tiling(const std::vector<Vec2>& ring, std::size_t m) {
  const std::size_t n = ring.size();
  // Wall A: indices 0..m (a = 0..m); wall B: indices n-1 down to m+1 (b = 0..nb-1).
  const std::size_t na = m + 1, nb = n - m - 1;
  if (na < 1 || nb < 1) return {};
  auto A = [&](std::size_t a) { return a; };
  auto B = [&](std::size_t b) { return n - 1 - b; };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> cost(na * nb, inf);
  std::vector<char> from(na * nb, 0);  // 1: came along A, 2: along B
  auto at = [&](std::size_t a, std::size_t b) { return a * nb + b; };
  cost[at(0, 0)] = 0;  // span ring[0]-ring[n-1] is the first bridge edge
  for (std::size_t a = 0; a < na; ++a) {
    for (std::size_t b = 0; b < nb; ++b) {
      if (a == 0 && b == 0) continue;
      if (!is_diagonal(ring, A(a), B(b))) continue;
      double best = inf;
      char how = 0;
      if (a > 0 && cost[at(a - 1, b)] < inf) {
        double c = cost[at(a - 1, b)] + tri_area(ring[A(a - 1)], ring[A(a)], ring[B(b)]);
        if (c < best) best = c, how = 1;
      }
      if (b > 0 && cost[at(a, b - 1)] < inf) {
        double c = cost[at(a, b - 1)] + tri_area(ring[A(a)], ring[B(b)], ring[B(b - 1)]);
        if (c < best) best = c, how = 2;
      }
      cost[at(a, b)] = best;
      from[at(a, b)] = how;
    }
  }
  if (!(cost[at(na - 1, nb - 1)] < inf)) return {};
  std::vector<Tri> tris;
  std::size_t a = na - 1, b = nb - 1;
  while (a > 0 || b > 0) {
    char how = from[at(a, b)];
    auto u = static_cast<std::uint32_t>(A(a)), w = static_cast<std::uint32_t>(B(b));
    if (how == 1) {
      tris.push_back({static_cast<std::uint32_t>(A(a - 1)), u, w});
      --a;
    } else {
      tris.push_back({u, w, static_cast<std::uint32_t>(B(b - 1))});
      --b;
    }
  }
  // The ring is counter-clockwise: make every triangle so.
  for (auto& t : tris)
    if (orient2d(ring[t[0]], ring[t[1]], ring[t[2]]) < 0) std::swap(t[1], t[2]);
  return tris;
}

// A canyon traced on both sides of its section (both directions share its
// bridges, lower-branches) has material above and below: neither face is
// surface. Marks both of each such pair. Found here from the rings, not
// flagged where lower-branches chose the bridges: mend-bands may drop one
// canyon of a pair with its band, and the other is then surface.
std::vector<char> shared_canyons(const std::vector<ir::Canyon>& canyons) {
  std::map<std::pair<std::uint32_t, std::vector<std::uint32_t>>, std::vector<std::size_t>> by_ring;
  for (std::size_t i = 0; i < canyons.size(); ++i) {
    std::vector<std::uint32_t> key = canyons[i].ring;
    std::sort(key.begin(), key.end());
    by_ring[{canyons[i].section, std::move(key)}].push_back(i);
  }
  std::vector<char> shared(canyons.size(), 0);
  for (const auto& [key, at] : by_ring)
    if (at.size() == 2 && canyons[at[0]].faces_up != canyons[at[1]].faces_up) shared[at[0]] = shared[at[1]] = 1;
  return shared;
}

}  // namespace

void run_triangulate_canyons(Unit& unit, const CompileOptions& options, DiagnosticEngine& diags) {
  auto& stack = unit.stack;
  auto& mesh = stack.mesh;
  const std::vector<char> shared = shared_canyons(stack.canyons);
  for (std::size_t ci = 0; ci < stack.canyons.size(); ++ci) {
    if (shared[ci]) continue;
    const auto& cy = stack.canyons[ci];
    const auto& sec = stack.sections[cy.section];
    std::vector<Vec2> ring;
    for (auto v : cy.ring) ring.push_back(sec.plane.project(mesh.positions[v]));
    // Split at the bridge edges: consecutive vertices from different contours.
    auto contour_of = [&](std::uint32_t v) { return mesh.origins[v].contour; };
    const std::size_t n = cy.ring.size();
    std::vector<std::size_t> bridge_edges;
    for (std::size_t i = 0; i < n; ++i)
      if (contour_of(cy.ring[i]) != contour_of(cy.ring[(i + 1) % n])) bridge_edges.push_back(i);
    std::vector<Tri> tris;
    if (bridge_edges.size() == 2 && n <= 4000) {
      // Rotate so that the first bridge edge is (n-1, 0).
      std::size_t shift = (bridge_edges[0] + 1) % n;
      std::vector<Vec2> rot(n);
      for (std::size_t i = 0; i < n; ++i) rot[i] = ring[(i + shift) % n];
      std::size_t m = (bridge_edges[1] + n - shift) % n;
      tris = open_curve_tiling(rot, m);
      for (auto& t : tris)
        for (auto& v : t) v = static_cast<std::uint32_t>((v + shift) % n);
    }
    if (tris.empty()) {
      tris = triangulate_polygon(ring);
      if (!tris.empty()) {
        const auto& first = sec.contours[contour_of(cy.ring[0])];
        diags.report(DiagKind::CanyonPolygon, first.name_range,
                     "the canyon at {}/{} in section {} ({} points) is triangulated as a polygon: {}", sec.name,
                     first.name, sec.name, n,
                     bridge_edges.size() == 2 ? "its walls admit no open-curve tiling (paper, Figure 7)"
                                              : "it is not bounded by exactly two walls");
      }
    }
    if (tris.empty()) {
      diags.report(DiagKind::MeshInvalid, sec.name_range,
                   "the canyon between the bridged contours of section {} is not a simple polygon", sec.name);
      continue;
    }
    std::vector<int> wall_of(n);
    for (std::size_t i = 0; i < n; ++i) wall_of[i] = static_cast<int>(contour_of(cy.ring[i]));
    FlipScore score = circumradius_score;
    if (options.canyon_score == CanyonScore::CrossCanyon) {
      // Favour triangles that reach across the canyon: one whose corners all
      // lie on one wall scores three times its circumradius.
      score = [&](Vec2 a, Vec2 b, Vec2 c) {
        auto wall = [&](Vec2 p) {
          for (std::size_t i = 0; i < n; ++i)
            if (ring[i] == p) return wall_of[i];
          return -1;
        };
        int wa = wall(a), wb = wall(b), wc = wall(c);
        double r = circumradius_score(a, b, c);
        return wa == wb && wb == wc ? 3 * r : r;
      };
    }
    improve_by_flips(ring, tris, score);
    for (const auto& t : tris) {
      Triangle tri{cy.ring[t[0]], cy.ring[t[1]], cy.ring[t[2]]};
      if (!cy.faces_up) std::swap(tri[1], tri[2]);
      mesh.add_triangle(tri, TriangleOrigin{TrianglePass::Canyon, cy.tube, cy.section});
    }
  }
}

}  // namespace sdl
