// Ear clipping with exact predicates, then Lawson-style edge flips.
//
// Why ear clipping: caps and canyons are simple polygons of a few hundred
// points whose own vertices must be used; ear clipping needs no extra points
// and, with exact orientation tests, no tolerances. Its worst case is
// O(n^2) ear tests; only reflex and flat vertices can spoil an ear, and they
// are looked up in an x-sorted array, so real contours clip in near-linear time.
#include "runtime/geometry/triangulate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <tuple>
#include <unordered_map>

#include "runtime/geometry/polygon.hpp"
#include "runtime/geometry/predicates.hpp"

namespace sdl {

namespace {

class EarClipper {
 public:
  // `order` lists ring indices counter-clockwise.
  EarClipper(std::span<const Vec2> ring, std::vector<std::uint32_t> order)
      : ring_(ring), order_(std::move(order)) {
    const std::size_t n = order_.size();
    prev_.resize(n);
    next_.resize(n);
    turn_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      prev_[k] = static_cast<std::uint32_t>((k + n - 1) % n);
      next_[k] = static_cast<std::uint32_t>((k + 1) % n);
    }
    for (std::uint32_t k = 0; k < n; ++k) {
      update_turn(k);
      if (turn_[k] <= 0) blockers_.push_back(k);
    }
    std::sort(blockers_.begin(), blockers_.end(), [&](std::uint32_t a, std::uint32_t b) {
      return at(a).x < at(b).x;
    });
    spent_ = 0;
  }

  // The triangles, or empty when no ear can be found (the ring is not simple).
  std::vector<Tri> run() {
    std::vector<Tri> out;
    std::size_t remaining = order_.size();
    out.reserve(remaining - 2);
    std::uint32_t cur = 0;
    std::size_t misses = 0;
    while (remaining > 3) {
      if (is_ear(cur)) {
        const std::uint32_t p = prev_[cur], q = next_[cur];
        out.push_back({order_[p], order_[cur], order_[q]});
        next_[p] = q;
        prev_[q] = p;
        --remaining;
        update_turn(p);
        update_turn(q);
        compact_blockers();
        // Moving on past q rather than clipping p or q next avoids long fans.
        cur = next_[q];
        misses = 0;
      } else {
        cur = next_[cur];
        if (++misses > remaining) return {};
      }
    }
    const std::uint32_t p = prev_[cur], q = next_[cur];
    if (orient2d(at(p), at(cur), at(q)) <= 0) return {};
    out.push_back({order_[p], order_[cur], order_[q]});
    return out;
  }

 private:
  Vec2 at(std::uint32_t k) const { return ring_[order_[k]]; }

  void update_turn(std::uint32_t k) {
    const auto before = turn_[k];
    turn_[k] = static_cast<std::int8_t>(orient2d(at(prev_[k]), at(k), at(next_[k])));
    if (before <= 0 && turn_[k] > 0) ++spent_;
  }

  // Blockers that turned convex stay in the array until they are half of
  // it; then one pass drops them, so scans cost what the live ones cost.
  void compact_blockers() {
    if (2 * spent_ <= blockers_.size()) return;
    std::erase_if(blockers_, [&](std::uint32_t w) { return turn_[w] > 0; });
    spent_ = 0;
  }

  // Convex, and no remaining reflex or flat vertex in the closed triangle. A
  // convex vertex cannot be the only one there in a simple polygon, and a
  // vertex only ever turns from reflex to convex as ears go, so the
  // blockers are a shrinking subset of the initial reflex and flat ones.
  bool is_ear(std::uint32_t k) const {
    if (turn_[k] <= 0) return false;
    const std::uint32_t p = prev_[k], q = next_[k];
    const Vec2 a = at(p), b = at(k), c = at(q);
    const double x0 = std::min({a.x, b.x, c.x}), x1 = std::max({a.x, b.x, c.x});
    const double y0 = std::min({a.y, b.y, c.y}), y1 = std::max({a.y, b.y, c.y});
    auto first = std::lower_bound(blockers_.begin(), blockers_.end(), x0,
                                  [&](std::uint32_t w, double x) { return at(w).x < x; });
    for (auto it = first; it != blockers_.end(); ++it) {
      const std::uint32_t w = *it;
      const Vec2 v = at(w);
      if (v.x > x1) break;
      if (v.y < y0 || v.y > y1 || turn_[w] > 0 || w == p || w == q || removed(w)) continue;
      // The other visit of a keyhole bridge's end: its wedge is apart from this one.
      if (v == a || v == b || v == c) continue;
      if (orient2d(a, b, v) >= 0 && orient2d(b, c, v) >= 0 && orient2d(c, a, v) >= 0) return false;
    }
    return true;
  }

