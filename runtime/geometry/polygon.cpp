// Planar polygon geometry. Every yes/no answer (crossing, containment) comes
// from the exact predicates; doubles are used only for measured quantities
// (areas, the fitted plane, the reported crossing point).
#include "runtime/geometry/polygon.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "runtime/geometry/predicates.hpp"

namespace sdl {

double signed_area(std::span<const Vec2> ring) {
  const std::size_t n = ring.size();
  if (n < 3) return 0;
  // Relative to the first point: far from the origin the plain shoelace
  // formula loses the area to cancellation.
  const Vec2 o = ring[0];
  double twice = 0;
  for (std::size_t i = 1; i + 1 < n; ++i) twice += cross(ring[i] - o, ring[i + 1] - o);
  return 0.5 * twice;
}

// --- plane fit -----------------------------------------------------------

namespace {

using Mat3 = std::array<std::array<double, 3>, 3>;

// Cyclic Jacobi for a symmetric 3x3 matrix: on return `a` is diagonal (the
// eigenvalues) and the columns of `v` are the eigenvectors. Jacobi rather
// than a closed form because it stays accurate for tiny eigenvalues, which
// is exactly the one we want (the plane normal).
void jacobi_eigen(Mat3& a, Mat3& v) {
  v = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  for (int sweep = 0; sweep < 64; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    const double diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
    if (off == 0 || off <= 1e-36 * diag) return;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        // The smaller root of t^2 + 2 theta t - 1 = 0 (rotation angle <= 45 degrees).
        const double t = std::abs(theta) > 1e150
                             ? 0.5 / theta
                             : std::copysign(1.0, theta) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1);
        const double s = t * c;
        for (int k = 0; k < 3; ++k) {
          const double kp = a[k][p], kq = a[k][q];
          a[k][p] = c * kp - s * kq;
          a[k][q] = s * kp + c * kq;
        }
        for (int k = 0; k < 3; ++k) {
          const double pk = a[p][k], qk = a[q][k];
          a[p][k] = c * pk - s * qk;
          a[q][k] = s * pk + c * qk;
        }
        for (int k = 0; k < 3; ++k) {
          const double kp = v[k][p], kq = v[k][q];
          v[k][p] = c * kp - s * kq;
          v[k][q] = s * kp + c * kq;
        }
        a[p][q] = a[q][p] = 0;  // exactly, not the rounded residue
      }
    }
  }
}

double component(Vec3 a, int i) { return i == 0 ? a.x : i == 1 ? a.y : a.z; }

Vec3 axis(int i) { return i == 0 ? Vec3{1, 0, 0} : i == 1 ? Vec3{0, 1, 0} : Vec3{0, 0, 1}; }

// The coordinate axis least aligned with `n`; ties prefer z, then y, then x,
// so that a plane of constant z gets u = x, v = y.
int least_aligned_axis(Vec3 n) {
  int best = 2;
  for (int i = 1; i >= 0; --i)
    if (std::abs(component(n, i)) < std::abs(component(n, best))) best = i;
  return best;
}

ir::Plane plane_from_normal(Vec3 origin, Vec3 normal) {
  ir::Plane pl;
  pl.origin = origin;
  pl.normal = normalized(normal);
  // u: the first of x, y, z that is not nearly the normal, made orthogonal.
  // For a plane of constant z this is u = x, v = y (for either normal sign).
  Vec3 e{1, 0, 0};
  if (std::abs(pl.normal.x) > 0.9) e = {0, 1, 0};
  pl.u = normalized(e - dot(e, pl.normal) * pl.normal);
  pl.v = cross(pl.normal, pl.u);
  return pl;
}

}  // namespace

