#include "runtime/mesh/layered_check.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <span>
#include <unordered_map>
#include <vector>

#include "runtime/mesh/band_certificate.hpp"
#include "runtime/mesh/box_grid.hpp"
#include "runtime/parallel.hpp"
#include "runtime/geometry/predicates.hpp"
#include "runtime/geometry/tri_intersect.hpp"

namespace sdl {
namespace {

constexpr std::uint32_t kNone = 0xffffffffu;
constexpr std::uint32_t kInner = kNone - 1;  // caps_proven: a level vertex on no ring

// What the proof reads of a mesh: its positions and some of its triangles
// (a mesh layered in part is proven on its layered triangles, over the
// same positions, without a copy of them).
struct MeshView {
  std::span<const Vec3> positions;
  std::span<const Triangle> triangles;
};

double coord(const Vec3& p, int k) { return k == 0 ? p.x : k == 1 ? p.y : p.z; }

// The in-plane coordinates when axis k is constant.
Vec2 plane_of(const Vec3& p, int k) {
  return k == 2 ? Vec2{p.x, p.y} : k == 0 ? Vec2{p.y, p.z} : Vec2{p.z, p.x};
}

std::uint64_t bits_of(double d) {
  d += 0.0;  // -0 and +0 are one level
  std::uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}

struct Layers {
  int axis = 2;
  std::uint32_t levels = 0;
  std::vector<std::uint32_t> level;  // per vertex, kNone when unused
};

// Levels along axis k, or false when they are too many to be tiled rings.
bool layer(const MeshView& mesh, const std::vector<std::uint8_t>& used, std::size_t used_count, int k, Layers& out) {
  const auto& pos = mesh.positions;
  std::unordered_map<std::uint64_t, std::uint32_t> ids;
  std::vector<double> values;
  std::vector<std::uint32_t> level(pos.size(), kNone);
  std::uint64_t last_bits = 0;
  std::uint32_t last_id = kNone;
  // Each level needs three vertices (a ring or a flat triangle) to be proven.
  const std::size_t max_levels = used_count / 3;
  for (std::size_t v = 0; v < pos.size(); ++v) {
    if (!used[v]) continue;
    const double c = coord(pos[v], k);
    const std::uint64_t b = bits_of(c);
    if (last_id == kNone || b != last_bits) {
      auto [it, fresh] = ids.try_emplace(b, static_cast<std::uint32_t>(values.size()));
      if (fresh) {
        values.push_back(c + 0.0);
        if (values.size() > max_levels) return false;
      }
      last_bits = b;
      last_id = it->second;
    }
    level[v] = last_id;
  }
  std::vector<std::uint32_t> order(values.size()), rank(values.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return values[a] < values[b]; });
  for (std::uint32_t r = 0; r < order.size(); ++r) rank[order[r]] = r;
  for (auto& l : level)
    if (l != kNone) l = rank[l];
  out.axis = k;
  out.levels = static_cast<std::uint32_t>(values.size());
  out.level = std::move(level);
  return true;
}

bool on_segment(Vec2 a, Vec2 b, Vec2 p) {  // p on ab, given collinear
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}
// Closed segments ab and cd meet (exact).
bool segments_meet(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = orient2d(a, b, c), o2 = orient2d(a, b, d);
  if (o1 * o2 > 0) return false;
  const int o3 = orient2d(c, d, a), o4 = orient2d(c, d, b);
  if (o3 * o4 > 0) return false;
  if (o1 != 0 || o2 != 0 || o3 != 0 || o4 != 0) return true;  // proper or touching crossing
  // All four collinear: overlap of the boxes decides.
  return on_segment(a, b, c) || on_segment(a, b, d) || on_segment(c, d, a) || on_segment(c, d, b);
}
int sgn(double d) { return (d > 0) - (d < 0); }
// Segments s-b and s-c from a shared endpoint s overlap beyond it.
bool overlap_from(Vec2 s, Vec2 b, Vec2 c) {
  if (orient2d(s, b, c) != 0) return false;
  // Collinear through s: same direction iff both coordinate signs agree
  // (exact: comparisons of doubles).
  return sgn(b.x - s.x) == sgn(c.x - s.x) && sgn(b.y - s.y) == sgn(c.y - s.y);
}
bool in_closed_triangle(Vec2 a, Vec2 b, Vec2 c, Vec2 p) {
  const int o = orient2d(a, b, c);
  if (o == 0) return true;  // degenerate: never proven (its edges overlap anyway)
  const int x = orient2d(a, b, p) * o, y = orient2d(b, c, p) * o, z = orient2d(c, a, p) * o;
  return x >= 0 && y >= 0 && z >= 0;
}

// The in-plane coordinates of the vertices, read on the fly.
struct Plane {
  const Vec3* pos = nullptr;
  int axis = 2;
  Vec2 operator[](std::size_t v) const { return plane_of(pos[v], axis); }
};

enum Kind : std::uint8_t { Point, Segment, Flat };
struct Item {
  double lu, hu, lv, hv;
  std::uint64_t key;  // segments: min << 32 | max; else 0
  Kind kind;
  std::uint32_t i[3];
};

Item item_of(Kind kind, const std::uint32_t* ids, int count, const Plane& p2) {
  Item it{};
  it.kind = kind;
  it.lu = it.lv = INFINITY;
  it.hu = it.hv = -INFINITY;
  for (int j = 0; j < count; ++j) {
    it.i[j] = ids[j];
    const Vec2 p = p2[ids[j]];
    it.lu = std::min(it.lu, p.x), it.hu = std::max(it.hu, p.x);
    it.lv = std::min(it.lv, p.y), it.hv = std::max(it.hv, p.y);
  }
  if (kind == Segment) it.key = (std::uint64_t{std::min(ids[0], ids[1])} << 32) | std::max(ids[0], ids[1]);
  return it;
}

// The pair meets improperly in the level's arrangement (see the header; pairs
// not needed by the argument, like segment-triangle, return false).
bool improper(const Item& a0, const Item& b0, const Plane& p2) {
  const Item& a = a0.kind <= b0.kind ? a0 : b0;
  const Item& b = a0.kind <= b0.kind ? b0 : a0;
  if (a.kind == Point) {
    const std::uint32_t v = a.i[0];
    const Vec2 p = p2[v];
    if (b.kind == Point) return b.i[0] != v && p2[b.i[0]] == p;
    if (b.kind == Segment) {
      if (b.i[0] == v || b.i[1] == v) return false;
      const Vec2 s = p2[b.i[0]], t = p2[b.i[1]];
      return orient2d(s, t, p) == 0 && on_segment(s, t, p);
    }
    if (b.i[0] == v || b.i[1] == v || b.i[2] == v) return false;
    return in_closed_triangle(p2[b.i[0]], p2[b.i[1]], p2[b.i[2]], p);
  }
  if (a.kind == Segment && b.kind == Segment) {
    if (a.key == b.key) return false;  // the same edge, from two triangles
    const std::uint32_t a0i = a.i[0], a1i = a.i[1], b0i = b.i[0], b1i = b.i[1];
    const Vec2 A0 = p2[a0i], A1 = p2[a1i], B0 = p2[b0i], B1 = p2[b1i];
    if (a0i == b0i) return overlap_from(A0, A1, B1);
    if (a0i == b1i) return overlap_from(A0, A1, B0);
    if (a1i == b0i) return overlap_from(A1, A0, B1);
    if (a1i == b1i) return overlap_from(A1, A0, B0);
    return segments_meet(A0, A1, B0, B1);
  }
  return false;
}

// A slab triangle as (P_i, P_i+1, Q_j) = (a, b, q), lower, or (P_i, Q_j+1, Q_j) = (a, b, q).
struct Form {
  std::uint32_t a, b, q;
  bool lower;
};

struct BandBox {
  double lu, hu, lv, hv;
  std::uint32_t band;
};

// The box of a slab triangle or band on each of its two levels (0: z_L,
// 1: z_L+1): at fraction t between them, every point of it lies in the box
// (1-t) box0 + t box1 (a point is (1-t) p + t q, p and q in the hulls of its
// vertices on each level).
struct Moving {
  double lo[2][2], hi[2][2];  // [level][u or v]
};

struct Buffers {
  std::vector<Form> form;
  std::vector<std::uint32_t> chain;
  std::vector<BandBox> boxes, sorted_boxes;
  std::vector<Moving> moving;
  std::vector<std::uint64_t> keys_above, keys_below;
  std::vector<std::uint32_t> walk, band_start, members;
  std::size_t bands_tested = 0;  // by band_proven_exactly, over the chunk's slabs
  std::vector<detail::PreparedTriangle> prepared;
  std::vector<std::uint8_t> certified, is_open;
  std::vector<std::array<std::uint32_t, 2>> pairs;
  std::vector<std::uint32_t> ring_start, ring_verts, on_boundary;
  std::vector<std::pair<std::uint64_t, bool>> flat_edges;  // (lower << 32 | higher, lower first)
  std::vector<std::uint32_t> Pid, Qid;
  std::vector<Item> items;
  std::vector<std::array<std::uint32_t, 3>> flats;
  std::vector<Vec3> P, Q;
  std::vector<Triangle> local;
  std::vector<std::uint32_t> next, band_of;
  std::vector<std::uint8_t> visited;
  std::vector<std::pair<double, std::uint32_t>> by_lu;
  std::vector<Item> sorted;
};

// The sweep over items sorted by lu: test(a, b) on every pair whose boxes
// meet; false when a test says improper or the pairs exceed the budget.
template <typename Test>
bool sweep(std::vector<Item>& items, Buffers& buf, std::size_t budget, Test&& test) {
  auto& by_lu = buf.by_lu;
  by_lu.resize(items.size());
  for (std::uint32_t i = 0; i < items.size(); ++i) by_lu[i] = {items[i].lu, i};
  std::sort(by_lu.begin(), by_lu.end());
  auto& sorted = buf.sorted;
  sorted.resize(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) sorted[i] = items[by_lu[i].second];
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const Item& a = sorted[i];
    for (std::size_t j = i + 1; j < sorted.size() && sorted[j].lu <= a.hu; ++j) {
      const Item& b = sorted[j];
      if (b.lv > a.hv || a.lv > b.hv) continue;
      if (++pairs > budget) return false;
      if (test(a, b)) return false;
    }
  }
  return true;
}

