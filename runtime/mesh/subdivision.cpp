#include "runtime/mesh/subdivision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "runtime/parallel.hpp"

namespace sdl {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr std::size_t kChunk = 1 << 15;

// Runs f(i) for i in [0, n) in chunks on `threads` threads.
template <typename F>
void for_range(std::size_t n, unsigned threads, F&& f) {
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  parallel_for(chunks, threads_for(n, kChunk, threads), [&](std::size_t c) {
    const std::size_t end = std::min(n, (c + 1) * kChunk);
    for (std::size_t i = c * kChunk; i < end; ++i) f(i);
  });
}

// What a level reads: a mesh with per-triangle patches and free flags.
struct SurfaceView {
  const Mesh& mesh;
  const std::vector<std::uint32_t>& patch;
  const std::vector<std::uint8_t>& free;
};

// Half-edge h = 3t + i runs from corner i of triangle t to corner i + 1.
// Outgoing half-edges per vertex (CSR), twins, edge ids, creases.
struct Topology {
  const std::vector<Triangle>& tris;
  std::vector<std::uint32_t> out_first, out_he;
  std::vector<std::uint32_t> twin, edge_of, edge_he;
  std::vector<std::uint8_t> crease;        // per half-edge
  std::vector<std::uint8_t> crease_count;  // per vertex, saturating at 3
  std::vector<std::uint32_t> crease_nb;    // per vertex: its first two crease neighbours