PlaneFit fit_plane(std::span<const Vec3> points) {
  PlaneFit fit;
  if (points.empty()) return fit;
  const double n = static_cast<double>(points.size());

  Vec3 lo = points[0], hi = points[0], centroid{};
  for (Vec3 p : points) {
    centroid += p;
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  centroid = (1 / n) * centroid;
  fit.extent = norm(hi - lo);

  // Centred and scaled to unit size, so 1e-6 and 1e6 data behave alike.
  // The largest |p - centroid| per axis comes from the box: rounded
  // subtraction is monotone, so it is the same double a pass over the
  // points would find (a NaN passed over alike: std::max(m, NaN) is m).
  double scale = 0;
  for (double d : {hi.x - centroid.x, centroid.x - lo.x, hi.y - centroid.y, centroid.y - lo.y, hi.z - centroid.z,
                   centroid.z - lo.z})
    scale = std::max(scale, d);
  Vec3 normal{0, 0, 1};
  if (scale > 0 && std::isfinite(scale)) {
    const double inv = 1 / scale;
    // One pass for the covariance and for the ring's vector area (`area`,
    // summed edge by edge in ring order for sign rule 1 below).
    Mat3 c{};
    Vec3 area{};
    auto scaled = [&](std::size_t k) { return inv * (points[k] - centroid); };
    const Vec3 first = scaled(0);
    Vec3 prev = first;
    // Named sums, not c[i][j] through an array of d: that array cost a
    // stalled store-to-load forward per point.
    double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
      const Vec3 d = k == 0 ? first : scaled(k);
      xx += d.x * d.x;
      xy += d.x * d.y;
      xz += d.x * d.z;
      yy += d.y * d.y;
      yz += d.y * d.z;
      zz += d.z * d.z;
      if (k > 0) {
        area += cross(prev, d);
        prev = d;
      }
    }
    area += cross(prev, first);
    // What `area` is judged against: the sum of |a| |b| over the ring's
    // edges ab. Its square roots are taken only when a cheaper bound above
    // it cannot decide, so the verdict is the one that sum gives. That
    // bound: the sum of |p|^2 (|a| |b| <= (|a|^2 + |b|^2) / 2), widened by
    // the rounding of both sums.
    auto ring_bound = [&] {
      double bound = 0, prev_norm = norm(first);
      for (std::size_t k = 1; k < points.size(); ++k) {
        const double d_norm = norm(scaled(k));
        bound += prev_norm * d_norm;
        prev_norm = d_norm;
      }
      return bound + prev_norm * norm(first);
    };
    c[0] = {xx, xy, xz};
    c[1][1] = yy;
    c[1][2] = yz;
    c[2][2] = zz;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < i; ++j) c[i][j] = c[j][i];
    Mat3 vec;
    jacobi_eigen(c, vec);
    std::array<int, 3> order{0, 1, 2};  // eigenvalues, largest first
    std::sort(order.begin(), order.end(), [&](int i, int j) { return c[i][i] > c[j][j]; });
    auto column = [&](int k) { return Vec3{vec[0][k], vec[1][k], vec[2][k]}; };
    const double l0 = c[order[0]][order[0]], l1 = c[order[1]][order[1]];
    if (l0 <= 0) {
      // Unreachable for distinct points; keep the default normal.
    } else if (l1 <= 1e-14 * l0) {
      // Collinear (to rounding): every plane through the line fits. Take the
      // one containing the line and the axis least aligned with it.
      const Vec3 dir = normalized(column(order[0]));
      const Vec3 e = axis(least_aligned_axis(dir));
      normal = normalized(e - dot(e, dir) * dir);
    } else {
      normal = normalized(column(order[2]));
    }

    // Sign rule 1: the points taken in order as a ring turn counter-clockwise
    // about the normal (their vector area points along it), so a contour
    // projects with the orientation it has in space about its own normal.
    const double along = dot(area, normal);
    const double squares = xx + yy + zz;
    const double above = squares * (1 + 1e-15 * (n + 8));
    if (std::abs(along) > 1e-12 * above || std::abs(along) > 1e-12 * ring_bound()) {
      if (along < 0) normal = -normal;
    } else {
      // Sign rule 2 (no turning sense: collinear points, a figure eight):
      // the largest component of the normal is positive, ties to z, y, x.
      int big = 2;
      for (int i = 1; i >= 0; --i)
        if (std::abs(component(normal, i)) > std::abs(component(normal, big))) big = i;
      if (component(normal, big) < 0) normal = -normal;
    }
  }

  fit.plane = plane_from_normal(centroid, normal);
  double sum_sq = 0;
  for (Vec3 p : points) {
    const double d = fit.plane.distance(p);
    fit.max_deviation = std::max(fit.max_deviation, std::abs(d));
    sum_sq += d * d;
  }
  fit.rms_deviation = std::sqrt(sum_sq / n);
  return fit;
}

