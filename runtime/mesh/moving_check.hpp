// Re-checking a mesh whose points move, for fit-surface's blending rounds:
// every vertex stays on the segment between two known positions (its
// fitted and its flat one), so each triangle stays in the box of both its
// corners' positions, and one grid of those boxes, built once, finds every
// triangle a moved one can meet. A pair of triangles neither of which moved
// since a check that found them apart is still apart; so after a full check
// only pairs with a moved triangle need the exact test, and a round costs
// the moved triangles' neighbourhoods, not the mesh. The last word stays
// with check_mesh on the result.
// The boxes are found in a BoxGrid (runtime/mesh/box_grid.hpp).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "runtime/mesh/box_grid.hpp"
#include "runtime/mesh/mesh.hpp"

namespace sdl {

class MovingCheck {
 public:
  // Every position of vertex v in later calls lies between a[v] and b[v]. O(F log F).
  MovingCheck(const std::vector<Triangle>& triangles, const std::vector<Vec3>& a, const std::vector<Vec3>& b);
  // Pairs {i, j}, i < j, sorted, of non-degenerate triangles at `positions`,
  // one of them in `moved`, that intersect other than in their shared
  // vertices (the checker's exact test). O(moved x neighbours).
  std::vector<std::array<std::uint32_t, 2>> crossings(const std::vector<Vec3>& positions,
                                                      const std::vector<std::uint32_t>& moved) const;

 private:
  const std::vector<Triangle>& tris_;
  BoxGrid grid_;  // the triangles' boxes over both positions
};

}  // namespace sdl
