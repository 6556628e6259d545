// Exact geometric predicates on double coordinates. A floating-point filter
// answers almost every call; when its error bound cannot decide the sign,
// the determinant is evaluated exactly in rational arithmetic. The sign is
// therefore always the sign of the exact determinant of the given doubles.
#pragma once
#include "runtime/geometry/vec.hpp"

namespace sdl {

// > 0 when a, b, c turn counter-clockwise, < 0 clockwise, 0 when collinear.
int orient2d(Vec2 a, Vec2 b, Vec2 c);
// > 0 when d lies below the plane through a, b, c (a, b, c counter-clockwise
// seen from above), < 0 above, 0 when coplanar. Same convention as Shewchuk's.
int orient3d(Vec3 a, Vec3 b, Vec3 c, Vec3 d);
// > 0 when d lies inside the circle through counter-clockwise a, b, c.
int incircle(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

}  // namespace sdl