std::vector<Vec2> project(const ir::Plane& plane, std::span<const Vec3> points) {
  std::vector<Vec2> out;
  out.reserve(points.size());
  for (Vec3 p : points) out.push_back(plane.project(p));
  return out;
}

// --- segment intersection ------------------------------------------------

namespace {

// p is known to be collinear with a and b: is it on the closed segment?
// Coordinate comparisons are exact, so this is exact too.
bool within(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

// A point shared by the closed segments ab and cd, if any.
std::optional<Vec2> segment_intersection(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = orient2d(a, b, c), o2 = orient2d(a, b, d);
  if (o1 * o2 > 0) return std::nullopt;
  const int o3 = orient2d(c, d, a), o4 = orient2d(c, d, b);
  if (o3 * o4 > 0) return std::nullopt;
  if (o1 * o2 < 0 && o3 * o4 < 0) {
    // Proper crossing; the point itself is only reported, so doubles do.
    const Vec2 r = b - a, s = d - c;
    double t = cross(c - a, s) / cross(r, s);
    t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.5;
    return a + t * r;
  }
  // Touching or collinear overlap: some endpoint lies on the other segment.
  if (o1 == 0 && within(a, b, c)) return c;
  if (o2 == 0 && within(a, b, d)) return d;
  if (o3 == 0 && within(c, d, a)) return a;
  if (o4 == 0 && within(c, d, b)) return b;
  return std::nullopt;
}

int sign_of(double x) { return (x > 0) - (x < 0); }

// Edges a-b and b-c share b. They share more exactly when c turns straight
// back along a-b. Differences of doubles have exact signs, so this is exact.
std::optional<Vec2> fold_back(Vec2 a, Vec2 b, Vec2 c) {
  if (orient2d(a, b, c) != 0) return std::nullopt;
  const bool same_x = sign_of(a.x - b.x) * sign_of(c.x - b.x) > 0;
  const bool same_y = sign_of(a.y - b.y) * sign_of(c.y - b.y) > 0;
  if (!same_x && !same_y) return std::nullopt;
  // The nearer of a and c ends the overlap.
  const Vec2 da = a - b, dc = c - b;
  return dot(da, da) <= dot(dc, dc) ? a : c;
}

// Sorts by a strict total order, merging the runs the sequence already has:
// a ring's edges come in a few monotone runs along any axis, so this is near
// linear where std::sort is n log n. The order is total, so the result is
// std::sort's.
template <typename T, typename Less>
void sort_by_runs(std::vector<T>& v, Less less) {
  const std::size_t n = v.size();
  std::vector<std::size_t> bounds{0};
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i + 1;
    if (j < n && less(v[j], v[i])) {
      while (j < n && less(v[j], v[j - 1])) ++j;
      std::reverse(v.begin() + static_cast<std::ptrdiff_t>(i), v.begin() + static_cast<std::ptrdiff_t>(j));
    } else {
      while (j < n && !less(v[j], v[j - 1])) ++j;
    }
    bounds.push_back(j);
    i = j;
  }
  if (bounds.size() > 2 + n / 16) {  // jagged: runs do not pay
    std::sort(v.begin(), v.end(), less);
    return;
  }
  std::vector<T> merged(n);
  while (bounds.size() > 2) {
    std::vector<std::size_t> next{0};
    std::size_t k = 0;
    for (; k + 2 < bounds.size(); k += 2) {
      std::merge(v.begin() + static_cast<std::ptrdiff_t>(bounds[k]), v.begin() + static_cast<std::ptrdiff_t>(bounds[k + 1]),
                 v.begin() + static_cast<std::ptrdiff_t>(bounds[k + 1]), v.begin() + static_cast<std::ptrdiff_t>(bounds[k + 2]),
                 merged.begin() + static_cast<std::ptrdiff_t>(bounds[k]), less);
      next.push_back(bounds[k + 2]);
    }
    if (k + 1 < bounds.size()) {  // an odd run out
      std::copy(v.begin() + static_cast<std::ptrdiff_t>(bounds[k]), v.end(), merged.begin() + static_cast<std::ptrdiff_t>(bounds[k]));
      next.push_back(n);
    }
    v.swap(merged);
    bounds.swap(next);
  }
}

struct Seg {
  Vec2 a, b;
  std::uint32_t ring = 0, edge = 0;
  double lo = 0, hi = 0;    // extent along the sweep axis
  double lo2 = 0, hi2 = 0;  // extent across it
};

// Sort-and-sweep over closed bounding boxes along the axis in which the
// edges are shortest relative to the whole extent (so a comb with long
// horizontal teeth is swept in y). Calls test(i, j) for every pair of
// segments whose boxes meet, until it returns false. Cost O(n log n + p)
// for p box-overlapping pairs; on contours p is O(n).
template <typename Test>
void sweep_pairs(std::vector<Seg>& segs, Test&& test) {
  if (segs.size() < 2) return;
  double lx = segs[0].a.x, hx = lx, ly = segs[0].a.y, hy = ly, sx = 0, sy = 0;
  for (const Seg& s : segs) {
    lx = std::min({lx, s.a.x, s.b.x});
    hx = std::max({hx, s.a.x, s.b.x});
    ly = std::min({ly, s.a.y, s.b.y});
    hy = std::max({hy, s.a.y, s.b.y});
    sx += std::abs(s.b.x - s.a.x);
    sy += std::abs(s.b.y - s.a.y);
  }
  // Expected pairs ~ n * (sum of extents) / (total extent) along each axis.
  const bool along_x = sx * (hy - ly) <= sy * (hx - lx);
  for (Seg& s : segs) {
    const Vec2 a = along_x ? s.a : Vec2{s.a.y, s.a.x};
    const Vec2 b = along_x ? s.b : Vec2{s.b.y, s.b.x};
    s.lo = std::min(a.x, b.x);
    s.hi = std::max(a.x, b.x);
    s.lo2 = std::min(a.y, b.y);
    s.hi2 = std::max(a.y, b.y);
  }
  // Sorted by (lo, ring, edge) through 16-byte keys, then laid out in that
  // order: moving the segments themselves dominated on contours. The order
  // is total, so the sweep meets the same pairs in the same order.
  struct Key {
    double lo;
    std::uint64_t tag;  // ring, then edge
    std::uint32_t at;
  };
  std::vector<Key> keys(segs.size());
  for (std::size_t i = 0; i < segs.size(); ++i)
    keys[i] = {segs[i].lo, (std::uint64_t{segs[i].ring} << 32) | segs[i].edge, static_cast<std::uint32_t>(i)};
  sort_by_runs(keys, [](const Key& p, const Key& q) { return p.lo != q.lo ? p.lo < q.lo : p.tag < q.tag; });
  {
    std::vector<Seg> sorted;
    sorted.reserve(segs.size());
    for (const Key& k : keys) sorted.push_back(segs[k.at]);
    segs.swap(sorted);
  }
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const Seg& s = segs[i];
    for (std::size_t j = i + 1; j < segs.size() && segs[j].lo <= s.hi; ++j) {
      const Seg& t = segs[j];
      if (t.lo2 > s.hi2 || s.lo2 > t.hi2) continue;
      if (!test(s, t)) return;
    }
  }
}

