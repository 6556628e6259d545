// Subdivision surfaces on the mesh IR: one level splits every triangle into
// four through its edge midpoints, then places the points by a scheme.
// - Butterfly: interpolating. Old vertices stay bit for bit where they are;
//   a new edge point is the 8-point butterfly (1/2, 1/8, -1/16) between two
//   regular or crease vertices, and Zorin, Schröder & Sweldens' modified
//   rule (3/4 on the vertex, s_j on its ring) where one end is an interior
//   vertex of valence other than 6 (both such ends: the average).
// - Loop: approximating (Loop 1987, Warren's beta is not used: Loop's own).
// Creases: an edge whose two triangles lie in different patches, or on the
// boundary, is a crease. Butterfly uses the 4-point rule along the crease
// polyline; Loop the 1/2 midpoint and the 1/8-3/4-1/8 vertex rule, a crease
// vertex with other than two crease edges staying fixed. Across a crease a
// stencil sees no vertex of the other side: a missing wing is the
// reflection of the stencil's own vertex (a + c - b), so a patch in a plane
// (a flat cap) stays in it. Patch 0 is the smooth surface; any other patch
// is flat (a cap): butterfly subdivides it, rim included, linearly, since a
// stencil across its long thin triangles, or a 4-point rim bending inward,
// would cross its other points.
// keep_layers: a new point moves from its linear position l only within
// l's plane normal to `up`, along the surface's normal there, as far as the
// tangent plane at the scheme's point (its height snapped exactly when `up`
// is a coordinate axis): the fitted displacement without its vertical part
// and without the sideways wiggle stencils have on slivers, which inside a
// plane would fold the contour. A stack of sections then stays layered
// (every vertex on a section plane or a plane between), which the checker
// proves free of self-intersections in linear time.
#pragma once
#include <cstdint>
#include <vector>

#include "runtime/mesh/mesh.hpp"

namespace sdl {

// Linear: midpoints, nothing moves (where the fitted points are blended back to).
enum class SubdivisionScheme : std::uint8_t { Butterfly, Loop, Linear };

struct SubdivisionOptions {
  SubdivisionScheme scheme = SubdivisionScheme::Butterfly;
  bool keep_layers = false;
  Vec3 up{0, 0, 1};
  unsigned threads = 0;  // 0 = all cores; the result is the same for any count
};

// A mesh being subdivided, with what the schemes read per element.
struct SubdivisionSurface {
  Mesh mesh;
  std::vector<std::uint32_t> patch;  // per triangle: creases between different patches; > 0 flat
  std::vector<std::uint8_t> free;    // per triangle: 1 = exempt from keep_layers (canyon floors, smooth caps)
};

SubdivisionSurface start_surface(Mesh mesh, std::vector<std::uint32_t> patch, std::vector<std::uint8_t> free);

// One level. Vertex ids of `in` are kept (new vertices after them, flagged
// added, with the origin of their edge's first end; for Loop the old ones
// move and are flagged added too); triangle i becomes 4i..4i+3, same
// orientation and origin. Requires edge-manifold, consistently oriented
// input (the checked flat mesh); O(V + F).
SubdivisionSurface subdivide(const SubdivisionSurface& in, const SubdivisionOptions& options);
// The same from a mesh and its per-triangle patch and free flags, not copied.
SubdivisionSurface subdivide(const Mesh& mesh, const std::vector<std::uint32_t>& patch,
                             const std::vector<std::uint8_t>& free, const SubdivisionOptions& options);

// Unit vertex normals for shading. Loop: the limit surface's, from Loop's
// tangent masks (t1 = sum cos(2 pi j/k) v_j, t2 = sum sin(2 pi j/k) v_j) at
// interior vertices. Butterfly has no closed-form limit normal at
// extraordinary vertices; it, crease vertices and boundary vertices get the
// area-weighted normal of the final mesh's triangles.
std::vector<Vec3> limit_normals(const SubdivisionSurface& s, SubdivisionScheme scheme);

// Area-weighted unit vertex normals ((0, 0, 1) where the fan has no area).
std::vector<Vec3> area_weighted_normals(const Mesh& mesh);

}  // namespace sdl
