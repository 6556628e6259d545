#include "runtime/tiling/mid_band.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "runtime/geometry/overlap.hpp"
#include "runtime/geometry/polygon.hpp"
#include "runtime/geometry/predicates.hpp"
#include "runtime/geometry/triangulate.hpp"

namespace sdl {
namespace {

// One ring edge at mid-height: its two ring points (mid-vertex ids) and the
// crossings on it, by their parameter along the edge.
struct Edge {
  int side = 0;  // 0: P, 1: Q
  std::uint32_t from = 0, to = 0;
  std::vector<std::pair<double, std::uint32_t>> cuts;
};

bool on_segment(Vec2 p, Vec2 a, Vec2 b) {
  return orient2d(a, b, p) == 0 && std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}

// Winding number of the rings (edges of one side) around p, exact: p is on
// none of them.
int winding(Vec2 p, const std::vector<Edge>& edges, int side, const std::vector<Vec2>& at) {
  int w = 0;
  for (const Edge& e : edges) {
    if (e.side != side) continue;
    const Vec2 c = at[e.from], d = at[e.to];
    if (c.y <= p.y && p.y < d.y && orient2d(c, d, p) > 0) ++w;
    else if (d.y <= p.y && p.y < c.y && orient2d(c, d, p) < 0) --w;
  }
  return w;
}

Box2 box_of(Vec2 a, Vec2 b) {
  return {{std::min(a.x, b.x), std::min(a.y, b.y)}, {std::max(a.x, b.x), std::max(a.y, b.y)}};
}

// Pairs of a P edge and a Q edge whose boxes meet (sorted sweep on x).
std::vector<std::pair<std::size_t, std::size_t>> candidate_pairs(const std::vector<Edge>& edges,
                                                                 const std::vector<Vec2>& at) {
  std::vector<Box2> box(edges.size());
  std::vector<std::size_t> order(edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i) box[i] = box_of(at[edges[i].from], at[edges[i].to]), order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return box[a].lo.x < box[b].lo.x; });
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t i = 0; i < order.size(); ++i)
    for (std::size_t j = i + 1; j < order.size() && box[order[j]].lo.x <= box[order[i]].hi.x; ++j) {
      std::size_t a = order[i], b = order[j];
      if (edges[a].side == edges[b].side || !box[a].overlaps(box[b])) continue;
      if (edges[a].side == 1) std::swap(a, b);
      out.emplace_back(a, b);
    }
  return out;
}

// The region's boundary rings from directed pieces (each vertex starts
// exactly one piece and ends one), triangulated counter-clockwise.
std::optional<std::vector<Tri>> cap(const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pieces,
                                    const std::vector<Vec2>& at) {
  std::map<std::uint32_t, std::uint32_t> next;
  for (auto [a, b] : pieces)
    if (!next.emplace(a, b).second) return std::nullopt;
  std::vector<std::vector<std::uint32_t>> outers, holes;
  std::map<std::uint32_t, char> seen;
  for (auto [a, b] : pieces) {
    if (seen[a]) continue;
    std::vector<std::uint32_t> ring;
    for (std::uint32_t v = a; !seen[v];) {
      seen[v] = 1;
      ring.push_back(v);
      auto it = next.find(v);
      if (it == next.end()) return std::nullopt;
      v = it->second;
      if (v != a && seen[v]) return std::nullopt;
    }
    std::vector<Vec2> pts;
    for (auto v : ring) pts.push_back(at[v]);
    (signed_area(pts) > 0 ? outers : holes).push_back(std::move(ring));
  }
  // Each hole belongs to the smallest outer ring around it.
  std::vector<double> area(outers.size());
  std::vector<std::vector<Vec2>> outer_pts(outers.size());
  for (std::size_t o = 0; o < outers.size(); ++o) {
    for (auto v : outers[o]) outer_pts[o].push_back(at[v]);
    area[o] = signed_area(outer_pts[o]);
  }
  std::vector<std::vector<std::vector<std::uint32_t>>> holes_of(outers.size());
  for (auto& h : holes) {
    std::vector<Vec2> hp;
    for (auto v : h) hp.push_back(at[v]);
    std::size_t best = outers.size();
    for (std::size_t o = 0; o < outers.size(); ++o)
      if (ring_inside(hp, outer_pts[o]) && (best == outers.size() || area[o] < area[best])) best = o;
    if (best == outers.size()) return std::nullopt;
    holes_of[best].push_back(std::move(h));
  }
  std::vector<Tri> tris;
  for (std::size_t o = 0; o < outers.size(); ++o) {
    std::vector<Tri> t;
    if (holes_of[o].empty()) {
      t = triangulate_polygon(outer_pts[o]);
      for (auto& tri : t)
        for (auto& v : tri) v = outers[o][v];
    } else {
      t = triangulate_polygon_with_holes(at, outers[o], holes_of[o]);
    }
    if (t.empty()) return std::nullopt;
    tris.insert(tris.end(), t.begin(), t.end());
  }
  return tris;
}

}  // namespace

