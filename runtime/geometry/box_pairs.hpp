// Every pair of overlapping boxes between two sets, without testing all
// pairs: for a few thousand pairs or fewer a sweep along x, else a uniform
// grid over the boxes of `b`, cells the median extent of both sets' boxes.
// Near-linear while boxes are of comparable size; a box of `b` that would
// cover more than a few dozen cells goes to a short list tested against
// every box of `a`, so one huge contour (a body outline around its organs)
// costs one pass, not a full grid.
#pragma once
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "runtime/geometry/overlap.hpp"

namespace sdl {

// Pairs (i, j) with a[i] overlapping b[j] (closed boxes: touching counts),
// sorted by i, then j. Boxes with NaN corners overlap nothing.
std::vector<std::pair<std::uint32_t, std::uint32_t>> overlapping_boxes(std::span<const Box2> a,
                                                                       std::span<const Box2> b);
// The same into `out` (cleared first), whose capacity a caller asking again
// and again reuses.
void overlapping_boxes(std::span<const Box2> a, std::span<const Box2> b,
                       std::vector<std::pair<std::uint32_t, std::uint32_t>>& out);

}  // namespace sdl
