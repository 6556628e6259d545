// Areas of intersection of simple polygons (Boost.Geometry overlay), and
// half-plane clipping. Rings are closed implicitly, either orientation.
#pragma once
#include <algorithm>
#include <span>
#include <vector>

#include "runtime/geometry/vec.hpp"

namespace sdl {

// Area of the intersection of two simple polygons; 0 when they are
// disjoint or when the overlay rejects the input. O((n + m) log(n + m));
// the usual rings (no edge of zero length) take a fast path by edge sums
// over their crossings, O((n + m) log(n + m) + edge pairs side by side)
// (see overlap.cpp).
double intersection_area(std::span<const Vec2> a, std::span<const Vec2> b);
// The same by the general overlay alone, whatever the rings' shape: what the
// convex fast path is tested against.
double overlay_intersection_area(std::span<const Vec2> a, std::span<const Vec2> b);

// The pieces of a simple polygon on the left of the directed line through
// `p` along `dir` (counter-clockwise rings, largest first).
std::vector<std::vector<Vec2>> clip_left(std::span<const Vec2> ring, Vec2 p, Vec2 dir);

// The power of two to scale points by (relative to a point of theirs)
// before a Boost.Geometry overlay, for points spanning `extent`: 1 up to
// 2^23, less beyond, so that the spread is at most 2^23. Boost.Geometry
// 1.74 puts points that spread less than 10^7 on a grid of about 10^7
// integers; wider ones it rounds to integers as they are, and its 64-bit
// determinants of those overflowed from a spread of 10^8 (undefined
// behaviour). A power of two scales both ways exactly.
double overlay_scale(double extent);

struct Box2 {
  Vec2 lo, hi;
  bool overlaps(const Box2& o) const {
    return lo.x <= o.hi.x && o.lo.x <= hi.x && lo.y <= o.hi.y && o.lo.y <= hi.y;
  }
  // The box of both, and the larger of its sides.
  Box2 with(const Box2& o) const {
    return {{std::min(lo.x, o.lo.x), std::min(lo.y, o.lo.y)}, {std::max(hi.x, o.hi.x), std::max(hi.y, o.hi.y)}};
  }
  double spread() const { return std::max(hi.x - lo.x, hi.y - lo.y); }
};
Box2 bounding_box(std::span<const Vec2> ring);

}  // namespace sdl