// What a slab's task found: every band certified and apart (Proven), some
// bands left open (Partial: their triangles in the slab's list), or the
// slab not split into bands at all (Open).
enum class Verdict : std::uint8_t { Proven, Partial, Open };

struct Context {
  MeshView mesh;
  const Layers& layers;
  Plane p2;                                // in-plane coordinates per vertex
  std::vector<std::uint32_t> tri_start;    // bucket 2L: flat at L, 2L+1: slab L
  std::vector<std::uint32_t> tris;
  std::vector<std::uint32_t> vert_start;   // vertices by level
  std::vector<std::uint32_t> verts;
  std::vector<std::uint8_t> in_edge;       // vertex is an end of an in-plane edge
  // Per vertex; set to kNone and then written only by the task of the
  // vertex's level (out) or of the slab above (start_a) or below it (start_b).
  // out is start_b's memory: the slabs all run before the levels.
  std::uint32_t* out;                      // level: the ring edge a -> out[a] seen
  std::uint32_t* start_a;                  // slab: the (P_i, P_i+1, Q_j) triangle with P_i here
  std::uint32_t* start_b;                  // slab: the (P_i, Q_j+1, Q_j) triangle with Q_j here
  std::vector<Verdict> slab_verdict;       // per slab, for the levels' shortcut
};

std::span<const std::uint32_t> level_verts(const Context& c, std::uint32_t L) {
  return {c.verts.data() + c.vert_start[L], c.verts.data() + c.vert_start[L + 1]};
}

std::span<const std::uint32_t> bucket(const Context& c, std::size_t b) {
  return {c.tris.data() + c.tri_start[b], c.tris.data() + c.tri_start[b + 1]};
}

// f(a, b) for each directed edge a -> b of bucket b's triangles with both
// ends on level L, in triangle order; false from f stops it and is returned.
template <class F>
bool each_level_edge(const Context& c, std::size_t b, std::uint32_t L, F&& f) {
  const auto& lev = c.layers.level;
  const auto& tris = c.mesh.triangles;
  for (std::uint32_t t : bucket(c, b))
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t x = tris[t][e], y = tris[t][(e + 1) % 3];
      if (lev[x] == L && lev[y] == L && !f(x, y)) return false;
    }
  return true;
}

// p lies strictly inside the simple ring (exact crossing count); false
// when outside, and `on` set when on it.
bool inside_ring(Vec2 p, std::span<const std::uint32_t> ring, const Plane& p2, bool& on) {
  bool in = false;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2 a = p2[ring[i]], b = p2[ring[i + 1 == ring.size() ? 0 : i + 1]];
    if (a == p) on = true;
    if ((a.y > p.y) == (b.y > p.y)) continue;
    const int o = orient2d(a, b, p);
    if (o == 0) on = true;
    if ((b.y > a.y) == (o > 0)) in = !in;
  }
  return in && !on;
}