std::optional<MidBand> build_mid_band(const MidBandInput& in, std::span<const Vec3> positions, std::uint32_t first_new) {
  // Mid-vertex ids: P's ring points, then Q's, then the crossings.
  std::vector<Vec2> flat;          // 2D positions, in the lower plane's frame
  std::vector<std::uint32_t> src;  // the mesh vertex under each ring point
  auto frame = [&](Vec3 p) { return Vec2{dot(p - in.origin, in.u), dot(p - in.origin, in.v)}; };
  std::size_t np = 0;
  for (int side = 0; side < 2; ++side)
    for (const MidRing& r : side ? in.upper : in.lower)
      for (auto id : r.ids) {
        flat.push_back(frame(positions[id]));
        src.push_back(id);
        np += side == 0;
      }
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (Vec2 p : flat) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  const double extent = std::max(x1 - x0, y1 - y0);

  for (int attempt = 0; attempt < 8; ++attempt) {
    // Q's copy, shifted when an attempt before met a degenerate contact.
    std::vector<Vec2> at = flat;
    if (attempt > 0) {
      const double angle = 0.7 + 2.39996 * attempt, len = 1e-7 * extent * attempt;
      for (std::size_t i = np; i < at.size(); ++i) at[i] = at[i] + Vec2{len * std::cos(angle), len * std::sin(angle)};
    }
    std::vector<Edge> edges;
    std::uint32_t base = 0;
    for (int side = 0; side < 2; ++side)
      for (const MidRing& r : side ? in.upper : in.lower) {
        const auto n = static_cast<std::uint32_t>(r.ids.size());
        for (std::uint32_t i = 0; i < n; ++i) edges.push_back({side, base + i, base + (i + 1) % n, {}});
        base += n;
      }
    // Every contact must be a proper crossing.
    bool general = true;
    std::vector<std::array<std::size_t, 2>> crossing_edges;
    for (auto [e, f] : candidate_pairs(edges, at)) {
      const Vec2 a = at[edges[e].from], b = at[edges[e].to], c = at[edges[f].from], d = at[edges[f].to];
      if (on_segment(a, c, d) || on_segment(b, c, d) || on_segment(c, a, b) || on_segment(d, a, b)) {
        general = false;
        break;
      }
      if (orient2d(a, b, c) * orient2d(a, b, d) < 0 && orient2d(c, d, a) * orient2d(c, d, b) < 0)
        crossing_edges.push_back({e, f});
    }
    if (!general) continue;
    MidBand out;
    for (auto [e, f] : crossing_edges) {
      const Vec2 a = at[edges[e].from], b = at[edges[e].to], c = at[edges[f].from], d = at[edges[f].to];
      const double den = cross(b - a, d - c);
      const double s = cross(c - a, d - c) / den, r = cross(c - a, b - a) / den;
      const auto id = static_cast<std::uint32_t>(at.size());
      at.push_back(a + s * (b - a));
      src.push_back(src[edges[e].from]);
      edges[e].cuts.emplace_back(s, id);
      edges[f].cuts.emplace_back(r, id);
    }
    out.crossings = crossing_edges.size();
    // Inside or outside the other side, for each ring point.
    std::vector<char> inside(np + (at.size() - np - crossing_edges.size()));
    for (std::size_t i = 0; i < inside.size(); ++i) inside[i] = winding(at[i], edges, i < np ? 1 : 0, at) != 0;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> up, down;
    const double mid = 0.5 * (in.lower_height + in.upper_height);
    auto mid_id = [&](std::uint32_t k) { return first_new + k; };
    for (Edge& e : edges) {
      std::sort(e.cuts.begin(), e.cuts.end());
      std::vector<std::uint32_t> seq{e.from};
      for (auto& [s, id] : e.cuts) seq.push_back(id);
      seq.push_back(e.to);
      bool in_other = inside[e.from];
      for (std::size_t k = 0; k + 1 < seq.size(); ++k, in_other = !in_other) {
        const std::pair<std::uint32_t, std::uint32_t> fwd{seq[k], seq[k + 1]}, rev{seq[k + 1], seq[k]};
        if (e.side == 0) (in_other ? down.push_back(rev) : up.push_back(fwd));
        else (in_other ? up.push_back(rev) : down.push_back(fwd));
      }
      // The wall, fanned from the ring point on its own plane.
      const std::uint32_t a = src[e.from], b = src[e.to];
      if (e.side == 0) {  // rising from P: a, b below, seq on top
        out.triangles.push_back({a, b, mid_id(seq.back())});
        for (std::size_t k = seq.size() - 1; k > 0; --k) out.triangles.push_back({a, mid_id(seq[k]), mid_id(seq[k - 1])});
      } else {  // coming down from Q: seq below, a, b on top
        for (std::size_t k = 0; k + 1 < seq.size(); ++k) out.triangles.push_back({a, mid_id(seq[k]), mid_id(seq[k + 1])});
        out.triangles.push_back({a, mid_id(seq.back()), b});
      }
    }
    auto top = cap(up, at), bottom = cap(down, at);
    if (!top || !bottom) return std::nullopt;
    for (const Tri& t : *top) out.triangles.push_back({mid_id(t[0]), mid_id(t[1]), mid_id(t[2])});
    for (const Tri& t : *bottom) out.triangles.push_back({mid_id(t[0]), mid_id(t[2]), mid_id(t[1])});
    for (std::size_t k = 0; k < at.size(); ++k) {
      out.positions.push_back(in.origin + at[k].x * in.u + at[k].y * in.v + mid * in.normal);
      out.copy_of.push_back(src[k]);
    }
    return out;
  }
  return std::nullopt;
}

}  // namespace sdl
