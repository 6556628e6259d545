// A linear-time proof that a tiled band does not cross itself, for bands
// between two rings in distinct planes of constant x, y or z. check-tiling
// tries it before its exact sweep; see passes/surface/check_tiling.cpp for the
// argument. It may fail to prove a band that does not cross (then the sweep
// decides), but never accepts one that does.
#pragma once
#include <span>

#include "runtime/mesh/mesh.hpp"
#include "runtime/geometry/vec.hpp"

namespace sdl {

// True only when no two triangles of the band meet other than at the vertex
// or along the edge they share. P (m points) and Q (n points) are the rings,
// triangles use local ids as in Tiling (0..m-1 in P, m..m+n-1 in Q) and must
// be a tiling as tile_contours makes it: m + n triangles (P_i, P_i+1, Q_j)
// or (P_i, Q_j+1, Q_j), each starting at the span the one before ended at.
// Holds when every P point has one coordinate equal to that of every other
// P point, every Q point the same coordinate with one other value, and every
// slice of the band between the planes is star-shaped around the point
// that moves from the centroid of P to that of Q (checked in floating point
// with an error bound; when in doubt, false).
// O(m + n), no allocation.
bool band_certified_uncrossed(std::span<const Vec3> P, std::span<const Vec3> Q,
                              std::span<const Triangle> triangles);

}  // namespace sdl
