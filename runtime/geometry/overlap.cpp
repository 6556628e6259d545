#include "runtime/geometry/overlap.hpp"

#include <algorithm>
// Boost.Geometry 1.74's rescale policy trips GCC's -Wmaybe-uninitialized
// (a false positive reported where it is inlined, so it covers the file).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <cmath>
#include <limits>
#include <optional>

#include "runtime/geometry/box_pairs.hpp"
#include "runtime/geometry/polygon.hpp"
#include "runtime/geometry/predicates.hpp"

namespace sdl {
namespace {

namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgPolygon = bg::model::polygon<BgPoint, /*clockwise=*/false, /*closed=*/false>;
using BgMulti = bg::model::multi_polygon<BgPolygon>;

// Coordinates relative to `origin` and times `scale` (overlay_scale): the
// overlay's robustness depends on magnitudes, and contours often sit far
// from the origin (DICOM millimetres).
BgPolygon to_bg(std::span<const Vec2> ring, Vec2 origin, double scale) {
  BgPolygon p;
  p.outer().reserve(ring.size());
  for (const auto& v : ring) p.outer().emplace_back((v.x - origin.x) * scale, (v.y - origin.y) * scale);
  if (signed_area(ring) < 0) std::reverse(p.outer().begin(), p.outer().end());
  return p;
}

// Where one ring's edge crosses the other ring: the edge, how far along it
// (0..1) and the point (relative to the origin of the area sums).
struct Crossing {
  std::uint32_t edge;
  double t;
  Vec2 at;
  bool operator<(const Crossing& o) const { return edge < o.edge || (edge == o.edge && t < o.t); }
};

// Twice the signed area that `ring`'s boundary inside the other ring adds
// (Green's theorem: the sum of cross(p, q) over the pieces p -> q), walking
// it from point 0 (`inside` says where that is) and flipping at each crossing.
double inside_boundary_sum(std::span<const Vec2> ring, Vec2 origin, std::vector<Crossing>& crossings, bool inside) {
  std::sort(crossings.begin(), crossings.end());
  const std::size_t n = ring.size();
  double sum = 0;
  auto c = crossings.begin();
  for (std::uint32_t i = 0; i < n; ++i) {
    Vec2 p = ring[i] - origin;
    for (; c != crossings.end() && c->edge == i; ++c) {
      if (inside) sum += cross(p, c->at);
      p = c->at, inside = !inside;
    }
    if (inside) sum += cross(p, ring[(i + 1) % n] - origin);
  }
  return sum;
}

// The orientation tests of the edge-sum path, with `b` moved by the
// infinitesimal (e, e^2): every contact between the rings (a point on the
// other ring, collinear edges, identical rings) becomes general position,
// so each sign is that of the exact determinant `det` = orient2d(p, q, r),
// else of the first non-zero term of its expansion in e. 0 only for an edge
// of zero length.
int sign_of(double v) { return (v > 0) - (v < 0); }
// orient2d(p, q, r + (e, e^2)): det + cross(q - p, (e, e^2)).
int orient_moved_point(int det, Vec2 p, Vec2 q) {
  if (det) return det;
  const Vec2 d = q - p;  // each coordinate's sign is exact
  return d.y != 0 ? -sign_of(d.y) : sign_of(d.x);
}
int orient_moved_point(Vec2 p, Vec2 q, Vec2 r) { return orient_moved_point(orient2d(p, q, r), p, q); }
// orient2d(p + (e, e^2), q + (e, e^2), r) = orient2d(p, q, r - (e, e^2)).
int orient_moved_edge(int det, Vec2 p, Vec2 q) {
  if (det) return det;
  const Vec2 d = q - p;
  return d.y != 0 ? sign_of(d.y) : -sign_of(d.x);
}
int orient_moved_edge(Vec2 p, Vec2 q, Vec2 r) { return orient_moved_edge(orient2d(p, q, r), p, q); }

// Where edges a0 a1 and b0 b1 meet once moved apart as above, with how far
// along each (0..1): an end that lies exactly on the other edge's line is
// the point (the lines are not parallel, or the moved edges would not
// cross), else the lines' intersection. Nothing when rounding leaves that
// undefined.
struct Meeting {
  double t, u;
  Vec2 at;
};
std::optional<Meeting> meeting(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1, const int det[4]) {
  const Vec2 da = a1 - a0, db = b1 - b0;
  auto along = [](Vec2 p, Vec2 from, Vec2 d) { return std::clamp(dot(p - from, d) / dot(d, d), 0.0, 1.0); };
  if (det[2] == 0) return Meeting{0, along(a0, b0, db), a0};
  if (det[3] == 0) return Meeting{1, along(a1, b0, db), a1};
  if (det[0] == 0) return Meeting{along(b0, a0, da), 0, b0};
  if (det[1] == 0) return Meeting{along(b1, a0, da), 1, b1};
  const double den = cross(da, db);
  if (den == 0) return std::nullopt;
  const double t = std::clamp(cross(b0 - a0, db) / den, 0.0, 1.0), u = std::clamp(cross(b0 - a0, da) / den, 0.0, 1.0);
  return Meeting{t, u, a0 + t * da};
}

// Whether `p` lies inside `ring` (crossing number with a rightward ray),
// `p` moved by `lift` times (e, e^2) against the ring: never on it.
bool inside_moved(Vec2 p, std::span<const Vec2> ring, int lift) {
  bool inside = false;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2 q0 = ring[i], q1 = ring[(i + 1) % ring.size()];
    // q.y > p.y + lift e^2: for lift = +1 that is q.y > p.y, for -1 q.y >= p.y.
    const bool above0 = lift > 0 ? q0.y > p.y : q0.y >= p.y, above1 = lift > 0 ? q1.y > p.y : q1.y >= p.y;
    if (above0 == above1) continue;
    const int o = lift > 0 ? orient_moved_point(q0, q1, p) : orient_moved_edge(q0, q1, p);
    if (above1 ? o > 0 : o < 0) inside = !inside;
  }
  return inside;
}

// The boxes of a ring's edges, into `boxes`.
void edge_boxes(std::span<const Vec2> r, std::vector<Box2>& boxes) {
  boxes.resize(r.size());
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Vec2 p = r[i], q = r[(i + 1) % r.size()];
    boxes[i] = {{std::min(p.x, q.x), std::min(p.y, q.y)}, {std::max(p.x, q.x), std::max(p.y, q.y)}};
  }
}

