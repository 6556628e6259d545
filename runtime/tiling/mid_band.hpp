// The band that cannot fail: between the rings P of one section and Q of
// the next (simple, pairwise disjoint polygons on parallel planes, outer
// rings counter-clockwise and holes clockwise seen along the normal), P's
// walls rise straight to mid-height, Q's walls come down to it, and at
// mid-height the region inside P but not Q is capped facing up, the region
// inside Q but not P facing down. Every piece is a prism of a simple
// polygon or a face of the planar arrangement of P and Q, so the surface
// is closed, manifold and free of crossings whatever the tiling would do;
// the price is added points: a copy of every ring point at mid-height and
// one point where a ring of P crosses a ring of Q there.
//
// Where a vertex of one side falls exactly on an edge of the other (or two
// edges overlap), Q's copy is shifted sideways by a tiny vector (1e-7 of
// the rings' extent, a few directions tried), so that every meeting is a
// proper crossing decided by exact orient2d; its walls lean by that much.
#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "runtime/geometry/vec.hpp"
#include "runtime/mesh/mesh.hpp"

namespace sdl {

struct MidRing {
  std::vector<std::uint32_t> ids;  // mesh vertex ids of the ring's points, in ring order
};

struct MidBandInput {
  // The frame of the lower plane: origin, in-plane axes, unit normal toward Q.
  Vec3 origin, u, v, normal;
  double lower_height = 0, upper_height = 0;  // dot(point - origin, normal) of each side's plane
  std::vector<MidRing> lower, upper;
};

struct MidBand {
  // New vertices: their positions and the mesh vertex each is a copy of
  // (for its origin); appended by the caller in this order, numbered from
  // `first_new` in the triangles.
  std::vector<Vec3> positions;
  std::vector<std::uint32_t> copy_of;
  std::vector<Triangle> triangles;  // old ids, and first_new + k for new vertex k
  std::size_t crossings = 0;        // points where P and Q cross at mid-height
};

// nullopt when no shift gives a general position, or a mid-height face
// cannot be triangulated (not expected for valid input).
// O((p + q) log + p q) for p, q ring points (the pairs screened by boxes).
std::optional<MidBand> build_mid_band(const MidBandInput& in, std::span<const Vec3> positions, std::uint32_t first_new);

}  // namespace sdl