  explicit Topology(const std::vector<Triangle>& t) : tris(t) {}
  std::uint32_t from(std::uint32_t h) const { return tris[h / 3][h % 3]; }
  std::uint32_t to(std::uint32_t h) const { return tris[h / 3][(h % 3 + 1) % 3]; }
  static std::uint32_t next(std::uint32_t h) { return h - h % 3 + (h % 3 + 1) % 3; }
  static std::uint32_t prev(std::uint32_t h) { return h - h % 3 + (h % 3 + 2) % 3; }
  std::uint32_t opposite(std::uint32_t h) const { return to(next(h)); }
  std::uint32_t degree(std::uint32_t v) const { return out_first[v + 1] - out_first[v]; }
  // 0: interior vertex of valence 6; 1: interior, other valence; 2: on a crease.
  int kind(std::uint32_t v) const { return crease_count[v] ? 2 : degree(v) == 6 ? 0 : 1; }
};

void build_outgoing(Topology& t, std::size_t nv) {
  t.out_first.assign(nv + 1, 0);
  for (const Triangle& tri : t.tris)
    for (auto v : tri) ++t.out_first[v + 1];
  for (std::size_t v = 0; v < nv; ++v) t.out_first[v + 1] += t.out_first[v];
  t.out_he.resize(3 * t.tris.size());
  std::vector<std::uint32_t> fill(t.out_first.begin(), t.out_first.end() - 1);
  for (std::uint32_t h = 0; h < 3 * t.tris.size(); ++h) t.out_he[fill[t.from(h)]++] = h;
}

void build_edges(Topology& t, const std::vector<std::uint32_t>& patch, std::size_t nv, unsigned threads) {
  const std::size_t nh = 3 * t.tris.size();
  t.twin.assign(nh, kNone);
  for_range(nh, threads, [&](std::size_t i) {
    const auto h = static_cast<std::uint32_t>(i);
    const std::uint32_t a = t.from(h), b = t.to(h);
    for (std::uint32_t k = t.out_first[b]; k < t.out_first[b + 1]; ++k)
      if (t.to(t.out_he[k]) == a) {
        t.twin[h] = t.out_he[k];
        break;
      }
  });
  t.edge_of.assign(nh, kNone);
  t.edge_he.clear();
  for (std::uint32_t h = 0; h < nh; ++h)
    if (t.twin[h] == kNone || h < t.twin[h]) {
      t.edge_of[h] = static_cast<std::uint32_t>(t.edge_he.size());
      t.edge_he.push_back(h);
    }
  t.crease.assign(nh, 0);
  for_range(nh, threads, [&](std::size_t h) {
    const std::uint32_t w = t.twin[h];
    if (w != kNone && t.edge_of[h] == kNone) t.edge_of[h] = t.edge_of[w];
    t.crease[h] = w == kNone || patch[h / 3] != patch[w / 3];
  });
  t.crease_count.assign(nv, 0);
  t.crease_nb.assign(2 * nv, kNone);
  auto add = [&](std::uint32_t v, std::uint32_t nb) {
    if (t.crease_count[v] < 2) t.crease_nb[2 * v + t.crease_count[v]] = nb;
    if (t.crease_count[v] < 3) ++t.crease_count[v];
  };
  for (std::uint32_t h : t.edge_he)
    if (t.crease[h]) add(t.from(h), t.to(h)), add(t.to(h), t.from(h));
}

// The crease neighbour of v other than `not_this`, or the reflection of
// `not_this` through v at a crease corner or end.
Vec3 crease_beyond(const Topology& t, const std::vector<Vec3>& p, std::uint32_t v, std::uint32_t not_this) {
  if (t.crease_count[v] == 2) {
    const std::uint32_t o = t.crease_nb[2 * v] == not_this ? t.crease_nb[2 * v + 1] : t.crease_nb[2 * v];
    if (o != not_this) return p[o];
  }
  return 2.0 * p[v] - p[not_this];
}

// The vertex across half-edge `side` of the stencil's triangle, or the
// reflection of that triangle's third vertex `own` when `side` is a crease.
Vec3 wing(const Topology& t, const std::vector<Vec3>& p, std::uint32_t side, std::uint32_t own) {
  if (t.crease[side]) return p[t.from(side)] + p[t.to(side)] - p[own];
  return p[t.opposite(t.twin[side])];
}

Vec3 eight_point(const Topology& t, const std::vector<Vec3>& p, std::uint32_t h) {
  const std::uint32_t w = t.twin[h], a = t.from(h), b = t.to(h), c = t.opposite(h), d = t.opposite(w);
  const Vec3 wings = wing(t, p, Topology::next(h), a) + wing(t, p, Topology::prev(h), b) +
                     wing(t, p, Topology::next(w), b) + wing(t, p, Topology::prev(w), a);
  return 0.5 * (p[a] + p[b]) + 0.125 * (p[c] + p[d]) - 0.0625 * wings;
}

// Zorin, Schröder & Sweldens' weight s_j of ring vertex j at valence k.
double ring_weight(std::uint32_t k, std::uint32_t j) {
  if (k == 3) return j == 0 ? 5.0 / 12 : -1.0 / 12;
  if (k == 4) return j == 0 ? 3.0 / 8 : j == 2 ? -1.0 / 8 : 0;
  const double a = 2 * std::numbers::pi * j / k;
  return (0.25 + std::cos(a) + 0.5 * std::cos(2 * a)) / k;
}

// The weights for the valences a tiling makes, computed once: most vertices
// of a tiled band are extraordinary, and two cosines per ring vertex were a
// tenth of a level's time.
constexpr std::uint32_t kTabulatedValence = 32;
struct RingWeights {
  double w[kTabulatedValence + 1][kTabulatedValence];
  RingWeights() {
    for (std::uint32_t k = 3; k <= kTabulatedValence; ++k)
      for (std::uint32_t j = 0; j < k; ++j) w[k][j] = ring_weight(k, j);
  }
};

// Zorin, Schröder & Sweldens' rule at an interior vertex v of valence k != 6,
// its ring taken from the end of h (v -> v0) around v.
Vec3 ring_mask(const Topology& t, const std::vector<Vec3>& p, std::uint32_t v, std::uint32_t h) {
  static const RingWeights table;
  const std::uint32_t k = t.degree(v);
  const double* w = k <= kTabulatedValence ? table.w[k] : nullptr;
  Vec3 sum = 0.75 * p[v];
  for (std::uint32_t j = 0; j < k; ++j, h = t.twin[Topology::prev(h)])
    sum += (w ? w[j] : ring_weight(k, j)) * p[t.to(h)];
  return sum;
}

Vec3 butterfly_point(const Topology& t, const std::vector<Vec3>& p, const std::vector<std::uint32_t>& patch,
                     std::uint32_t h) {
  const std::uint32_t a = t.from(h), b = t.to(h);
  const Vec3 mid = 0.5 * (p[a] + p[b]);
  // A flat patch, rim included, is subdivided linearly: a 4-point rim
  // bending inward, or stencils across its long thin triangles, would cross
  // its other points.
  if (patch[h / 3] != 0 || (t.twin[h] != kNone && patch[t.twin[h] / 3] != 0)) return mid;
  if (t.crease[h])
    return 0.5625 * (p[a] + p[b]) - 0.0625 * (crease_beyond(t, p, a, b) + crease_beyond(t, p, b, a));
  const int ka = t.degree(a) >= 3 ? t.kind(a) : 2, kb = t.degree(b) >= 3 ? t.kind(b) : 2;
  if (ka == 1 && kb == 1) return 0.5 * (ring_mask(t, p, a, h) + ring_mask(t, p, b, t.twin[h]));
  if (ka == 1) return ring_mask(t, p, a, h);
  if (kb == 1) return ring_mask(t, p, b, t.twin[h]);
  return eight_point(t, p, h);
}

Vec3 loop_edge_point(const Topology& t, const std::vector<Vec3>& p, std::uint32_t h) {
  const std::uint32_t a = t.from(h), b = t.to(h);
  if (t.crease[h]) return 0.5 * (p[a] + p[b]);
  return 0.375 * (p[a] + p[b]) + 0.125 * (p[t.opposite(h)] + p[t.opposite(t.twin[h])]);
}

Vec3 loop_vertex_point(const Topology& t, const std::vector<Vec3>& p, std::uint32_t v) {
  if (t.crease_count[v] == 2) return 0.75 * p[v] + 0.125 * (p[t.crease_nb[2 * v]] + p[t.crease_nb[2 * v + 1]]);
  const std::uint32_t k = t.degree(v);
  if (t.crease_count[v] || k < 3) return p[v];  // a corner, or no fan
  const double c = 0.375 + 0.25 * std::cos(2 * std::numbers::pi / k);
  const double beta = (0.625 - c * c) / k;
  Vec3 sum;
  for (std::uint32_t i = t.out_first[v]; i < t.out_first[v + 1]; ++i) sum += p[t.to(t.out_he[i])];
  return (1 - k * beta) * p[v] + beta * sum;
}

// keep_layers: the point of the layer through l (normal `up`) on the line
// from l along the surface's horizontal normal, where the tangent plane at f
// (normal n) meets it: the fitted displacement without its vertical part
// and without the sideways wiggle butterfly stencils have on slivers (in a
// layer that would fold the contour). |shift| <= 1.5 |f - l|.
Vec3 to_layer(Vec3 f, Vec3 l, Vec3 n, Vec3 up) {
  const Vec3 nh = n - dot(n, up) * up;
  const double s = norm(nh), reach = 1.5 * norm(f - l);
  Vec3 r = l;
  if (s > 1e-6) {
    const double lambda = std::clamp(dot(f - l, n) / s, -reach, reach);
    r = l + (lambda / s) * nh;
  }
  if (std::fabs(up.z) == 1) r.z = l.z;
  else if (std::fabs(up.y) == 1) r.y = l.y;
  else if (std::fabs(up.x) == 1) r.x = l.x;
  return r;
}

Vec3 fan_normal(const Topology& t, const std::vector<Vec3>& p, std::uint32_t v) {
  Vec3 n;
  for (std::uint32_t i = t.out_first[v]; i < t.out_first[v + 1]; ++i) {
    const std::uint32_t h = t.out_he[i];
    n += cross(p[t.to(h)] - p[v], p[t.opposite(h)] - p[v]);
  }
  return normalized(n);
}

// Phase: the positions of the next level (old vertices first, then one per edge).
std::vector<Vec3> place_points(const Topology& t, const SurfaceView& in, const SubdivisionOptions& o) {
  const std::vector<Vec3>& p = in.mesh.positions;
  const std::size_t nv = p.size(), ne = t.edge_he.size();
  std::vector<Vec3> out(nv + ne);
  const bool loop = o.scheme == SubdivisionScheme::Loop;
  auto free_vertex = [&](std::uint32_t v) {
    for (std::uint32_t i = t.out_first[v]; i < t.out_first[v + 1]; ++i)
      if (in.free[t.out_he[i] / 3]) return true;
    return false;
  };
  for_range(nv, o.threads, [&](std::size_t v) {
    const auto u = static_cast<std::uint32_t>(v);
    if (!loop || t.degree(u) == 0) {
      out[v] = p[v];
      return;
    }
    out[v] = loop_vertex_point(t, p, u);
    if (o.keep_layers && !free_vertex(u) && !(out[v] == p[v]))
      out[v] = to_layer(out[v], p[v], fan_normal(t, p, u), o.up);
  });
  for_range(ne, o.threads, [&](std::size_t e) {
    const std::uint32_t h = t.edge_he[e], w = t.twin[h];
    const Vec3 a = p[t.from(h)], b = p[t.to(h)];
    if (o.scheme == SubdivisionScheme::Linear) {
      out[nv + e] = 0.5 * (a + b);
      return;
    }
    Vec3 f = loop ? loop_edge_point(t, p, h) : butterfly_point(t, p, in.patch, h);
    const bool is_free = in.free[h / 3] || (w != kNone && in.free[w / 3]);
    if (o.keep_layers && !is_free) {
      // The tangent plane from the diagonals of the quad the edge splits
      // (slivers' own normals are poor), facing the way its triangles do.
      const Vec3 c = p[t.opposite(h)];
      Vec3 n = cross(b - a, c - a), m = n;
      if (w != kNone) {
        const Vec3 d = p[t.opposite(w)];
        n += cross(a - b, d - b);
        m = cross(b - a, d - c);
        if (dot(m, n) < 0) m = -m;
      }
      const Vec3 l = 0.5 * (a + b);
      f = to_layer(f, l, normalized(norm(m) > 0 ? m : n), o.up);
    }
    out[nv + e] = f;
  });
  return out;
}

// Phase: four triangles per triangle, and everything that goes with them.
void split_triangles(const Topology& t, const SurfaceView& in, SubdivisionSurface& out, unsigned threads) {
  const std::size_t nt = in.mesh.triangles.size();
  const auto nv = static_cast<std::uint32_t>(in.mesh.positions.size());
  out.mesh.triangles.resize(4 * nt);
  out.mesh.triangle_origins.resize(4 * nt);
  out.patch.resize(4 * nt);
  out.free.resize(4 * nt);
  for_range(nt, threads, [&](std::size_t i) {
    const Triangle& v = in.mesh.triangles[i];
    const auto h = static_cast<std::uint32_t>(3 * i);
    const std::uint32_t m0 = nv + t.edge_of[h], m1 = nv + t.edge_of[h + 1], m2 = nv + t.edge_of[h + 2];
    const Triangle kids[4] = {{v[0], m0, m2}, {m0, v[1], m1}, {m2, m1, v[2]}, {m0, m1, m2}};
    for (std::size_t k = 0; k < 4; ++k) {
      out.mesh.triangles[4 * i + k] = kids[k];
      out.mesh.triangle_origins[4 * i + k] = in.mesh.triangle_origins[i];
      out.patch[4 * i + k] = in.patch[i];
      out.free[4 * i + k] = in.free[i];
    }
  });
}

}  // namespace