// What one overlap area needs besides its rings, kept per thread: inference
// asks for thousands of them, and their allocations cost more than the sums.
struct AreaScratch {
  std::vector<Box2> boxes_a, boxes_b;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  std::vector<Crossing> on_a, on_b;
  std::vector<Vec2> ccw_a, ccw_b;
};
AreaScratch& area_scratch() {
  thread_local AreaScratch s;
  return s;
}

// Fast path for the overlap of two simple rings, which inference asks for
// thousands of times: the intersection's boundary is each ring's boundary
// inside the other, so its area is a sum over the edges (Green's theorem)
// once the crossings are known, and a sweep over the edges' boxes gives the
// candidate crossings without testing all pairs: O((n + m) log(n + m) + p)
// for p pairs of edges side by side, with no
// overlay to build (turns, sections and a copy of both rings rescaled to an
// integer grid: 10-20x the time on rings of 33-100 points, and about 1e-7 of
// the rings' size less accurate). Contacts are settled by moving `b` an
// infinitesimal step (see orient_moved_point): the area is continuous in
// that step, so the sums over the true crossing points give it exactly as
// rounding allows. Rings counter-clockwise; the sums relative to `origin`.
// Nothing for a ring with an edge of zero length.
std::optional<double> crossing_intersection_area(std::span<const Vec2> a, std::span<const Vec2> b, Vec2 origin) {
  const std::size_t n = a.size(), m = b.size();
  AreaScratch& s = area_scratch();
  auto &on_a = s.on_a, &on_b = s.on_b;
  on_a.clear(), on_b.clear();
  edge_boxes(a, s.boxes_a);
  edge_boxes(b, s.boxes_b);
  overlapping_boxes(s.boxes_a, s.boxes_b, s.pairs);
  bool settled = true;  // false: an edge of zero length, or a crossing rounding leaves undefined
  for (const auto& [i, j] : s.pairs) {
    const Vec2 a0 = a[i], a1 = a[(i + 1) % n], b0 = b[j], b1 = b[(j + 1) % m];
    const int det[4] = {orient2d(a0, a1, b0), orient2d(a0, a1, b1), orient2d(b0, b1, a0), orient2d(b0, b1, a1)};
    const int o1 = orient_moved_point(det[0], a0, a1), o2 = orient_moved_point(det[1], a0, a1);
    const int o3 = orient_moved_edge(det[2], b0, b1), o4 = orient_moved_edge(det[3], b0, b1);
    if (o1 == 0 || o3 == 0) {  // an edge of zero length
      settled = false;
      break;
    }
    if (o1 == o2 || o3 == o4) continue;
    const auto where = meeting(a0, a1, b0, b1, det);
    if (!where) {
      settled = false;
      break;
    }
    on_a.push_back({i, where->t, where->at - origin});
    on_b.push_back({j, where->u, where->at - origin});
  }
  if (!settled) return std::nullopt;
  const double twice = inside_boundary_sum(a, origin, on_a, inside_moved(a[0], b, -1)) +
                       inside_boundary_sum(b, origin, on_b, inside_moved(b[0], a, +1));
  return std::abs(twice) / 2;
}

}  // namespace