bool finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// Edges with a non-finite end cannot be judged (and would break the sort); they are left out.
void add_ring(std::vector<Seg>& segs, std::span<const Vec2> ring, std::uint32_t tag) {
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = ring[i], b = ring[i + 1 < n ? i + 1 : 0];
    if (finite(a) && finite(b)) segs.push_back({a, b, tag, static_cast<std::uint32_t>(i)});
  }
}

bool by_edges(const EdgeCrossing& p, const EdgeCrossing& q) {
  return p.edge_a != q.edge_a ? p.edge_a < q.edge_a : p.edge_b < q.edge_b;
}

}  // namespace

std::vector<EdgeCrossing> find_self_intersections(std::span<const Vec2> ring,
                                                  std::size_t max_reports) {
  std::vector<EdgeCrossing> out;
  const std::size_t n = ring.size();
  if (n < 2) return out;
  std::vector<Seg> segs;
  segs.reserve(n);
  add_ring(segs, ring, 0);
  sweep_pairs(segs, [&](const Seg& s, const Seg& t) {
    const std::uint32_t i = std::min(s.edge, t.edge), j = std::max(s.edge, t.edge);
    const std::size_t after_j = j + 1 < n ? j + 1 : 0;  // (j + 1) % n without a division
    std::optional<Vec2> hit;
    if (j == i + 1) {
      hit = fold_back(ring[i], ring[j], ring[after_j]);
    } else if (i == 0 && j == n - 1) {
      hit = fold_back(ring[1], ring[0], ring[n - 1]);
    } else {
      hit = segment_intersection(ring[i], ring[i + 1], ring[j], ring[after_j]);
    }
    if (hit) out.push_back({i, j, *hit});
    return max_reports == 0 || out.size() < max_reports;
  });
  std::sort(out.begin(), out.end(), by_edges);
  return out;
}