  // A clipped vertex is unlinked from its neighbours but keeps its own links.
  bool removed(std::uint32_t w) const { return next_[prev_[w]] != w; }

  std::span<const Vec2> ring_;
  std::vector<std::uint32_t> order_;
  std::vector<std::uint32_t> prev_, next_;
  std::vector<std::int8_t> turn_;         // orient2d(prev, k, next)
  std::vector<std::uint32_t> blockers_;  // reflex or flat at the start, by x
  std::size_t spent_ = 0;                // blockers that have turned convex
};

}  // namespace

std::vector<Tri> triangulate_polygon(std::span<const Vec2> ring) {
  const std::size_t n = ring.size();
  if (n < 3 || n > std::numeric_limits<std::uint32_t>::max()) return {};
  for (Vec2 p : ring)
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return {};
  // Checking simplicity up front (O(n log n)) is what makes ear clipping's
  // "an ear always exists" true, and keeps non-simple input from producing
  // overlapping triangles.
  if (!find_self_intersections(ring, 1).empty()) return {};

  // Orientation, exactly: the lowest-leftmost vertex of a simple polygon is
  // strictly convex.
  std::size_t m = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (ring[i].x < ring[m].x || (ring[i].x == ring[m].x && ring[i].y < ring[m].y)) m = i;
  const int o = orient2d(ring[(m + n - 1) % n], ring[m], ring[(m + 1) % n]);
  if (o == 0) return {};
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i)
    order[i] = static_cast<std::uint32_t>(o > 0 ? i : n - 1 - i);
  return EarClipper(ring, std::move(order)).run();
}

namespace {

// True when segment a-b meets none of `edges` (pairs of point indices) except
// at a or b themselves, and runs through no point.
bool clear_segment(std::span<const Vec2> pts, Vec2 a, Vec2 b,
                   const std::vector<std::array<std::uint32_t, 2>>& edges) {
  const double x0 = std::min(a.x, b.x), x1 = std::max(a.x, b.x);
  const double y0 = std::min(a.y, b.y), y1 = std::max(a.y, b.y);
  for (const auto& e : edges) {
    const Vec2 c = pts[e[0]], d = pts[e[1]];
    if (std::max(c.x, d.x) < x0 || std::min(c.x, d.x) > x1 || std::max(c.y, d.y) < y0 ||
        std::min(c.y, d.y) > y1)
      continue;
    if (c != a && c != b && orient2d(a, b, c) == 0 && c.x >= x0 && c.x <= x1 && c.y >= y0 && c.y <= y1)
      return false;
    if (c == a || c == b || d == a || d == b) continue;
    const int o1 = orient2d(a, b, c), o2 = orient2d(a, b, d), o3 = orient2d(c, d, a), o4 = orient2d(c, d, b);
    if (o1 * o2 < 0 && o3 * o4 < 0) return false;
  }
  return true;
}

std::vector<Vec2> positions(std::span<const Vec2> points, std::span<const std::uint32_t> ring) {
  std::vector<Vec2> out;
  out.reserve(ring.size());
  for (auto i : ring) out.push_back(points[i]);
  return out;
}

}  // namespace

