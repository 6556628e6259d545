#include "runtime/geometry/tri_intersect.hpp"

#include <algorithm>
#include <boost/multiprecision/cpp_int.hpp>
#include <climits>
#include <limits>
#include <cmath>
#include <utility>

#include "runtime/geometry/predicates.hpp"

namespace sdl::detail {
namespace {

template <unsigned Bits>
using FixedInt = boost::multiprecision::number<boost::multiprecision::cpp_int_backend<
    Bits, Bits, boost::multiprecision::signed_magnitude, boost::multiprecision::unchecked, void>>;
using Int256 = FixedInt<256>;
using Int512 = FixedInt<512>;

// The exact stage of orient3d_fast, fast where meshes need it most: points
// exactly coplanar (extruded contours, flat caps), where the float filter
// cannot decide and the rational fallback costs microseconds. When the
// exponents span at most 100 binary orders, the doubles scaled to a common
// exponent are integers below 2^154 and the determinant fits a fixed 512-bit
// integer (256 bits for a spread up to 24): no allocation. Anything else goes
// to sdl::orient3d.
template <class Int>
int fixed_orient3d(const double (&v)[12], int emin) {
  Int n[12];
  for (int i = 0; i < 12; ++i) {
    if (v[i] == 0) continue;
    int e = 0;
    double f = std::frexp(v[i], &e);
    auto m = static_cast<long long>(std::ldexp(f, 53));  // exact: the 53-bit significand
    n[i] = Int(m) << (e - emin);
  }
  Int adx = n[0] - n[9], ady = n[1] - n[10], adz = n[2] - n[11];
  Int bdx = n[3] - n[9], bdy = n[4] - n[10], bdz = n[5] - n[11];
  Int cdx = n[6] - n[9], cdy = n[7] - n[10], cdz = n[8] - n[11];
  Int det = adz * (bdx * cdy - cdx * bdy) + bdz * (cdx * ady - adx * cdy) + cdz * (adx * bdy - bdx * ady);
  return det.sign();
}

// Shewchuk's expansion arithmetic (Adaptive Precision Floating-Point
// Arithmetic, 1997): a value is a sum of nonoverlapping doubles, smallest
// first, each operation exact. Products by FMA, so exact while nothing
// underflows or overflows (the caller keeps magnitudes in range).
struct Expansion {
  double c[33];  // c[n] = 0: the merge reads one past the last component
  int n = 0;
};
inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a, av = x - bv;
  y = (a - av) + (b - bv);
}
inline void fast_two_sum(double a, double b, double& x, double& y) {  // |a| >= |b|
  x = a + b;
  y = b - (x - a);
}
// e * b, zero components dropped.
void scale(const Expansion& e, double b, Expansion& h) {
  h.n = 0;
  double q = e.c[0] * b, hh = std::fma(e.c[0], b, -q);
  if (hh != 0) h.c[h.n++] = hh;
  for (int i = 1; i < e.n; ++i) {
    const double p1 = e.c[i] * b, p0 = std::fma(e.c[i], b, -p1);
    double sum;
    two_sum(q, p0, sum, hh);
    if (hh != 0) h.c[h.n++] = hh;
    fast_two_sum(p1, sum, q, hh);
    if (hh != 0) h.c[h.n++] = hh;
  }
  if (q != 0 || h.n == 0) h.c[h.n++] = q;
  h.c[h.n] = 0;
}
// e + f, zero components dropped (fast_expansion_sum_zeroelim).
void add(const Expansion& e, const Expansion& f, Expansion& h) {
  auto smaller_e = [](double en, double fn) { return (fn > en) == (fn > -en); };
  int ei = 0, fi = 0;
  double en = e.c[0], fn = f.c[0], q, qn, hh;
  h.n = 0;
  if (smaller_e(en, fn)) q = en, en = e.c[++ei];
  else q = fn, fn = f.c[++fi];
  if (ei < e.n && fi < f.n) {
    if (smaller_e(en, fn)) fast_two_sum(en, q, qn, hh), en = e.c[++ei];
    else fast_two_sum(fn, q, qn, hh), fn = f.c[++fi];
    q = qn;
    if (hh != 0) h.c[h.n++] = hh;
    while (ei < e.n && fi < f.n) {
      if (smaller_e(en, fn)) two_sum(q, en, qn, hh), en = e.c[++ei];
      else two_sum(q, fn, qn, hh), fn = f.c[++fi];
      q = qn;
      if (hh != 0) h.c[h.n++] = hh;
    }
  }
  while (ei < e.n) {
    two_sum(q, en, qn, hh), en = e.c[++ei];
    q = qn;
    if (hh != 0) h.c[h.n++] = hh;
  }
  while (fi < f.n) {
    two_sum(q, fn, qn, hh), fn = f.c[++fi];
    q = qn;
    if (hh != 0) h.c[h.n++] = hh;
  }
  if (q != 0 || h.n == 0) h.c[h.n++] = q;
  h.c[h.n] = 0;
}
// x * y - z * w, exactly: four components.
void minor(double x, double y, double z, double w, Expansion& h) {
  const double p = x * y, ep = std::fma(x, y, -p), q = z * w, eq = std::fma(z, w, -q);
  Expansion a, b;
  a.c[0] = ep, a.c[1] = p, a.n = 2;
  b.c[0] = -eq, b.c[1] = -q, b.n = 2;
  if (ep == 0) a.c[0] = p, a.n = 1;
  if (eq == 0) b.c[0] = -q, b.n = 1;
  a.c[a.n] = b.c[b.n] = 0;
  add(a, b, h);
}
// The difference a - b when it is exact (its rounding error is zero).
bool exact_difference(double a, double b, double& d) {
  double y;
  two_sum(a, -b, d, y);
  return y == 0;
}
// The sign of orient3d when the nine differences are exact and of moderate
// size: the expansion of the determinant of the differences, whose largest
// component has the sign. 2: not applicable.
int expansion_orient3d(Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
  double f[9];
  const double pts[9][2] = {{a.x, d.x}, {a.y, d.y}, {a.z, d.z}, {b.x, d.x}, {b.y, d.y},
                            {b.z, d.z}, {c.x, d.x}, {c.y, d.y}, {c.z, d.z}};
  for (int i = 0; i < 9; ++i) {
    if (!exact_difference(pts[i][0], pts[i][1], f[i])) return 2;
    const double m = std::fabs(f[i]);
    if (m != 0 && !(m > 0x1p-250 && m < 0x1p250)) return 2;
  }
  const double adx = f[0], ady = f[1], adz = f[2], bdx = f[3], bdy = f[4], bdz = f[5];
  const double cdx = f[6], cdy = f[7], cdz = f[8];
  Expansion bc, ca, ab, t1, t2, t3, s;
  minor(bdx, cdy, cdx, bdy, bc);
  minor(cdx, ady, adx, cdy, ca);
  minor(adx, bdy, bdx, ady, ab);
  scale(bc, adz, t1);
  scale(ca, bdz, t2);
  scale(ab, cdz, t3);
  add(t1, t2, s);
  add(s, t3, t1);
  const double top = t1.c[t1.n - 1];
  return (top > 0) - (top < 0);
}

int orient3d_exact(Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
  if (const int e = expansion_orient3d(a, b, c, d); e != 2) return e;
  const double v[12] = {a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z, d.x, d.y, d.z};
  int emin = INT_MAX, emax = INT_MIN;
  for (double x : v) {
    if (x == 0) continue;
    if (!std::isfinite(x)) return sdl::orient3d(a, b, c, d);
    int e = 0;
    std::frexp(x, &e);
    emin = std::min(emin, e);
    emax = std::max(emax, e);
  }
  if (emin == INT_MAX) return 0;
  // Scaled integers have 54 + spread bits with the sign, the determinant three times that plus 3.
  if (emax - emin <= 24) return fixed_orient3d<Int256>(v, emin);
  if (emax - emin <= 100) return fixed_orient3d<Int512>(v, emin);
  return sdl::orient3d(a, b, c, d);
}

}  // namespace