std::vector<EdgeCrossing> find_crossings(std::span<const Vec2> a, std::span<const Vec2> b,
                                         std::size_t max_reports) {
  std::vector<EdgeCrossing> out;
  if (a.size() < 2 || b.size() < 2) return out;
  std::vector<Seg> segs;
  segs.reserve(a.size() + b.size());
  add_ring(segs, a, 0);
  add_ring(segs, b, 1);
  sweep_pairs(segs, [&](const Seg& s, const Seg& t) {
    if (s.ring == t.ring) return true;
    const Seg& sa = s.ring == 0 ? s : t;
    const Seg& sb = s.ring == 0 ? t : s;
    if (auto hit = segment_intersection(sa.a, sa.b, sb.a, sb.b)) out.push_back({sa.edge, sb.edge, *hit});
    return max_reports == 0 || out.size() < max_reports;
  });
  std::sort(out.begin(), out.end(), by_edges);
  return out;
}

// --- containment ---------------------------------------------------------

int point_in_polygon(Vec2 p, std::span<const Vec2> ring) {
  const std::size_t n = ring.size();
  bool inside = false;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = ring[i], b = ring[i + 1 < n ? i + 1 : 0];
    const int o = orient2d(a, b, p);
    if (o == 0 && within(a, b, p)) return 0;
    // Crossing number with a rightward ray; half-open in y so that a vertex
    // on the ray is counted once. p is left of an upward edge when the ray
    // meets it.
    if ((a.y > p.y) != (b.y > p.y)) {
      const bool up = b.y > a.y;
      if (up ? o > 0 : o < 0) inside = !inside;
    }
  }
  return inside ? 1 : -1;
}

bool ring_inside(std::span<const Vec2> inner, std::span<const Vec2> outer) {
  // Rings that do not cross are nested or apart; all points are tested so
  // that a ring touching outer's boundary from inside still counts, and one
  // lying along it entirely does not.
  bool strictly = false;
  for (Vec2 p : inner) {
    const int where = point_in_polygon(p, outer);
    if (where < 0) return false;
    strictly = strictly || where > 0;
  }
  return strictly;
}

}  // namespace sdl
