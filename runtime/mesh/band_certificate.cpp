#include "runtime/mesh/band_certificate.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

namespace sdl {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon() / 2;  // unit roundoff
// Shewchuk's orient2d stage-A bound, rounded up as in runtime/geometry/predicates.cpp:
// it holds for any (a - b)(c - d) - (e - f)(g - h) of doubles, not only for
// an orientation, as long as nothing underflows or overflows.
constexpr double kBound = (3.0 + 17.0 * kEps) * kEps;

bool tiny(double d) { return d != 0 && std::fabs(d) < 1e-150; }

// s * ((a - b)(c - d) - (e - f)(g - h)) > 0, proven in floating point; false
// when the rounding error could hide the sign (or anything overflows).
bool surely_positive(double s, double a, double b, double c, double d, double e, double f, double g, double h) {
  const double ab = a - b, cd = c - d, ef = e - f, gh = g - h;
  if (tiny(ab) || tiny(cd) || tiny(ef) || tiny(gh)) return false;
  const double l = ab * cd, r = ef * gh;
  const double permanent = std::fabs(l) + std::fabs(r);
  if (!(permanent > 1e-250 && permanent < 1e250)) return false;
  return s * (l - r) > kBound * permanent;
}

// The plane coordinates of a point when K (0, 1, 2 = x, y, z) is constant.
template <int K>
double u_of(const Vec3& p) {
  return K == 2 ? p.x : K == 0 ? p.y : p.z;
}
template <int K>
double v_of(const Vec3& p) {
  return K == 2 ? p.y : K == 0 ? p.z : p.x;
}
template <int K>
double k_of(const Vec3& p) {
  return K == 2 ? p.z : K == 0 ? p.x : p.y;
}

template <int K>
bool on_planes(std::span<const Vec3> P, std::span<const Vec3> Q) {
  const double zp = k_of<K>(P[0]), zq = k_of<K>(Q[0]);
  if (zp == zq) return false;
  for (const Vec3& p : P)
    if (k_of<K>(p) != zp) return false;
  for (const Vec3& q : Q)
    if (k_of<K>(q) != zq) return false;
  return true;
}

// The ring winds once around its centre, at height cv, the way s says. With
// every edge turning strictly one way around the centre (sign s), an edge
// that crosses the ray from it along +u crosses that way (up for s > 0), so
// the count of such crossings is the winding number; a point with v == cv
// counts as above the ray.
template <int K>
bool winds_once(std::span<const Vec3> R, double s, double cv) {
  std::size_t up = 0, down = 0;
  for (std::size_t i = 0; i < R.size(); ++i) {
    const double a = v_of<K>(R[i]), b = v_of<K>(R[i + 1 == R.size() ? 0 : i + 1]);
    up += a < cv && cv <= b;
    down += b < cv && cv <= a;
  }
  return (s > 0 ? up : down) == 1;
}

template <int K>
bool certify(std::span<const Vec3> P, std::span<const Vec3> Q, std::span<const Triangle> triangles) {
  const std::size_t m = P.size(), n = Q.size();
  // The centre c(t) = (1-t) c + t d of the slice at t: the rings' centroids.
  double cu = 0, cv = 0, du = 0, dv = 0;
  for (const Vec3& p : P) cu += u_of<K>(p), cv += v_of<K>(p);
  for (const Vec3& q : Q) du += u_of<K>(q), dv += v_of<K>(q);
  cu /= static_cast<double>(m);
  cv /= static_cast<double>(m);
  du /= static_cast<double>(n);
  dv /= static_cast<double>(n);
  // The sign all slice edges must turn with around c: that of the first.
  double s = 0;
  std::size_t p_edges = 0;
  std::uint32_t i = 0, j = 0;  // the span the walk is at
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const Triangle& tri = triangles[t];
    if (tri[0] >= m || tri[2] < m || tri[2] >= m + n) return false;
    if (t == 0) i = tri[0], j = static_cast<std::uint32_t>(tri[2] - m);
    if (tri[0] != i) return false;
    if (tri[1] < m) {  // (P_i, P_i+1, Q_j)
      const std::uint32_t i1 = i + 1 == m ? 0 : i + 1;
      if (tri[1] != i1 || tri[2] - m != j) return false;
      const Vec3 &A = P[i], &A1 = P[i1], &B = Q[j];
      if (s == 0) s = (u_of<K>(A) - cu) * (v_of<K>(A1) - cv) - (v_of<K>(A) - cv) * (u_of<K>(A1) - cu) > 0 ? 1 : -1;
      // cross(A - c, A' - c) and cross(A - A', B - d), see check_tiling.cpp.
      if (!surely_positive(s, u_of<K>(A), cu, v_of<K>(A1), cv, v_of<K>(A), cv, u_of<K>(A1), cu) ||
          !surely_positive(s, u_of<K>(A), u_of<K>(A1), v_of<K>(B), dv, v_of<K>(A), v_of<K>(A1), u_of<K>(B), du))
        return false;
      i = i1;
      ++p_edges;
    } else {  // (P_i, Q_j+1, Q_j)
      const std::uint32_t j1 = j + 1 == n ? 0 : j + 1;
      if (tri[1] - m != j1 || tri[2] - m != j) return false;
      const Vec3 &A = P[i], &B = Q[j], &B1 = Q[j1];
      if (s == 0) s = (u_of<K>(B) - du) * (v_of<K>(B1) - dv) - (v_of<K>(B) - dv) * (u_of<K>(B1) - du) > 0 ? 1 : -1;
      // cross(A - c, B' - B) and cross(B - d, B' - d).
      if (!surely_positive(s, u_of<K>(A), cu, v_of<K>(B1), v_of<K>(B), v_of<K>(A), cv, u_of<K>(B1), u_of<K>(B)) ||
          !surely_positive(s, u_of<K>(B), du, v_of<K>(B1), dv, v_of<K>(B), dv, u_of<K>(B1), du))
        return false;
      j = j1;
    }
  }
  // Back at the first span, having gone once around each ring.
  const Triangle& first = triangles[0];
  if (i != first[0] || j != first[2] - m || p_edges != m) return false;
  return winds_once<K>(P, s, cv) && winds_once<K>(Q, s, dv);
}

}  // namespace

bool band_certified_uncrossed(std::span<const Vec3> P, std::span<const Vec3> Q,
                              std::span<const Triangle> triangles) {
  if (P.size() < 3 || Q.size() < 3 || triangles.size() != P.size() + Q.size()) return false;
  if (on_planes<2>(P, Q)) return certify<2>(P, Q, triangles);
  if (on_planes<0>(P, Q)) return certify<0>(P, Q, triangles);
  if (on_planes<1>(P, Q)) return certify<1>(P, Q, triangles);
  return false;
}

}  // namespace sdl