// Step 2'' of the header: level L's flat triangles cap whole rings of the
// slab marked in out[] (each level vertex on exactly one such ring).
bool caps_proven(const Context& c, std::uint32_t L, Buffers& buf) {
  const auto& tris = c.mesh.triangles;
  const auto verts = level_verts(c, L);
  // Rings: the cycles of out[], labelled in start_a (free once the slabs
  // are done); a vertex with no ring edge is an inner vertex of a cap.
  std::uint32_t* ring_of = c.start_a;
  for (std::uint32_t v : verts) ring_of[v] = c.out[v] == kNone ? kInner : kNone;
  auto& ring_start = buf.ring_start;
  auto& ring_verts = buf.ring_verts;
  ring_start.assign(1, 0);
  ring_verts.clear();
  for (std::uint32_t v : verts) {
    if (ring_of[v] != kNone) continue;
    const std::uint32_t r = static_cast<std::uint32_t>(ring_start.size() - 1);
    std::uint32_t x = v;
    do {
      if (ring_of[x] != kNone || c.layers.level[x] != L) return false;  // not disjoint cycles
      ring_of[x] = r;
      ring_verts.push_back(x);
      x = c.out[x];
    } while (x != v);
    ring_start.push_back(static_cast<std::uint32_t>(ring_verts.size()));
  }
  const std::size_t rings = ring_start.size() - 1;
  // Flat edges: interior ones twice, opposite ways; the others ring edges.
  auto& edges = buf.flat_edges;
  edges.clear();
  int sign = 0;
  for (std::uint32_t t : bucket(c, std::size_t{2} * L)) {
    const Triangle& tri = tris[t];
    const int o = orient2d(c.p2[tri[0]], c.p2[tri[1]], c.p2[tri[2]]);
    if (o == 0 || (sign != 0 && o != sign)) return false;
    sign = o;
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = tri[e], b = tri[(e + 1) % 3];
      edges.push_back({(std::uint64_t{std::min(a, b)} << 32) | std::max(a, b), a < b});
    }
  }
  std::sort(edges.begin(), edges.end());
  auto& on_boundary = buf.on_boundary;
  on_boundary.assign(rings, 0);
  for (std::size_t i = 0; i < edges.size();) {
    const std::uint64_t key = edges[i].first;
    std::size_t j = i;
    while (j < edges.size() && edges[j].first == key) ++j;
    if (j - i == 2 && edges[i].second != edges[i + 1].second) {
      i = j;
      continue;
    }
    if (j - i != 1) return false;
    const std::uint32_t lo = static_cast<std::uint32_t>(key >> 32), hi = static_cast<std::uint32_t>(key & 0xffffffffu);
    if ((c.out[lo] != hi && c.out[hi] != lo) || ring_of[lo] == kInner) return false;
    ++on_boundary[ring_of[lo]];
    i = j;
  }
  // Capped rings are capped all round; flats touch only capped rings.
  for (std::size_t r = 0; r < rings; ++r)
    if (on_boundary[r] != 0 && on_boundary[r] != ring_start[r + 1] - ring_start[r]) return false;
  for (std::uint32_t t : bucket(c, std::size_t{2} * L))
    for (std::uint32_t v : tris[t])
      if (ring_of[v] != kInner && on_boundary[ring_of[v]] == 0) return false;
  // No ring inside a capped one: rings are disjoint, so one vertex decides.
  auto& boxes = buf.boxes;
  boxes.clear();
  for (std::uint32_t r = 0; r < rings; ++r) {
    BandBox box{INFINITY, -INFINITY, INFINITY, -INFINITY, r};
    for (std::uint32_t k = ring_start[r]; k < ring_start[r + 1]; ++k) {
      const Vec2 p = c.p2[ring_verts[k]];
      box.lu = std::min(box.lu, p.x), box.hu = std::max(box.hu, p.x);
      box.lv = std::min(box.lv, p.y), box.hv = std::max(box.hv, p.y);
    }
    boxes.push_back(box);
  }
  std::sort(boxes.begin(), boxes.end(), [](const BandBox& a, const BandBox& b) { return a.lu < b.lu; });
  std::size_t work = 0;
  for (std::size_t a = 0; a < boxes.size(); ++a)
    for (std::size_t b = a + 1; b < boxes.size() && boxes[b].lu <= boxes[a].hu; ++b) {
      if (boxes[b].lv > boxes[a].hv || boxes[a].lv > boxes[b].hv) continue;
      for (auto [r, h] : {std::pair{boxes[a].band, boxes[b].band}, std::pair{boxes[b].band, boxes[a].band}}) {
        if (on_boundary[r] == 0) continue;
        const std::span<const std::uint32_t> ring{ring_verts.data() + ring_start[r], ring_verts.data() + ring_start[r + 1]};
        if ((work += ring.size()) > 64 * ring_verts.size() + 100000) return false;
        bool on = false;
        if (inside_ring(c.p2[ring_verts[ring_start[h]]], ring, c.p2, on) || on) return false;
      }
    }
  return true;
}

// Step 2' of the header where out[] cannot say it (a composite ring passes
// a vertex twice): level L's in-plane edges of one slab beside it, as
// undirected edges, are all edges of the other, and that other is proven.
bool edges_of_one_proven_slab(const Context& c, std::uint32_t L, Buffers& buf) {
  auto keys = [&](std::size_t b, std::vector<std::uint64_t>& out) {
    out.clear();
    each_level_edge(c, b, L, [&](std::uint32_t x, std::uint32_t y) {
      out.push_back((std::uint64_t{std::min(x, y)} << 32) | std::max(x, y));
      return true;
    });
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  };
  auto& above = buf.keys_above;
  auto& below = buf.keys_below;
  keys(std::size_t{2} * L + 1, above);
  keys(std::size_t{2} * L - 1, below);
  if (c.slab_verdict[L] == Verdict::Proven && std::includes(above.begin(), above.end(), below.begin(), below.end()))
    return true;
  return c.slab_verdict[L - 1] == Verdict::Proven &&
         std::includes(below.begin(), below.end(), above.begin(), above.end());
}

