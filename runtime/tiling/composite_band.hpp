// Bands between composite rings. A composite joined at a single bridge
// visits its two bridge points twice; the optimal tiling may then use one
// mesh edge from both visits (a non-manifold edge), typically when both
// sides are such composites (the X-shaped branch). This finds the
// minimum-area tiling in which no directed mesh edge repeats and, where one
// exists, no two triangles cross.
#pragma once
#include <cstdint>
#include <optional>
#include <span>

#include "runtime/tiling/tiling.hpp"

namespace sdl {

// True when two triangles of `t` traverse the same directed mesh edge, with
// local ids mapped to mesh ids through lower (0..m-1) and upper (m..m+n-1).
bool band_repeats_edge(std::span<const std::uint32_t> lower, std::span<const std::uint32_t> upper, const Tiling& t);

// The minimum-area tiling (3D area, input frame) of P and Q, rings whose
// mesh ids are `lower` and `upper`, among those where every pair of repeated
// vertices is spanned at one of its visits only (first or last, four
// variants) and no directed edge repeats; of those, the cheapest whose
// triangles do not cross, else the cheapest. nullopt when none exists.
// Time O(4 m n s) for s = min(n, 64) starts, plus an O(T^2) box screen per
// candidate tried for crossings; with n > 64 it may miss the optimum.
std::optional<Tiling> tile_composite_band(std::span<const Vec3> P, std::span<const Vec3> Q,
                                          std::span<const std::uint32_t> lower, std::span<const std::uint32_t> upper);

}  // namespace sdl