int orient3d_fast(Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
  // Shewchuk's stage-A filter, with the bound and safe range of predicates.cpp.
  double adx = a.x - d.x, bdx = b.x - d.x, cdx = c.x - d.x;
  double ady = a.y - d.y, bdy = b.y - d.y, cdy = c.y - d.y;
  double adz = a.z - d.z, bdz = b.z - d.z, cdz = c.z - d.z;
  double det = adz * (bdx * cdy - cdx * bdy) + bdz * (cdx * ady - adx * cdy) + cdz * (adx * bdy - bdx * ady);
  double permanent = (std::fabs(bdx * cdy) + std::fabs(cdx * bdy)) * std::fabs(adz) +
                     (std::fabs(cdx * ady) + std::fabs(adx * cdy)) * std::fabs(bdz) +
                     (std::fabs(adx * bdy) + std::fabs(bdx * ady)) * std::fabs(cdz);
  constexpr double eps = std::numeric_limits<double>::epsilon() / 2;
  if (std::isfinite(permanent) && permanent > 1e-250 && permanent < 1e250) {
    double bound = (7.0 + 60.0 * eps) * eps * permanent;
    if (det > bound) return 1;
    if (-det > bound) return -1;
  } else if (permanent == 0) {
    // Every product has an exactly zero factor, unless a product of tiny
    // differences underflowed; differences themselves are zero only when exact.
    bool tiny = false;
    for (double x : {adx, bdx, cdx, ady, bdy, cdy, adz, bdz, cdz}) tiny |= x != 0 && std::fabs(x) < 1e-100;
    if (!tiny) return 0;
  }
  return orient3d_exact(a, b, c, d);
}