// Step 2 of the header for level L.
enum class LevelVerdict : std::uint8_t { Unproven, Swept, Shortcut };  // Shortcut: 2' or 2'', no sweep
LevelVerdict check_level(const Context& c, std::uint32_t L, Buffers& buf) {
  const auto& tris = c.mesh.triangles;
  // In-plane edges: lower edges of slab L, upper edges of slab L-1, flat
  // edges. A ring edge is in one triangle of each slab, a -> b in the one
  // above and b -> a in the one below: out[a] = b marks it.
  const std::size_t above = std::size_t{2} * L + 1;
  const bool has_above = above + 1 < c.tri_start.size();
  for (std::uint32_t v : level_verts(c, L)) c.out[v] = kNone;
  const bool flat = !bucket(c, std::size_t{2} * L).empty();
  // The usual level: no isolated vertex, and every in-plane edge of the
  // slabs on a ring of slab L's bands (or, with none, of slab L-1's): that
  // slab's task proved those rings simple and apart (header, 2'). Its flat
  // triangles, if any, must be caps of those rings (2'').
  bool isolated = false;
  for (std::uint32_t i = c.vert_start[L]; i < c.vert_start[L + 1]; ++i) isolated |= !c.in_edge[c.verts[i]];
  if (!isolated) {
    std::size_t lower = 0, extra = 0, twice = 0;
    auto mark = [&](std::uint32_t a, std::uint32_t b) {
      if (c.out[a] == kNone) c.out[a] = b;
      else twice += c.out[a] != b;
      return true;
    };
    if (has_above)
      each_level_edge(c, above, L, [&](std::uint32_t a, std::uint32_t b) {
        ++lower;
        return mark(a, b);
      });
    if (L > 0 && lower > 0)
      each_level_edge(c, std::size_t{2} * L - 1, L, [&](std::uint32_t a, std::uint32_t b) {
        extra += c.out[b] != a;
        return true;
      });
    else if (L > 0 && flat)
      each_level_edge(c, std::size_t{2} * L - 1, L, mark);
    // Only rings that slab's task proved simple and apart.
    const bool proven = lower > 0 ? c.slab_verdict[L] == Verdict::Proven
                                  : L > 0 && c.slab_verdict[L - 1] == Verdict::Proven;
    if (extra == 0 && proven && (!flat || (twice == 0 && caps_proven(c, L, buf)))) return LevelVerdict::Shortcut;
    if (!flat && L > 0 && lower > 0 && edges_of_one_proven_slab(c, L, buf)) return LevelVerdict::Shortcut;
  }
  for (std::uint32_t v : level_verts(c, L)) c.out[v] = kNone;  // marks from below would skip edges
  auto& items = buf.items;
  items.clear();
  auto add_edge = [&](std::uint32_t a, std::uint32_t b) {
    const std::uint32_t ids[2] = {a, b};
    items.push_back(item_of(Segment, ids, 2, c.p2));
    return c.p2[a] != c.p2[b];
  };
  // Marked ring edges go in once; others may come twice, which costs only
  // time (improper() skips equal keys).
  if (has_above && !each_level_edge(c, above, L, [&](std::uint32_t a, std::uint32_t b) {
        if (c.out[a] == kNone) c.out[a] = b;
        return add_edge(a, b);
      }))
    return LevelVerdict::Unproven;
  if (L > 0 && !each_level_edge(c, std::size_t{2} * L - 1, L,
                                [&](std::uint32_t a, std::uint32_t b) { return c.out[b] == a || add_edge(a, b); }))
    return LevelVerdict::Unproven;
  auto& flats = buf.flats;
  flats.clear();
  for (std::uint32_t t : bucket(c, std::size_t{2} * L)) {
    for (int e = 0; e < 3; ++e)
      if (!add_edge(tris[t][e], tris[t][(e + 1) % 3])) return LevelVerdict::Unproven;
    std::array<std::uint32_t, 3> s = tris[t];
    std::sort(s.begin(), s.end());
    flats.push_back(s);
  }
  std::sort(flats.begin(), flats.end());
  if (std::adjacent_find(flats.begin(), flats.end()) != flats.end()) return LevelVerdict::Unproven;
  for (std::uint32_t t : bucket(c, std::size_t{2} * L)) items.push_back(item_of(Flat, tris[t].data(), 3, c.p2));
  const bool all_points = !flats.empty();
  for (std::uint32_t i = c.vert_start[L]; i < c.vert_start[L + 1]; ++i) {
    const std::uint32_t v = c.verts[i];
    if (all_points || !c.in_edge[v]) items.push_back(item_of(Point, &v, 1, c.p2));
  }
  const std::size_t budget = 256 * items.size() + 1000000;
  return sweep(items, buf, budget, [&](const Item& a, const Item& b) { return improper(a, b, c.p2); })
             ? LevelVerdict::Swept
             : LevelVerdict::Unproven;
}

Moving empty_moving() {
  Moving m;
  for (int l = 0; l < 2; ++l)
    for (int k = 0; k < 2; ++k) m.lo[l][k] = INFINITY, m.hi[l][k] = -INFINITY;
  return m;
}
void add_point(Moving& m, int level, Vec2 p) {
  m.lo[level][0] = std::min(m.lo[level][0], p.x), m.hi[level][0] = std::max(m.hi[level][0], p.x);
  m.lo[level][1] = std::min(m.lo[level][1], p.y), m.hi[level][1] = std::max(m.hi[level][1], p.y);
}

// g(t) = (1-t) d0 + t d1 > 0, proven in floating point at the double t:
// d0 and d1 are differences of doubles (relative error eps each), the rest
// adds a few roundings of the same size.
bool gap_positive(double d0, double d1, double t) {
  const double a = (1 - t) * d0, b = t * d1, mag = std::fabs(a) + std::fabs(b);
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  return mag > 1e-280 && mag < 1e280 && a + b > 32 * kEps * mag;
}

// The moving boxes of a and b are apart at every t in [0, 1]. Each of the
// four gaps (b right of a in u, a right of b, the same in v) is linear in t;
// the boxes are apart at t when one is positive. So: one gap positive at
// both ends, or one positive on [0, t*] and another on [t*, 1] (a linear
// function positive at both ends of an interval is positive on it).
bool moving_apart(const Moving& a, const Moving& b) {
  double left_root = -1, right_root = 2;  // the best gap positive from 0, and to 1
  std::array<double, 2> left{}, right{};
  for (int k = 0; k < 2; ++k)
    for (const auto& [x, y] : {std::pair{&a, &b}, std::pair{&b, &a}}) {
      const double d0 = y->lo[0][k] - x->hi[0][k], d1 = y->lo[1][k] - x->hi[1][k];
      if (d0 > 0 && d1 > 0) return true;  // signs of differences of doubles are exact
      if ((d0 > 0) == (d1 > 0)) continue;
      const double root = d0 / (d0 - d1);  // where it changes sign, roughly
      if (d0 > 0 && root > left_root) left_root = root, left = {d0, d1};
      if (d1 > 0 && root < right_root) right_root = root, right = {d0, d1};
    }
  if (left_root < 0 || right_root > 1 || !(right_root < left_root)) return false;
  const double t = (left_root + right_root) / 2;
  return gap_positive(left[0], left[1], t) && gap_positive(right[0], right[1], t);
}

// The slab triangle's moving box; `L` its lower level.
Moving moving_of(const Context& c, const Triangle& tri, std::uint32_t L) {
  Moving m = empty_moving();
  for (std::uint32_t v : tri) add_point(m, c.layers.level[v] == L ? 0 : 1, c.p2[v]);
  return m;
}

// Slab triangles (local indices into `slab`) as sweep items, with their
// prepared planes for the exact test; false when one is degenerate.
bool prepare_items(const Context& c, std::span<const std::uint32_t> slab, std::span<const std::uint32_t> members,
                   Buffers& buf) {
  const auto& pos = c.mesh.positions;
  const auto& tris = c.mesh.triangles;
  auto& items = buf.items;
  auto& prepared = buf.prepared;
  items.clear(), prepared.clear();
  for (std::uint32_t t : members) {
    const Triangle& tri = tris[slab[t]];
    const detail::TrianglePoints p{pos[tri[0]], pos[tri[1]], pos[tri[2]]};
    if (detail::is_collinear(p)) return false;
    Item it = item_of(Flat, tri.data(), 3, c.p2);
    it.i[0] = t;                                              // local triangle index
    it.i[1] = static_cast<std::uint32_t>(prepared.size());    // its prepared plane
    items.push_back(it);
    prepared.push_back(detail::prepare(p, tri));
  }
  return true;
}