Box2 bounding_box(std::span<const Vec2> ring) {
  const double inf = std::numeric_limits<double>::infinity();
  Box2 b{{inf, inf}, {-inf, -inf}};
  for (const auto& v : ring) {
    b.lo = {std::min(b.lo.x, v.x), std::min(b.lo.y, v.y)};
    b.hi = {std::max(b.hi.x, v.x), std::max(b.hi.y, v.y)};
  }
  return b;
}

double intersection_area(std::span<const Vec2> a, std::span<const Vec2> b) {
  if (a.size() < 3 || b.size() < 3 || !bounding_box(a).overlaps(bounding_box(b))) return 0;
  // Counter-clockwise: the ring itself, or a reversed copy in `copy`.
  auto ccw = [](std::span<const Vec2> ring, std::vector<Vec2>& copy) {
    if (signed_area(ring) >= 0) return ring;
    copy.assign(ring.rbegin(), ring.rend());
    return std::span<const Vec2>(copy);
  };
  AreaScratch& s = area_scratch();
  if (auto area = crossing_intersection_area(ccw(a, s.ccw_a), ccw(b, s.ccw_b), a[0])) return *area;
  return overlay_intersection_area(a, b);
}

double overlay_scale(double extent) {
  constexpr double kMaxSpread = 8388608.0;  // 2^23, under Boost.Geometry's 10^7
  if (!(extent > kMaxSpread) || !std::isfinite(extent)) return 1;
  int e = 0;
  std::frexp(extent / kMaxSpread, &e);  // extent / 2^23 < 2^e
  return std::ldexp(1.0, -e);
}

double overlay_intersection_area(std::span<const Vec2> a, std::span<const Vec2> b) {
  const Box2 ba = bounding_box(a), bb = bounding_box(b);
  if (a.size() < 3 || b.size() < 3 || !ba.overlaps(bb)) return 0;
  const Vec2 o = a[0];
  const double s = overlay_scale(ba.with(bb).spread());
  try {
    BgMulti out;
    bg::intersection(to_bg(a, o, s), to_bg(b, o, s), out);
    return std::abs(bg::area(out)) / (s * s);
  } catch (const std::exception&) {
    return 0;
  }
}

std::vector<std::vector<Vec2>> clip_left(std::span<const Vec2> ring, Vec2 p, Vec2 dir) {
  std::vector<std::vector<Vec2>> pieces;
  if (ring.size() < 3) return pieces;
  const Box2 box = bounding_box(ring);
  const double big = 4 * (norm(box.hi - box.lo) + norm(p - box.lo)) + 1;
  const Vec2 d = (1.0 / std::max(norm(dir), 1e-300)) * dir;
  const Vec2 n{-d.y, d.x};  // left normal
  const Vec2 half[4] = {p - big * d, p + big * d, p + big * d + big * n, p - big * d + big * n};
  const Vec2 o = ring[0];
  const double s = overlay_scale(bounding_box(std::span<const Vec2>(half, 4)).with(box).spread());
  try {
    BgMulti out;
    bg::intersection(to_bg(ring, o, s), to_bg(std::span<const Vec2>(half, 4), o, s), out);
    for (const auto& poly : out) {
      std::vector<Vec2> r;
      for (const auto& q : poly.outer()) r.push_back({q.x() / s + o.x, q.y() / s + o.y});
      if (r.size() > 1 && r.front() == r.back()) r.pop_back();
      if (r.size() >= 3) pieces.push_back(std::move(r));
    }
  } catch (const std::exception&) {
    pieces.clear();
  }
  std::sort(pieces.begin(), pieces.end(), [](const auto& x, const auto& y) {
    return std::abs(signed_area(x)) > std::abs(signed_area(y));
  });
  return pieces;
}

}  // namespace sdl