std::vector<Tri> triangulate_polygon_with_holes(std::span<const Vec2> points, std::span<const std::uint32_t> outer,
                                                const std::vector<std::vector<std::uint32_t>>& holes) {
  if (outer.size() < 3) return {};
  for (auto i : outer)
    if (i >= points.size() || !std::isfinite(points[i].x) || !std::isfinite(points[i].y)) return {};
  auto simple = [&](const std::vector<Vec2>& r) { return find_self_intersections(r, 1).empty(); };
  std::vector<std::uint32_t> ring(outer.begin(), outer.end());
  if (!simple(positions(points, ring))) return {};
  if (signed_area(positions(points, ring)) < 0) std::reverse(ring.begin(), ring.end());
  std::vector<std::vector<std::uint32_t>> left;
  for (const auto& h : holes) {
    if (h.size() < 3) return {};
    for (auto i : h)
      if (i >= points.size() || !std::isfinite(points[i].x) || !std::isfinite(points[i].y)) return {};
    auto pos = positions(points, h);
    if (!simple(pos)) return {};
    left.push_back(h);
    if (signed_area(pos) > 0) std::reverse(left.back().begin(), left.back().end());  // holes run clockwise
  }
  while (!left.empty()) {
    std::vector<std::array<std::uint32_t, 2>> edges;
    for (std::size_t i = 0; i < ring.size(); ++i) edges.push_back({ring[i], ring[(i + 1) % ring.size()]});
    for (const auto& h : left)
      for (std::size_t i = 0; i < h.size(); ++i) edges.push_back({h[i], h[(i + 1) % h.size()]});
    // A point the ring already visits twice (a bridge end) has two wedges; leave it be.
    std::vector<std::uint32_t> sorted(ring);
    std::sort(sorted.begin(), sorted.end());
    struct Candidate {
      double d;
      std::uint32_t hole, at, slot;
    };
    std::vector<Candidate> cands;
    for (std::uint32_t s = 0; s < ring.size(); ++s) {
      auto [lo, hi] = std::equal_range(sorted.begin(), sorted.end(), ring[s]);
      if (hi - lo != 1) continue;
      for (std::uint32_t h = 0; h < left.size(); ++h)
        for (std::uint32_t m = 0; m < left[h].size(); ++m) {
          const Vec2 d = points[left[h][m]] - points[ring[s]];
          cands.push_back({dot(d, d), h, m, s});
        }
    }
    std::sort(cands.begin(), cands.end(), [](const Candidate& x, const Candidate& y) {
      return std::tie(x.d, x.hole, x.at, x.slot) < std::tie(y.d, y.hole, y.at, y.slot);
    });
    bool joined = false;
    for (const auto& c : cands) {
      const auto& h = left[c.hole];
      const Vec2 a = points[h[c.at]], b = points[ring[c.slot]];
      if (a == b || !clear_segment(points, a, b, edges)) continue;
      // ring[slot], then the hole from `at` all the way round back to `at`, then ring[slot] again.
      std::vector<std::uint32_t> keyhole(ring.begin(), ring.begin() + c.slot + 1);
      for (std::size_t i = 0; i <= h.size(); ++i) keyhole.push_back(h[(c.at + i) % h.size()]);
      keyhole.insert(keyhole.end(), ring.begin() + c.slot, ring.end());
      ring = std::move(keyhole);
      left.erase(left.begin() + c.hole);
      joined = true;
      break;
    }
    if (!joined) return {};
  }
  return EarClipper(points, std::move(ring)).run();
}

double circumradius_score(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 ab = b - a, bc = c - b, ca = a - c;
  const double lab = norm(ab), lbc = norm(bc), lca = norm(ca);
  // The area from the two shorter edges: most accurate for slivers, and the
  // same whichever vertex the triangle is listed from.
  const double twice_area = lab >= lbc && lab >= lca ? std::abs(cross(bc, ca))
                            : lbc >= lca             ? std::abs(cross(ca, ab))
                                                     : std::abs(cross(ab, bc));
  if (!(twice_area > 0)) return std::numeric_limits<double>::infinity();
  // R = |ab| |bc| |ca| / (4 area)
  return lab * lbc * lca / (2 * twice_area);
}

namespace {

constexpr double kFlipMargin = 1e-9;  // relative; ties between diagonals never flip
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

}  // namespace