namespace {


// Dropping one coordinate maps the plane of a triangle onto a coordinate
// plane without rounding; when the image is not collinear the map is a
// bijection, so orient2d on the images decides incidences in the plane exactly.
Vec2 drop(Vec3 p, int axis) {
  switch (axis) {
    case 0: return {p.y, p.z};
    case 1: return {p.x, p.z};
    default: return {p.x, p.y};
  }
}

// An axis whose drop keeps t non-degenerate; the float normal only orders the tries.
int projection_axis(const TrianglePoints& t) {
  Vec3 n = cross(t[1] - t[0], t[2] - t[0]);
  double m[3] = {std::fabs(n.x), std::fabs(n.y), std::fabs(n.z)};
  int order[3] = {0, 1, 2};
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (m[order[j]] > m[order[i]]) std::swap(order[i], order[j]);
  for (int axis : order)
    if (orient2d(drop(t[0], axis), drop(t[1], axis), drop(t[2], axis)) != 0) return axis;
  return 2;  // degenerate input: callers exclude it
}

bool mixed(int a, int b, int c) {
  return (a > 0 || b > 0 || c > 0) && (a < 0 || b < 0 || c < 0);
}

// c lies on the closed segment ab, given that a, b, c are collinear.
bool within(Vec2 a, Vec2 b, Vec2 c) {
  return std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= c.y && c.y <= std::max(a.y, b.y);
}

bool segments_meet_2d(Vec2 p, Vec2 q, Vec2 r, Vec2 s) {
  int d1 = orient2d(p, q, r), d2 = orient2d(p, q, s);
  int d3 = orient2d(r, s, p), d4 = orient2d(r, s, q);
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  return (d1 == 0 && within(p, q, r)) || (d2 == 0 && within(p, q, s)) ||
         (d3 == 0 && within(r, s, p)) || (d4 == 0 && within(r, s, q));
}

bool point_in_triangle_2d(Vec2 p, Vec2 a, Vec2 b, Vec2 c) {
  return !mixed(orient2d(a, b, p), orient2d(b, c, p), orient2d(c, a, p));
}

// pq lies in the plane of t.
bool coplanar_segment_meets_triangle(Vec3 p, Vec3 q, const TrianglePoints& t) {
  int axis = projection_axis(t);
  Vec2 a = drop(t[0], axis), b = drop(t[1], axis), c = drop(t[2], axis);
  Vec2 p2 = drop(p, axis), q2 = drop(q, axis);
  return point_in_triangle_2d(p2, a, b, c) || point_in_triangle_2d(q2, a, b, c) ||
         segments_meet_2d(p2, q2, a, b) || segments_meet_2d(p2, q2, b, c) ||
         segments_meet_2d(p2, q2, c, a);
}

// u lies in the plane of t.
bool coplanar_triangles_meet(const TrianglePoints& t, const TrianglePoints& u) {
  int axis = projection_axis(t);
  Vec2 a[3], b[3];
  for (int i = 0; i < 3; ++i) {
    a[i] = drop(t[i], axis);
    b[i] = drop(u[i], axis);
  }
  for (int i = 0; i < 3; ++i)
    if (point_in_triangle_2d(b[i], a[0], a[1], a[2]) || point_in_triangle_2d(a[i], b[0], b[1], b[2])) return true;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (segments_meet_2d(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3])) return true;
  return false;
}