// Step 3's exact test of one band that the star certificate refused (a
// composite ring): no two of its triangles meet improperly, by the
// checker's own test over the pairs whose (u, v) boxes meet.
bool band_proven_exactly(const Context& c, std::span<const std::uint32_t> slab, std::span<const std::uint32_t> members,
                         Buffers& buf) {
  if (!prepare_items(c, slab, members, buf)) return false;
  const std::size_t budget = 32 * members.size() + 1000;
  const auto& prepared = buf.prepared;
  return sweep(buf.items, buf, budget, [&](const Item& a, const Item& b) {
    return detail::triangles_intersect_improperly(prepared[a.i[1]], prepared[b.i[1]]);
  });
}

// Exact pairwise test between bands whose moving boxes are not apart: the
// pairs of their triangles whose moving boxes are not apart either.
bool bands_apart_exactly(const Context& c, std::uint32_t L, std::span<const std::uint32_t> slab,
                         const std::vector<std::uint32_t>& band_of, std::vector<std::array<std::uint32_t, 2>>& pairs,
                         Buffers& buf) {
  std::sort(pairs.begin(), pairs.end());
  std::vector<std::uint8_t> involved(band_of.empty() ? 0 : *std::max_element(band_of.begin(), band_of.end()) + 1);
  for (auto [a, b] : pairs) involved[a] = involved[b] = 1;
  auto& members = buf.members;
  members.clear();
  for (std::uint32_t t = 0; t < slab.size(); ++t)
    if (involved[band_of[t]]) members.push_back(t);
  if (!prepare_items(c, slab, members, buf)) return false;
  const auto& tris = c.mesh.triangles;
  const auto& prepared = buf.prepared;
  const std::size_t budget = 16 * buf.items.size() + 100000;
  return sweep(buf.items, buf, budget, [&](const Item& a, const Item& b) {
    const std::uint32_t ba = band_of[a.i[0]], bb = band_of[b.i[0]];
    if (ba == bb || !std::binary_search(pairs.begin(), pairs.end(), std::array{std::min(ba, bb), std::max(ba, bb)}))
      return false;
    if (moving_apart(moving_of(c, tris[slab[a.i[0]]], L), moving_of(c, tris[slab[b.i[0]]], L))) return false;
    return detail::triangles_intersect_improperly(prepared[a.i[1]], prepared[b.i[1]]);
  });
}

// The band through triangle t0 (the cycle of `next`) rebuilt with local ids
// and certified: band_certified_uncrossed.
bool certify_band(const Context& c, const std::vector<Form>& form, const std::vector<std::uint32_t>& next,
                  std::uint32_t t0, Buffers& buf) {
  const auto& pos = c.mesh.positions;
  auto& Pid = buf.Pid;
  auto& Qid = buf.Qid;
  // Closed: the walk ends on the span it started at.
  if (Pid.back() != Pid.front() || Qid.back() != Qid.front()) return false;
  Pid.pop_back(), Qid.pop_back();
  const std::uint32_t m = static_cast<std::uint32_t>(Pid.size()), n = static_cast<std::uint32_t>(Qid.size());
  if (m < 3 || n < 3) return false;
  auto& local = buf.local;
  local.clear();
  std::uint32_t i = 0, j = 0, t = t0;
  do {
    const Form& f = form[t];
    if (f.lower) {
      local.push_back({i, (i + 1) % m, m + j});
      i = (i + 1) % m;
    } else {
      local.push_back({i, m + (j + 1) % n, m + j});
      j = (j + 1) % n;
    }
    t = next[t];
  } while (t != t0);
  auto& P = buf.P;
  auto& Q = buf.Q;
  P.clear(), Q.clear();
  for (std::uint32_t v : Pid) P.push_back(pos[v]);
  for (std::uint32_t v : Qid) Q.push_back(pos[v]);
  return band_certified_uncrossed(P, Q, local);
}

// Step 3 of the header for slab L; the triangles of bands left open are
// appended to `open` (mesh indices).

// Step 3, phase 1: each slab triangle in its form, and next[t] the one
// starting on the span where t ends; false when that is not unique.
bool link_spans(const Context& c, std::uint32_t L, std::span<const std::uint32_t> slab, Buffers& buf) {
  const std::size_t nt = slab.size();
  const auto& lev = c.layers.level;
  const auto& tris = c.mesh.triangles;
  for (std::uint32_t v : level_verts(c, L)) c.start_a[v] = kNone;
  for (std::uint32_t v : level_verts(c, L + 1)) c.start_b[v] = kNone;
  auto& form = buf.form;
  form.resize(nt);
  // Starts per vertex as chains: a vertex of a composite ring (twice in its
  // walk) starts a triangle at each visit.
  auto& chain = buf.chain;
  chain.resize(nt);
  for (std::uint32_t t = 0; t < nt; ++t) {
    const Triangle& tri = tris[slab[t]];
    int lower = 0;
    for (int e = 0; e < 3; ++e) lower += lev[tri[e]] == L;
    Form f{};
    f.lower = lower == 2;
    // Rotate: the upper vertex last (two lower), or the lower vertex first.
    int r = 0;
    for (int e = 0; e < 3; ++e)
      if (f.lower ? lev[tri[e]] != L : lev[tri[e]] == L) r = f.lower ? (e + 1) % 3 : e;
    f.a = tri[r], f.b = tri[(r + 1) % 3], f.q = tri[(r + 2) % 3];
    form[t] = f;
    // Start span (a, q): indexed by a for the first form, by q for the second.
    std::uint32_t& start = f.lower ? c.start_a[f.a] : c.start_b[f.q];
    chain[t] = start;
    start = t;
  }
  auto& next = buf.next;
  next.assign(nt, kNone);
  for (std::uint32_t t = 0; t < nt; ++t) {
    const Form& f = form[t];
    const std::uint32_t x = f.lower ? f.b : f.a, y = f.lower ? f.q : f.b;  // end span
    // A chain is as long as the ring's visits to its vertex: past a few, junk.
    std::uint32_t found = kNone, steps = 0;
    for (std::uint32_t s = c.start_a[x]; s != kNone; s = chain[s]) {
      if (++steps > 16) return false;
      if (form[s].q == y) {
        if (found != kNone) return false;  // a span in 3 or more triangles
        found = s;
      }
    }
    for (std::uint32_t s = c.start_b[y]; s != kNone; s = chain[s]) {
      if (++steps > 32) return false;
      if (form[s].a == x) {
        if (found != kNone) return false;
        found = s;
      }
    }
    if (found == kNone) return false;
    next[t] = found;
  }
  return true;
}

