// Re-checking a mesh whose points move, for fit-surface's blending rounds:
// every vertex stays on the segment between two known positions (its
// fitted and its flat one), so each triangle stays in the box of both its
// corners' positions, and one grid of those boxes, built once, finds every
// triangle a moved one can meet. A pair of triangles neither of which moved
// since a check that found them apart is still apart; so after a full check
// only pairs with a moved triangle need the exact test, and a round costs
// the moved triangles' neighbourhoods, not the mesh. The last word stays
// with check_mesh on the result.
//
// The grid has levels, each of cells twice the size of the one below: a
// triangle goes to the first level where its box covers at most 64 cells.
// One level only (as before) sent every larger box to a list tested
// against each moved triangle: on the vessel tree's fitted mesh (10.8 M
// triangles, 114 k long ones where sections are far apart) a round took
// hours. A moved triangle looks through each level's cells under its box,
// or through the level's triangles when there are fewer of those.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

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
  struct Cell {
    std::uint64_t key;
    std::uint32_t triangle;
  };
  const std::vector<Triangle>& tris_;
  double cell_ = 1;  // at level 0
  Vec3 origin_;
  std::vector<Cell> cells_;  // sorted by key, whose top bits are the level
  std::vector<std::vector<std::uint32_t>> levels_;  // each level's triangles
  std::vector<std::uint32_t> large_;  // boxes too large (or not finite) for any level: tested with every moved one
};

}  // namespace sdl