// op, oq: orient3d of p and q against t's plane.
bool segment_meets_triangle(Vec3 p, Vec3 q, int op, int oq, const TrianglePoints& t) {
  if (op == 0 && oq == 0) return coplanar_segment_meets_triangle(p, q, t);
  if (op * oq > 0) return false;
  // The line pq crosses the plane inside pq; it meets the closed triangle
  // exactly when it passes on no strictly opposite sides of two edges.
  return !mixed(orient3d_fast(p, q, t[0], t[1]), orient3d_fast(p, q, t[1], t[2]),
                orient3d_fast(p, q, t[2], t[0]));
}

bool same_strict_sign(const int o[3]) {
  return (o[0] > 0 && o[1] > 0 && o[2] > 0) || (o[0] < 0 && o[1] < 0 && o[2] < 0);
}

}  // namespace

bool is_collinear(const TrianglePoints& t) {
  for (int axis = 0; axis < 3; ++axis)
    if (orient2d(drop(t[0], axis), drop(t[1], axis), drop(t[2], axis)) != 0) return false;
  return true;
}

namespace {

// Triangles in crossing planes, ot / ou the sides of t's vertices to u's plane
// and of u's to t's: a common point is on the boundary of the (convex)
// intersection, hence on an edge of one triangle lying in the other.
bool edges_meet(const TrianglePoints& t, const TrianglePoints& u, const int (&ot)[3], const int (&ou)[3]) {
  for (int i = 0; i < 3; ++i) {
    int j = (i + 1) % 3;
    if (segment_meets_triangle(u[i], u[j], ou[i], ou[j], t)) return true;
    if (segment_meets_triangle(t[i], t[j], ot[i], ot[j], u)) return true;
  }
  return false;
}

}  // namespace

bool segment_meets_triangle(Vec3 p, Vec3 q, const TrianglePoints& t) {
  return segment_meets_triangle(p, q, orient3d_fast(t[0], t[1], t[2], p),
                                orient3d_fast(t[0], t[1], t[2], q), t);
}

bool triangles_meet(const TrianglePoints& t, const TrianglePoints& u) {
  int ou[3], ot[3];
  for (int i = 0; i < 3; ++i) ou[i] = orient3d_fast(t[0], t[1], t[2], u[i]);
  if (same_strict_sign(ou)) return false;
  if (ou[0] == 0 && ou[1] == 0 && ou[2] == 0) return coplanar_triangles_meet(t, u);
  for (int i = 0; i < 3; ++i) ot[i] = orient3d_fast(u[0], u[1], u[2], t[i]);
  if (same_strict_sign(ot)) return false;
  return edges_meet(t, u, ot, ou);
}