// Step 3, phase 2: the cycles of next[] as bands (band_of, their triangles
// in walk order in members from band_start), each with its moving box and
// whether it is proven uncrossed (the star certificate, else the exact
// test); false when next[] is not a permutation.
bool walk_bands(const Context& c, std::span<const std::uint32_t> slab, Buffers& buf) {
  const std::size_t nt = slab.size();
  const auto& form = buf.form;
  const auto& next = buf.next;
  auto& visited = buf.visited;
  visited.assign(nt, 0);
  auto& band_of = buf.band_of;
  band_of.assign(nt, kNone);
  auto& walk = buf.walk;
  walk.clear();
  auto& band_start = buf.band_start;
  band_start.assign(1, 0);
  auto& boxes = buf.moving;
  boxes.clear();
  auto& certified = buf.certified;
  certified.clear();
  for (std::uint32_t t0 = 0; t0 < nt; ++t0) {
    if (visited[t0]) continue;
    const std::uint32_t band = static_cast<std::uint32_t>(boxes.size());
    // Rings in walk order.
    std::uint32_t t = t0;
    auto& Pid = buf.Pid;
    auto& Qid = buf.Qid;
    Pid.clear(), Qid.clear();
    Pid.push_back(form[t0].a);
    Qid.push_back(form[t0].q);
    do {
      if (visited[t]) return false;  // "next" is not a permutation
      visited[t] = 1;
      band_of[t] = band;
      walk.push_back(t);
      const Form& f = form[t];
      if (f.lower) Pid.push_back(f.b);
      else Qid.push_back(f.b);
      t = next[t];
    } while (t != t0);
    band_start.push_back(static_cast<std::uint32_t>(walk.size()));
    Moving box = empty_moving();
    for (std::uint32_t v : Pid) add_point(box, 0, c.p2[v]);
    for (std::uint32_t v : Qid) add_point(box, 1, c.p2[v]);
    boxes.push_back(box);
    const std::span<const std::uint32_t> members{walk.data() + band_start[band], walk.data() + band_start[band + 1]};
    bool proven = certify_band(c, form, next, t0, buf);
    if (!proven && band_proven_exactly(c, slab, members, buf)) proven = true, ++buf.bands_tested;
    certified.push_back(proven);
  }
  return true;
}

// Step 3, phase 3: bands whose moving boxes are not apart are both open
// when one is, else tested exactly; which bands stay open, in is_open.
bool settle_band_pairs(const Context& c, std::uint32_t L, std::span<const std::uint32_t> slab, Buffers& buf) {
  const auto& boxes = buf.moving;
  const auto& certified = buf.certified;
  auto& sorted = buf.sorted_boxes;
  sorted.clear();
  for (std::uint32_t b = 0; b < boxes.size(); ++b) {
    const Moving& m = boxes[b];  // the static box: both levels' boxes
    sorted.push_back({std::min(m.lo[0][0], m.lo[1][0]), std::max(m.hi[0][0], m.hi[1][0]),
                      std::min(m.lo[0][1], m.lo[1][1]), std::max(m.hi[0][1], m.hi[1][1]), b});
  }
  std::sort(sorted.begin(), sorted.end(), [](const BandBox& a, const BandBox& b) { return a.lu < b.lu; });
  auto& pairs = buf.pairs;
  pairs.clear();
  auto& is_open = buf.is_open;
  is_open.assign(boxes.size(), 0);
  for (std::size_t b = 0; b < boxes.size(); ++b) is_open[b] = !certified[b];
  for (std::size_t a = 0; a < sorted.size(); ++a)
    for (std::size_t b = a + 1; b < sorted.size() && sorted[b].lu <= sorted[a].hu; ++b) {
      if (sorted[b].lv > sorted[a].hv || sorted[a].lv > sorted[b].hv) continue;
      const std::uint32_t x = std::min(sorted[a].band, sorted[b].band), y = std::max(sorted[a].band, sorted[b].band);
      if (moving_apart(boxes[x], boxes[y])) continue;
      if (!certified[x] || !certified[y]) {
        is_open[x] = is_open[y] = 1;
        continue;
      }
      if (pairs.size() > 64 + 4 * boxes.size()) return false;
      pairs.push_back({x, y});
    }
  if (!pairs.empty() && !bands_apart_exactly(c, L, slab, buf.band_of, pairs, buf))
    for (auto [x, y] : pairs) is_open[x] = is_open[y] = 1;
  return true;
}

// Step 3 of the header for slab L; the triangles of bands left open are
// appended to `open` (mesh indices).
Verdict check_slab(const Context& c, std::uint32_t L, Buffers& buf, std::vector<std::uint32_t>& open) {
  const auto slab = bucket(c, std::size_t{2} * L + 1);
  if (slab.empty()) return Verdict::Proven;
  if (!link_spans(c, L, slab, buf) || !walk_bands(c, slab, buf) || !settle_band_pairs(c, L, slab, buf))
    return Verdict::Open;
  const auto& is_open = buf.is_open;
  if (std::find(is_open.begin(), is_open.end(), 1) == is_open.end()) return Verdict::Proven;
  for (std::uint32_t t = 0; t < slab.size(); ++t)
    if (is_open[buf.band_of[t]]) open.push_back(slab[t]);
  return Verdict::Partial;
}

}  // namespace

// Runs f(chunk, begin, end) over kChunks slices of [0, n): a fixed split, so
// per-chunk results combine the same way for any thread count.
constexpr std::size_t kChunks = 16;
template <typename F>
void chunked(std::size_t n, unsigned threads, F&& f) {
  parallel_for(kChunks, threads_for(n, 16384, threads),
               [&](std::size_t ch) { f(ch, n * ch / kChunks, n * (ch + 1) / kChunks); });
}

