// Planar polygon geometry for contours: area, orientation, simplicity,
// containment, and the least-squares plane of a point set. A polygon is a
// closed ring of points with the closing edge implied (no repeated first point).
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "runtime/ir.hpp"
#include "runtime/geometry/vec.hpp"

namespace sdl {

// Signed area, positive when counter-clockwise. O(n).
double signed_area(std::span<const Vec2> ring);

// Least-squares plane through the points (principal axes of the point
// cloud). `max_deviation` is the largest |distance| of a point from it.
struct PlaneFit {
  ir::Plane plane;
  double max_deviation = 0;
  double rms_deviation = 0;
  double extent = 0;  // diameter of the points' bounding box, for relative tolerances
};
PlaneFit fit_plane(std::span<const Vec3> points);

// Projects points onto the plane's (u, v) basis.
std::vector<Vec2> project(const ir::Plane& plane, std::span<const Vec3> points);

// Two edges of a ring that cross or touch (edge i joins point i to i+1 mod n;
// adjacent edges meeting only at their shared point do not count).
struct EdgeCrossing {
  std::uint32_t edge_a = 0;
  std::uint32_t edge_b = 0;  // edge_a < edge_b
  Vec2 where;                // a point of the intersection
};
// Every crossing, up to max_reports (0 = no limit). O((n + k) log n) expected.
std::vector<EdgeCrossing> find_self_intersections(std::span<const Vec2> ring,
                                                  std::size_t max_reports = 16);

// Crossings between the edges of two different rings (max_reports as above).
std::vector<EdgeCrossing> find_crossings(std::span<const Vec2> a, std::span<const Vec2> b,
                                         std::size_t max_reports = 16);

// 1 inside, 0 on the boundary, -1 outside (exact predicates).
int point_in_polygon(Vec2 p, std::span<const Vec2> ring);

// True when every point of `inner` lies inside `outer` (rings that do not cross).
bool ring_inside(std::span<const Vec2> inner, std::span<const Vec2> outer);

}  // namespace sdl
