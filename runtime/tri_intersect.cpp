#include "runtime/tri_intersect.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "runtime/predicates.hpp"

namespace sdl::detail {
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

// op, oq: orient3d of p and q against t's plane.
bool segment_meets_triangle(Vec3 p, Vec3 q, int op, int oq, const TrianglePoints& t) {
  if (op == 0 && oq == 0) return coplanar_segment_meets_triangle(p, q, t);
  if (op * oq > 0) return false;
  // The line pq crosses the plane inside pq; it meets the closed triangle
  // exactly when it passes on no strictly opposite sides of two edges.
  return !mixed(orient3d(p, q, t[0], t[1]), orient3d(p, q, t[1], t[2]),
                orient3d(p, q, t[2], t[0]));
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

bool segment_meets_triangle(Vec3 p, Vec3 q, const TrianglePoints& t) {
  return segment_meets_triangle(p, q, orient3d(t[0], t[1], t[2], p),
                                orient3d(t[0], t[1], t[2], q), t);
}

bool triangles_meet(const TrianglePoints& t, const TrianglePoints& u) {
  int ou[3], ot[3];
  for (int i = 0; i < 3; ++i) ou[i] = orient3d(t[0], t[1], t[2], u[i]);
  if (same_strict_sign(ou)) return false;
  for (int i = 0; i < 3; ++i) ot[i] = orient3d(u[0], u[1], u[2], t[i]);
  if (same_strict_sign(ot)) return false;
  // A common point is on the boundary of the (convex) intersection, hence
  // on an edge of one triangle lying in the other.
  for (int i = 0; i < 3; ++i) {
    int j = (i + 1) % 3;
    if (segment_meets_triangle(u[i], u[j], ou[i], ou[j], t)) return true;
    if (segment_meets_triangle(t[i], t[j], ot[i], ot[j], u)) return true;
  }
  return false;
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
    Vec3 a = t[ts[0]], b = t[ts[1]];
    Vec3 p = t[3 - ts[0] - ts[1]], q = u[3 - us[0] - us[1]];
    if (orient3d(a, b, p, q) != 0) return false;
    int axis = projection_axis(t);
    Vec2 a2 = drop(a, axis), b2 = drop(b, axis);
    return orient2d(a2, b2, drop(p, axis)) * orient2d(a2, b2, drop(q, axis)) > 0;
  }
  // One shared vertex v. The intersection is convex and contains v; if it holds
  // another point x, the ray from v through x leaves one triangle first, on its
  // edge opposite v, at a point inside the other. So test the opposite edges.
  int i = ts[0], j = us[0];
  Vec3 p = t[(i + 1) % 3], q = t[(i + 2) % 3];
  Vec3 r = u[(j + 1) % 3], s = u[(j + 2) % 3];
  int orr = orient3d(t[0], t[1], t[2], r), os = orient3d(t[0], t[1], t[2], s);
  if (orr * os > 0) return false;  // u touches t's plane only at v
  int op = orient3d(u[0], u[1], u[2], p), oq = orient3d(u[0], u[1], u[2], q);
  if (op * oq > 0) return false;
  return segment_meets_triangle(r, s, orr, os, t) || segment_meets_triangle(p, q, op, oq, u);
}

}  // namespace sdl::detail