bool triangles_intersect_improperly(const TrianglePoints& t, const Triangle& ti,
                                    const TrianglePoints& u, const Triangle& ui) {
  int shared = 0;
  int ts[3], us[3];  // positions in t and u of the shared indices
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (ti[i] == ui[j]) {
        ts[shared] = i;
        us[shared] = j;
        ++shared;
      }
  if (shared == 0) return triangles_meet(t, u);
  if (shared == 3) return true;  // the same triangle twice
  if (shared == 2) {
    // Planes through a common edge meet only on its line, and each triangle
    // meets that line in the edge itself; only a flat fold can overlap.
    // Sides first: in a smooth mesh neighbours lie on opposite sides, which
    // settles it whatever the planes, and spares the (often exact) orient3d.
    Vec3 a = t[ts[0]], b = t[ts[1]];
    Vec3 p = t[3 - ts[0] - ts[1]], q = u[3 - us[0] - us[1]];
    int axis = projection_axis(t);
    Vec2 a2 = drop(a, axis), b2 = drop(b, axis);
    if (orient2d(a2, b2, drop(p, axis)) * orient2d(a2, b2, drop(q, axis)) <= 0) return false;
    return orient3d_fast(a, b, p, q) == 0;
  }
  // One shared vertex v. The intersection is convex and contains v; if it holds
  // another point x, the ray from v through x leaves one triangle first, on its
  // edge opposite v, at a point inside the other. So test the opposite edges.
  int i = ts[0], j = us[0];
  Vec3 p = t[(i + 1) % 3], q = t[(i + 2) % 3];
  Vec3 r = u[(j + 1) % 3], s = u[(j + 2) % 3];
  int orr = orient3d_fast(t[0], t[1], t[2], r), os = orient3d_fast(t[0], t[1], t[2], s);
  if (orr * os > 0) return false;  // u touches t's plane only at v
  if (orr == 0 && os == 0)  // coplanar: p and q lie in u's plane too
    return segment_meets_triangle(r, s, 0, 0, t) || segment_meets_triangle(p, q, 0, 0, u);
  int op = orient3d_fast(u[0], u[1], u[2], p), oq = orient3d_fast(u[0], u[1], u[2], q);
  if (op * oq > 0) return false;
  return segment_meets_triangle(r, s, orr, os, t) || segment_meets_triangle(p, q, op, oq, u);
}

PreparedTriangle prepare(const TrianglePoints& t, const Triangle& ti) {
  PreparedTriangle r;
  r.p = t;
  r.v = ti;
  const Vec3 e = t[1] - t[0], f = t[2] - t[0];
  const double xy = e.x * f.y, yx = e.y * f.x, yz = e.y * f.z, zy = e.z * f.y, zx = e.z * f.x, xz = e.x * f.z;
  r.n = {yz - zy, zx - xz, xy - yx};
  // The filter's analysis needs products without underflow: flushed or
  // subnormal products (nonzero factors) leave the triangle to orient3d_fast.
  bool ok = true;
  auto check = [&](double a, double b, double p) {
    if (a != 0 && b != 0 && !(std::fabs(p) > 1e-290)) ok = false;
  };
  check(e.x, f.y, xy), check(e.y, f.x, yx), check(e.y, f.z, yz);
  check(e.z, f.y, zy), check(e.z, f.x, zx), check(e.x, f.z, xz);
  const double sum = (std::fabs(yz) + std::fabs(zy)) + (std::fabs(zx) + std::fabs(xz)) + (std::fabs(xy) + std::fabs(yx));
  r.bound = ok && std::isfinite(sum) && sum < 1e250 ? sum : std::numeric_limits<double>::quiet_NaN();
  return r;
}