SubdivisionSurface start_surface(Mesh mesh, std::vector<std::uint32_t> patch, std::vector<std::uint8_t> free) {
  SubdivisionSurface s;
  s.mesh = std::move(mesh);
  s.patch = std::move(patch);
  s.free = std::move(free);
  s.patch.resize(s.mesh.triangles.size(), 0);
  s.free.resize(s.mesh.triangles.size(), 0);
  return s;
}

SubdivisionSurface subdivide(const SubdivisionSurface& s, const SubdivisionOptions& options) {
  return subdivide(s.mesh, s.patch, s.free, options);
}

SubdivisionSurface subdivide(const Mesh& mesh, const std::vector<std::uint32_t>& patch,
                             const std::vector<std::uint8_t>& free, const SubdivisionOptions& options) {
  const SurfaceView in{mesh, patch, free};
  const std::size_t nv = in.mesh.positions.size();
  Topology t(in.mesh.triangles);
  build_outgoing(t, nv);
  build_edges(t, in.patch, nv, options.threads);
  const std::size_t ne = t.edge_he.size();

  SubdivisionSurface out;
  out.mesh.positions = place_points(t, in, options);
  out.mesh.tube_names = in.mesh.tube_names;
  out.mesh.origins.resize(nv + ne);
  out.mesh.added.resize(nv + ne);
  for_range(nv, options.threads, [&](std::size_t v) {
    out.mesh.origins[v] = in.mesh.origins[v];
    out.mesh.added[v] = in.mesh.added[v] || !(out.mesh.positions[v] == in.mesh.positions[v]);
  });
  for_range(ne, options.threads, [&](std::size_t e) {
    const std::uint32_t a = t.from(t.edge_he[e]);
    out.mesh.origins[nv + e] = in.mesh.origins[a];
    out.mesh.added[nv + e] = 1;
  });
  split_triangles(t, in, out, options.threads);
  return out;
}

