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
}  // namespace detail

// > 0 when a, b, c turn counter-clockwise, < 0 clockwise, 0 when collinear.
// The filter inline (overlap and tiling ask for it millions of times, and a
// call cost three times the filter); its bounds only hold without underflow
// or overflow (no nonzero difference below 1e-150, the permanent 0 or in
// (1e-250, 1e250)), else the exact evaluation decides.
[[gnu::always_inline]] inline int orient2d(Vec2 a, Vec2 b, Vec2 c) {
  constexpr double eps = std::numeric_limits<double>::epsilon() / 2;  // unit roundoff
  const double acx = a.x - c.x, bcy = b.y - c.y, acy = a.y - c.y, bcx = b.x - c.x;
  const double l = acx * bcy, r = acy * bcx;
  const double det = l - r, permanent = std::fabs(l) + std::fabs(r);
  auto tiny = [](double d) { return d != 0 && std::fabs(d) < 1e-150; };
  const bool usable = (permanent == 0 || permanent > 1e-250) && permanent < 1e250;  // false for NaN and inf
  if (usable && !tiny(acx) && !tiny(bcy) && !tiny(acy) && !tiny(bcx)) {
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
