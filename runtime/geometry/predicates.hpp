// Exact geometric predicates on double coordinates. A floating-point filter
// answers almost every call; when its error bound cannot decide the sign,
// the determinant is evaluated exactly in rational arithmetic. The sign is
// therefore always the sign of the exact determinant of the given doubles.
#pragma once
#include <cmath>
#include <limits>

#include "runtime/geometry/vec.hpp"

namespace sdl {

namespace detail {
// orient2d where the filter cannot decide: in rational arithmetic.
int orient2d_exact(Vec2 a, Vec2 b, Vec2 c);
// The filters' bounds (Shewchuk's stage-A bounds, rounded up) only hold
// without underflow and overflow; outside a safe range go straight to exact.
inline bool filter_usable(double permanent) {
  return std::isfinite(permanent) && (permanent == 0 || permanent > 1e-250) && permanent < 1e250;
}
// A nonzero difference this small could make its products underflow, and
// the filter would read an underflowed product as an exact zero.
inline bool tiny(double d, double limit) { return d != 0 && std::fabs(d) < limit; }
}  // namespace detail

// > 0 when a, b, c turn counter-clockwise, < 0 clockwise, 0 when collinear.
// The filter inline (overlap and tiling ask for it millions of times, and a
// call cost three times the filter); where its bounds may not hold (a
// nonzero difference below 1e-150, detail::filter_usable false) or it
// cannot decide, the exact evaluation does.
[[gnu::always_inline]] inline int orient2d(Vec2 a, Vec2 b, Vec2 c) {
  constexpr double eps = std::numeric_limits<double>::epsilon() / 2;  // unit roundoff
  const double acx = a.x - c.x, bcy = b.y - c.y, acy = a.y - c.y, bcx = b.x - c.x;
  const double l = acx * bcy, r = acy * bcx;
  const double det = l - r, permanent = std::fabs(l) + std::fabs(r);
  using detail::tiny;
  if (detail::filter_usable(permanent) && !tiny(acx, 1e-150) && !tiny(bcy, 1e-150) && !tiny(acy, 1e-150) &&
      !tiny(bcx, 1e-150)) {
    const double bound = (3.0 + 17.0 * eps) * eps * permanent;
    if (det > bound) return 1;
    if (-det > bound) return -1;
    if (permanent == 0) return 0;
  }
  return detail::orient2d_exact(a, b, c);
}
// > 0 when d lies below the plane through a, b, c (a, b, c counter-clockwise
// seen from above), < 0 above, 0 when coplanar. Same convention as Shewchuk's.
int orient3d(Vec3 a, Vec3 b, Vec3 c, Vec3 d);
// > 0 when d lies inside the circle through counter-clockwise a, b, c.
int incircle(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

}  // namespace sdl