std::vector<Vec3> area_weighted_normals(const Mesh& mesh) {
  std::vector<Vec3> n(mesh.positions.size());
  for (const Triangle& t : mesh.triangles) {
    const Vec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    const Vec3 w = cross(b - a, c - a);  // twice the area, along the normal
    for (auto v : t) n[v] += w;
  }
  for (auto& v : n) v = norm(v) > 0 ? normalized(v) : Vec3{0, 0, 1};
  return n;
}

std::vector<Vec3> limit_normals(const SubdivisionSurface& s, SubdivisionScheme scheme) {
  std::vector<Vec3> n = area_weighted_normals(s.mesh);
  if (scheme != SubdivisionScheme::Loop) return n;
  const std::size_t nv = s.mesh.positions.size();
  Topology t(s.mesh.triangles);
  build_outgoing(t, nv);
  build_edges(t, s.patch, nv, 0);
  const std::vector<Vec3>& p = s.mesh.positions;
  for_range(nv, 0, [&](std::size_t v) {
    const auto u = static_cast<std::uint32_t>(v);
    const std::uint32_t k = t.degree(u);
    if (t.crease_count[u] || k < 3) return;
    Vec3 t1, t2;
    std::uint32_t h = t.out_he[t.out_first[u]];
    for (std::uint32_t j = 0; j < k; ++j, h = t.twin[Topology::prev(h)]) {
      const double a = 2 * std::numbers::pi * j / k;
      t1 += std::cos(a) * p[t.to(h)];
      t2 += std::sin(a) * p[t.to(h)];
    }
    const Vec3 c = cross(t1, t2);
    if (norm(c) > 0 && dot(c, n[v]) > 0) n[v] = normalized(c);
  });
  return n;
}

}  // namespace sdl