namespace {

LayeredProof partly_layered_proof(const MeshView& mesh, const std::vector<std::uint8_t>& used, unsigned threads);

// The proof of the header on `mesh`; when no axis layers every triangle and
// `partly` holds, the one on the layered part (partly_layered_proof).
LayeredProof prove(const MeshView& mesh, unsigned threads, bool partly) {
  const auto& pos = mesh.positions;
  const auto& tris = mesh.triangles;
  const std::size_t nv = pos.size(), nt = tris.size();
  if (nt == 0 || nv >= kNone || nt >= kNone / 2) return {};
  std::vector<std::uint8_t> used(nv, 0);
  std::atomic<bool> bad{false};
  chunked(nt, threads, [&](std::size_t, std::size_t b, std::size_t e) {
    for (std::size_t t = b; t < e; ++t) {
      const Triangle& tri = tris[t];
      if (tri[0] >= nv || tri[1] >= nv || tri[2] >= nv || tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
        bad.store(true, std::memory_order_relaxed);
        return;
      }
      for (std::uint32_t v : tri) std::atomic_ref<std::uint8_t>(used[v]).store(1, std::memory_order_relaxed);
    }
  });
  if (bad.load()) return {};
  std::size_t used_count = 0;
  for (std::size_t v = 0; v < nv; ++v)
    if (used[v]) {
      ++used_count;
      const Vec3& p = pos[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return {};
    }
  // Levels on the first axis where every triangle is flat or spans two
  // adjacent levels; with it the triangles' buckets (2L: flat at L, 2L+1:
  // slab L), counted per chunk, and which vertices have an in-plane edge.
  Layers layers;
  std::vector<std::uint32_t> key(nt);
  std::vector<std::uint8_t> in_edge(nv);
  std::vector<std::uint32_t> hist;
  std::size_t nb = 0;
  bool found = false;
  for (int k : {2, 0, 1}) {
    if (!layer(mesh, used, used_count, k, layers) || layers.levels == 0) continue;
    const auto& lev = layers.level;
    nb = std::size_t{2} * layers.levels;
    hist.assign(kChunks * nb, 0);
    std::fill(in_edge.begin(), in_edge.end(), 0);
    bad.store(false);
    chunked(nt, threads, [&](std::size_t ch, std::size_t b, std::size_t e) {
      std::uint32_t* h = hist.data() + ch * nb;
      for (std::size_t t = b; t < e; ++t) {
        const Triangle& tri = tris[t];
        const std::uint32_t l0 = lev[tri[0]], l1 = lev[tri[1]], l2 = lev[tri[2]];
        const std::uint32_t lo = std::min({l0, l1, l2}), hi = std::max({l0, l1, l2});
        if (hi - lo > 1) {
          bad.store(true, std::memory_order_relaxed);
          return;
        }
        key[t] = 2 * lo + (hi != lo);
        ++h[key[t]];
        for (int j = 0; j < 3; ++j) {
          const std::uint32_t a = tri[j], c = tri[(j + 1) % 3];
          if (lev[a] == lev[c]) {
            std::atomic_ref<std::uint8_t>(in_edge[a]).store(1, std::memory_order_relaxed);
            std::atomic_ref<std::uint8_t>(in_edge[c]).store(1, std::memory_order_relaxed);
          }
        }
      }
    });
    if (!bad.load()) {
      found = true;
      break;
    }
  }
  if (!found) return partly ? partly_layered_proof(mesh, used, threads) : LayeredProof{};
  const std::uint32_t nl = layers.levels;
  const auto& lev = layers.level;
  // The per-vertex arrays start_a and start_b (and out, on start_b's
  // memory) are made after the sort below has freed the keys and the vertex
  // flags: never all at once (the keys are 4 bytes a triangle, a twentieth
  // of the vessel tree's peak).
  std::unique_ptr<std::uint32_t[]> start_a, start_b;
  Context c{mesh, layers, {}, {}, {}, {}, {}, {}, nullptr, nullptr, nullptr, {}};
  c.in_edge = std::move(in_edge);
  c.p2 = {pos.data(), layers.axis};
  // Counting sort of the triangles into buckets, chunk by chunk (so mesh
  // order within a bucket).
  c.tri_start.assign(nb + 1, 0);
  {
    std::uint32_t run = 0;
    for (std::size_t b = 0; b < nb; ++b) {
      c.tri_start[b] = run;
      for (std::size_t ch = 0; ch < kChunks; ++ch) {
        const std::uint32_t n = hist[ch * nb + b];
        hist[ch * nb + b] = run;
        run += n;
      }
    }
    c.tri_start[nb] = run;
  }
  c.tris.resize(nt);
  chunked(nt, threads, [&](std::size_t ch, std::size_t b, std::size_t e) {
    std::uint32_t* h = hist.data() + ch * nb;
    for (std::size_t t = b; t < e; ++t) c.tris[h[key[t]]++] = static_cast<std::uint32_t>(t);
  });
  c.vert_start.assign(nl + 1, 0);
  for (std::size_t v = 0; v < nv; ++v)
    if (used[v]) ++c.vert_start[lev[v] + 1];
  for (std::uint32_t l = 0; l < nl; ++l) c.vert_start[l + 1] += c.vert_start[l];
  c.verts.resize(used_count);
  {
    std::vector<std::uint32_t> fill(c.vert_start.begin(), c.vert_start.end() - 1);
    for (std::size_t v = 0; v < nv; ++v)
      if (used[v]) c.verts[fill[lev[v]]++] = static_cast<std::uint32_t>(v);
  }
  std::vector<std::uint32_t>().swap(key);
  std::vector<std::uint8_t>().swap(used);
  start_a.reset(new std::uint32_t[nv]), start_b.reset(new std::uint32_t[nv]);
  c.out = start_b.get(), c.start_a = start_a.get(), c.start_b = start_b.get();
  // Slabs first (0..nl-2), then levels (0..nl-1), whose shortcut needs the
  // slabs' verdicts; in chunks sharing buffers.
  c.slab_verdict.assign(nl - 1, Verdict::Proven);
  std::vector<std::vector<std::uint32_t>> slab_open(nl - 1);
  std::vector<LevelVerdict> level(nl, LevelVerdict::Unproven);
  const unsigned workers = threads_for(nt, 16384, threads);
  auto run = [&](std::size_t tasks, auto&& task) {
    const std::size_t chunk = std::max<std::size_t>(1, tasks / 64);
    parallel_for((tasks + chunk - 1) / chunk, workers, [&](std::size_t ch) {
      Buffers buf;
      for (std::size_t k = ch * chunk; k < std::min(tasks, (ch + 1) * chunk); ++k) task(static_cast<std::uint32_t>(k), buf);
    });
  };
  std::vector<std::size_t> slab_tested(nl - 1, 0);
  run(nl - 1, [&](std::uint32_t L, Buffers& buf) {
    const std::size_t before = buf.bands_tested;
    c.slab_verdict[L] = check_slab(c, L, buf, slab_open[L]);
    slab_tested[L] = buf.bands_tested - before;
  });
  run(nl, [&](std::uint32_t L, Buffers& buf) { level[L] = check_level(c, L, buf); });
  // Open: slabs beside a level not proven, and that level's flat triangles;
  // the open bands of the other slabs.
  LayeredProof proof;
  proof.everything_open = false;
  auto level_ok = [&](std::uint32_t L) { return level[L] != LevelVerdict::Unproven; };
  for (LevelVerdict v : level) proof.levels_swept += v == LevelVerdict::Swept;
  for (std::size_t n : slab_tested) proof.bands_tested += n;
  for (std::uint32_t L = 0; L < nl; ++L) {
    const bool slab = L + 1 < nl;
    if (slab && (!level_ok(L) || !level_ok(L + 1) || c.slab_verdict[L] == Verdict::Open)) {
      const auto b = bucket(c, std::size_t{2} * L + 1);
      proof.open.insert(proof.open.end(), b.begin(), b.end());
    } else if (slab) {
      proof.open.insert(proof.open.end(), slab_open[L].begin(), slab_open[L].end());
    }
    if (!level_ok(L)) {
      const auto b = bucket(c, std::size_t{2} * L);
      proof.open.insert(proof.open.end(), b.begin(), b.end());
    }
  }
  std::sort(proof.open.begin(), proof.open.end());
  return proof;
}

// Levels for a mesh that is layered only in part: the values of axis k held
// by at least three vertices (a ring or a flat triangle needs three); into
// `level`, each vertex's level or kNone. A fitted saddle's points, off the
// sections, mostly hold values of their own.
void shared_levels(const MeshView& mesh, const std::vector<std::uint8_t>& used, int k,
                   std::vector<std::uint32_t>& level) {
  std::unordered_map<std::uint64_t, std::uint32_t> count;
  for (std::size_t v = 0; v < used.size(); ++v)
    if (used[v]) ++count[bits_of(coord(mesh.positions[v], k))];
  std::vector<double> values;
  for (const auto& [bits, n] : count)
    if (n >= 3) {
      double d;
      std::memcpy(&d, &bits, sizeof d);
      values.push_back(d);
    }
  std::sort(values.begin(), values.end());
  level.assign(used.size(), kNone);
  for (std::size_t v = 0; v < used.size(); ++v) {
    if (!used[v]) continue;
    const double c = coord(mesh.positions[v], k) + 0.0;
    const auto it = std::lower_bound(values.begin(), values.end(), c);
    if (it != values.end() && *it == c) level[v] = static_cast<std::uint32_t>(it - values.begin());
  }
}

Box3 box_of(const MeshView& mesh, const Triangle& t) {
  Box3 b;
  for (std::uint32_t v : t) b.add(mesh.positions[v]);
  return b;
}

// The triangles of a mesh layered only in part, on the first axis where at
// least half of them are layered against its shared levels.
struct Partition {
  int axis = -1;
  std::vector<std::uint32_t> layered;  // flat on a level or between two adjacent ones
  std::vector<std::uint32_t> free;     // at a point off every level, or across non-adjacent levels
};

Partition partition_by_shared_levels(const MeshView& mesh, const std::vector<std::uint8_t>& used) {
  const auto& tris = mesh.triangles;
  Partition p;
  std::vector<std::uint32_t> level;
  for (int k : {2, 0, 1}) {
    shared_levels(mesh, used, k, level);
    p.layered.clear(), p.free.clear();
    for (std::uint32_t t = 0; t < tris.size(); ++t) {
      const std::uint32_t l0 = level[tris[t][0]], l1 = level[tris[t][1]], l2 = level[tris[t][2]];
      const std::uint32_t lo = std::min({l0, l1, l2}), hi = std::max({l0, l1, l2});
      if (hi == kNone || hi - lo > 1) {
        p.free.push_back(t);
        continue;
      }
      p.layered.push_back(t);
    }
    if (2 * p.layered.size() >= tris.size()) {
      p.axis = k;
      return p;
    }
  }
  return {};
}

// Per layered triangle (in p.layered's order), whether its box meets a free
// triangle's: the free triangles' boxes in a grid of levels, asked by each
// layered triangle whose range along the axis meets a free one's (only
// those near the free bands, where a fit frees some).
std::vector<std::uint8_t> near_free(const MeshView& mesh, const Partition& p, unsigned threads) {
  const auto& tris = mesh.triangles;
  std::vector<Box3> free_boxes;
  free_boxes.reserve(p.free.size());
  std::vector<std::pair<double, double>> ranges;  // along the axis, merged
  for (std::uint32_t f : p.free) {
    free_boxes.push_back(box_of(mesh, tris[f]));
    ranges.push_back({coord(free_boxes.back().lo, p.axis), coord(free_boxes.back().hi, p.axis)});
  }
  std::sort(ranges.begin(), ranges.end());
  std::vector<std::pair<double, double>> merged;
  for (const auto& r : ranges)
    if (!merged.empty() && r.first <= merged.back().second)
      merged.back().second = std::max(merged.back().second, r.second);
    else
      merged.push_back(r);
  const BoxGrid grid(free_boxes);
  std::vector<std::uint8_t> near(p.layered.size(), 0);
  chunked(p.layered.size(), threads, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const Box3 b = box_of(mesh, tris[p.layered[i]]);
      const double lo = coord(b.lo, p.axis), hi = coord(b.hi, p.axis);
      // The first merged range ending at or after lo: does it start by hi?
      const auto r = std::lower_bound(merged.begin(), merged.end(), lo,
                                      [](const std::pair<double, double>& x, double v) { return x.second < v; });
      if (r == merged.end() || r->first > hi) continue;
      grid.candidates(b, [&](std::uint32_t f) {
        if (!free_boxes[f].overlaps(b)) return true;
        near[i] = 1;
        return false;
      });
    }
  });
  return near;
}

