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

#include "runtime/geometry/polygon.hpp"

namespace sdl {
namespace {

namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgPolygon = bg::model::polygon<BgPoint, /*clockwise=*/false, /*closed=*/false>;
using BgMulti = bg::model::multi_polygon<BgPolygon>;

// Coordinates relative to `origin`: the overlay's robustness depends on
// magnitudes, and contours often sit far from the origin (DICOM millimetres).
BgPolygon to_bg(std::span<const Vec2> ring, Vec2 origin) {
  BgPolygon p;
  p.outer().reserve(ring.size());
  for (const auto& v : ring) p.outer().emplace_back(v.x - origin.x, v.y - origin.y);
  if (signed_area(ring) < 0) std::reverse(p.outer().begin(), p.outer().end());
  return p;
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
  const Vec2 o = a[0];
  try {
    BgMulti out;
    bg::intersection(to_bg(a, o), to_bg(b, o), out);
    return std::abs(bg::area(out));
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
  try {
    BgMulti out;
    bg::intersection(to_bg(ring, o), to_bg(std::span<const Vec2>(half, 4), o), out);
    for (const auto& poly : out) {
      std::vector<Vec2> r;
      for (const auto& q : poly.outer()) r.push_back({q.x() + o.x, q.y() + o.y});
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
