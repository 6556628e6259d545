// Exact intersection tests between closed triangles and segments in 3D, for
// the mesh checker. Every answer is decided by the exact orient3d/orient2d
// signs of the given doubles, so touching counts as meeting. Internal to
// runtime/: the checker and its tests use it.
#pragma once
#include <array>

#include "runtime/mesh/mesh.hpp"
#include "runtime/geometry/vec.hpp"

namespace sdl::detail {

using TrianglePoints = std::array<Vec3, 3>;

// The sign of sdl::orient3d, with a fixed-size integer exact stage that is
// much faster on the exactly coplanar points meshes are full of. O(1).
int orient3d_fast(Vec3 a, Vec3 b, Vec3 c, Vec3 d);

// True when all three 2D projections of the triangle are exactly collinear,
// i.e. the triangle has zero area. O(1).
bool is_collinear(const TrianglePoints& t);

// The closed segment pq meets the closed, non-degenerate triangle t. O(1).
bool segment_meets_triangle(Vec3 p, Vec3 q, const TrianglePoints& t);

// The closed, non-degenerate triangles meet (any common point). O(1).
bool triangles_meet(const TrianglePoints& t, const TrianglePoints& u);

// Two mesh triangles (positions and vertex indices, both non-degenerate)
// intersect other than along the edge or at the vertex whose indices they
// share. A vertex shared by position but not by index is not shared. O(1).
bool triangles_intersect_improperly(const TrianglePoints& t, const Triangle& ti,
                                    const TrianglePoints& u, const Triangle& ui);

// A mesh triangle with its plane computed once, for the checker's many tests
// against the same triangle: side() is then a dot product and an error bound.
// No default member values: arrays of them are filled in parallel.
struct PreparedTriangle {
  TrianglePoints p;
  Vec3 n;             // (p1 - p0) x (p2 - p0), rounded
  double bound;       // Shewchuk's permanent bound per unit of |q - p0|; NaN: no filter
  Triangle v;
};
PreparedTriangle prepare(const TrianglePoints& t, const Triangle& ti);

// The sign of orient3d(t.p[0], t.p[1], t.p[2], q), exactly. O(1).
int side(const PreparedTriangle& t, Vec3 q);

// The same answer as triangles_intersect_improperly on the same triangles,
// faster: the common cases are one to three filtered side() calls. O(1).
bool triangles_intersect_improperly(const PreparedTriangle& t, const PreparedTriangle& u);

}  // namespace sdl::detail