// A mesh layered except for some triangles (--fit's saddles between
// branches, which leave the section planes): the proof on the layered
// triangles alone, with the others open and every layered triangle whose box
// meets one of theirs. Sound for the same reason as the whole proof: that
// every improper pair of the layered triangles has both in the inner proof's
// open set depends on those two triangles only, and a pair with a free
// triangle meets only where their boxes do. Nothing proven (everything open)
// when fewer than half the triangles are layered on every axis.
LayeredProof partly_layered_proof(const MeshView& mesh, const std::vector<std::uint8_t>& used, unsigned threads) {
  const Partition p = partition_by_shared_levels(mesh, used);
  if (p.axis < 0 || p.free.empty()) return {};
  std::vector<Triangle> layered;
  layered.reserve(p.layered.size());
  for (std::uint32_t t : p.layered) layered.push_back(mesh.triangles[t]);
  const LayeredProof inner = prove({mesh.positions, layered}, threads, false);
  if (inner.everything_open) return {};
  std::vector<std::uint8_t> near = near_free(mesh, p, threads);
  LayeredProof proof;
  proof.everything_open = false;
  proof.levels_swept = inner.levels_swept;
  proof.bands_tested = inner.bands_tested;
  proof.open = p.free;
  for (std::uint32_t i : inner.open) near[i] = 1;
  for (std::uint32_t i = 0; i < p.layered.size(); ++i)
    if (near[i]) proof.open.push_back(p.layered[i]);
  std::sort(proof.open.begin(), proof.open.end());
  return proof;
}

}  // namespace

LayeredProof layered_proof(const Mesh& mesh, unsigned threads) {
  return prove({mesh.positions, mesh.triangles}, threads, true);
}

bool proven_free_of_self_intersections(const Mesh& mesh, unsigned threads) {
  const LayeredProof proof = layered_proof(mesh, threads);
  return !proof.everything_open && proof.open.empty();
}

}  // namespace sdl