namespace {
// side() without its exact stage: 2 when the filter cannot decide.
int side_filtered(const PreparedTriangle& t, Vec3 q) {
  const Vec3 w = q - t.p[0];
  const double det = t.n.x * w.x + t.n.y * w.y + t.n.z * w.z;
  const double perm = t.bound * std::max({std::fabs(w.x), std::fabs(w.y), std::fabs(w.z)});
  constexpr double eps = std::numeric_limits<double>::epsilon() / 2;
  if (perm > 1e-250 && perm < 1e250) {  // false for NaN
    const double bound = 8 * eps * perm;
    if (det > bound) return -1;  // orient3d is positive below the plane, det above
    if (-det > bound) return 1;
  }
  return 2;
}
}  // namespace

int side(const PreparedTriangle& t, Vec3 q) {
  // det = n . (q - p0) is Shewchuk's orient3d expansion with p0 as the
  // reference point; its permanent is at most bound * max|q - p0| (up to
  // rounding, covered by 8 eps instead of his 7 eps + 60 eps^2). Same safe range
  // as orient3d_fast; undecided cases go to it.
  const int s = side_filtered(t, q);
  return s != 2 ? s : orient3d_fast(t.p[0], t.p[1], t.p[2], q);
}

bool triangles_intersect_improperly(const PreparedTriangle& pt, const PreparedTriangle& pu) {
  const TrianglePoints& t = pt.p;
  const TrianglePoints& u = pu.p;
  int shared = 0;
  int ts[3], us[3];  // positions in t and u of the shared indices
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (pt.v[i] == pu.v[j]) {
        ts[shared] = i;
        us[shared] = j;
        ++shared;
      }
  if (shared == 0) {
    // triangles_meet, with the planes' sides from side().
    int ou[3], ot[3];
    for (int i = 0; i < 3; ++i) ou[i] = side(pt, u[i]);
    if (same_strict_sign(ou)) return false;
    if (ou[0] == 0 && ou[1] == 0 && ou[2] == 0) return coplanar_triangles_meet(t, u);
    for (int i = 0; i < 3; ++i) ot[i] = side(pu, t[i]);
    if (same_strict_sign(ot)) return false;
    return edges_meet(t, u, ot, ou);
  }
  if (shared == 3) return true;
  if (shared == 2) {
    // Only a flat fold overlaps: coplanar and both apexes on one side of the
    // edge. The filter settles bent neighbours; coplanar ones (the quads of
    // walls between equal sections, flat caps) are settled by the sides in
    // a projection that keeps t non-degenerate: opposite sides there mean
    // opposite sides in the plane, if coplanar (u is not degenerate, so q is
    // not on the line). Only a fold in projection needs the exact side.
    Vec3 q = u[3 - us[0] - us[1]];
    const int filtered = side_filtered(pt, q);
    if (filtered == 1 || filtered == -1) return false;
    Vec3 a = t[ts[0]], b = t[ts[1]], p = t[3 - ts[0] - ts[1]];
    int axis = projection_axis(t);
    Vec2 a2 = drop(a, axis), b2 = drop(b, axis);
    if (orient2d(a2, b2, drop(p, axis)) * orient2d(a2, b2, drop(q, axis)) <= 0) return false;
    return side(pt, q) == 0;
  }
  int i = ts[0], j = us[0];
  Vec3 p = t[(i + 1) % 3], q = t[(i + 2) % 3];
  Vec3 r = u[(j + 1) % 3], s = u[(j + 2) % 3];
  int orr = side(pt, r), os = side(pt, s);
  if (orr * os > 0) return false;
  if (orr == 0 && os == 0)
    return segment_meets_triangle(r, s, 0, 0, t) || segment_meets_triangle(p, q, 0, 0, u);
  int op = side(pu, p), oq = side(pu, q);
  if (op * oq > 0) return false;
  return segment_meets_triangle(r, s, orr, os, t) || segment_meets_triangle(p, q, op, oq, u);
}

}  // namespace sdl::detail