// Half-edge h = 3t + k runs from triangles[t][k] to triangles[t][(k+1)%3];
// twin[h] is the opposite half-edge or kNone on the boundary. Each flip
// lowers the larger score of a quad's two triangles, so the scores sorted
// from the largest down fall lexicographically: no triangulation repeats
// and flipping ends. Scores are taken in a canonical vertex rotation so
// that a triangle's score does not depend on how it is stored.
std::size_t improve_by_flips(std::span<const Vec2> points, std::vector<Tri>& triangles,
                             const FlipScore& score) {
  const std::size_t nt = triangles.size();
  if (nt < 2) return 0;
  for (const Tri& t : triangles)
    for (std::uint32_t v : t)
      if (v >= points.size()) return 0;

  auto tri_score = [&](const Tri& t) {
    const std::size_t r = t[0] < t[1] ? (t[0] < t[2] ? 0 : 2) : (t[1] < t[2] ? 1 : 2);
    return score(points[t[r]], points[t[(r + 1) % 3]], points[t[(r + 2) % 3]]);
  };
  std::vector<double> scores(nt);
  for (std::size_t t = 0; t < nt; ++t) scores[t] = tri_score(triangles[t]);

  std::vector<std::uint32_t> twin(3 * nt, kNone);
  {
    // A directed edge used twice makes the input non-manifold there; such
    // edges are left alone.
    std::unordered_map<std::uint64_t, std::uint32_t> half;
    half.reserve(3 * nt);
    std::vector<std::uint8_t> bad(3 * nt, 0);
    for (std::uint32_t h = 0; h < 3 * nt; ++h) {
      const Tri& t = triangles[h / 3];
      auto [it, fresh] = half.emplace(edge_key(t[h % 3], t[(h % 3 + 1) % 3]), h);
      if (!fresh) bad[h] = bad[it->second] = 1;
    }
    for (std::uint32_t h = 0; h < 3 * nt; ++h) {
      if (bad[h]) continue;
      const Tri& t = triangles[h / 3];
      auto it = half.find(edge_key(t[(h % 3 + 1) % 3], t[h % 3]));
      if (it != half.end() && !bad[it->second]) twin[h] = it->second;
    }
  }

  std::vector<std::uint32_t> stack;
  for (std::uint32_t h = 0; h < 3 * nt; ++h)
    if (twin[h] != kNone && h < twin[h]) stack.push_back(h);

  // A guard against pathological custom scores; the Delaunay score ends in O(n^2).
  const std::size_t max_flips = std::max<std::size_t>(1000, nt * nt);
  std::size_t flips = 0;
  auto link = [&](std::uint32_t h, std::uint32_t g) {
    twin[h] = g;
    if (g != kNone) twin[g] = h;
  };
  while (!stack.empty() && flips < max_flips) {
    const std::uint32_t h = stack.back();
    stack.pop_back();
    const std::uint32_t g = twin[h];
    if (g == kNone) continue;
    const std::uint32_t t1 = h / 3, k1 = h % 3, t2 = g / 3, k2 = g % 3;
    // t1 = (a, b, c) from h, t2 = (b, a, d) from g; the quad is a, d, b, c.
    const std::uint32_t a = triangles[t1][k1], b = triangles[t1][(k1 + 1) % 3];
    const std::uint32_t c = triangles[t1][(k1 + 2) % 3], d = triangles[t2][(k2 + 2) % 3];
    const Vec2 pa = points[a], pb = points[b], pc = points[c], pd = points[d];
    // Strictly convex quad only, so both new triangles are proper and CCW.
    if (orient2d(pa, pb, pc) <= 0 || orient2d(pb, pa, pd) <= 0 || orient2d(pd, pb, pc) <= 0 ||
        orient2d(pc, pa, pd) <= 0)
      continue;
    const Tri n1{c, a, d}, n2{d, b, c};
    const double s1 = tri_score(n1), s2 = tri_score(n2);
    const double before = std::max(scores[t1], scores[t2]);
    const double after = std::max(s1, s2);
    // An infinite score (a sliver) is beaten by any finite one.
    const double bar = std::isinf(before) ? before : before - kFlipMargin * std::abs(before);
    if (!(after < bar)) continue;  // also false for NaN

    const std::uint32_t ca = twin[3 * t1 + (k1 + 2) % 3], bc = twin[3 * t1 + (k1 + 1) % 3];
    const std::uint32_t ad = twin[3 * t2 + (k2 + 1) % 3], db = twin[3 * t2 + (k2 + 2) % 3];
    triangles[t1] = n1;  // edges c-a, a-d, d-c
    triangles[t2] = n2;  // edges d-b, b-c, c-d
    scores[t1] = s1;
    scores[t2] = s2;
    link(3 * t1 + 0, ca);
    link(3 * t1 + 1, ad);
    link(3 * t2 + 0, db);
    link(3 * t2 + 1, bc);
    link(3 * t1 + 2, 3 * t2 + 2);
    for (std::uint32_t e : {3 * t1 + 0, 3 * t1 + 1, 3 * t2 + 0, 3 * t2 + 1})
      if (twin[e] != kNone) stack.push_back(e);
    ++flips;
  }
  return flips;
}

}  // namespace sdl
