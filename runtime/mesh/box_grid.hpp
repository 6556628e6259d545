// Boxes in space, found by the box they may meet: a grid of levels, each of
// cells twice the size of the one below (level 0's: the median box's
// extent). A box goes to the first level where it covers at most 8 cells;
// a box too large for every level, or not finite, to a list that every
// query reports. One level alone sent every large box to that list: on the
// fitted vessel tree (114 k long triangles where sections lie far apart)
// each query then read them all. A query looks through each level's cells
// under its box (one search per column: z is a key's lowest field), or
// through the level's boxes when there are fewer of those.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "runtime/geometry/vec.hpp"

namespace sdl {

struct Box3 {
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  void add(Vec3 p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  bool overlaps(const Box3& o) const {
    return lo.x <= o.hi.x && o.lo.x <= hi.x && lo.y <= o.hi.y && o.lo.y <= hi.y && lo.z <= o.hi.z && o.lo.z <= hi.z;
  }
};

class BoxGrid {
 public:
  BoxGrid() = default;
  // Each box is entered grown by `pad` times level 0's cell on every side.
  explicit BoxGrid(const std::vector<Box3>& boxes, double pad = 0);

  // Calls f(i) for every box i whose cells meet q's, and the large ones,
  // some more than once, until f returns false. A superset of the boxes
  // that meet q (grown by the pad): the caller tests.
  template <typename F>
  void candidates(const Box3& q, F&& f) const;

 private:
  struct Cell {
    std::uint64_t key;
    std::uint32_t box;
  };
  struct CellRange {
    std::int64_t x0, x1, y0, y1, z0, z1;
    std::int64_t count() const { return (x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1); }
  };
  static constexpr std::int64_t kMaxCells = 8;  // a box over more goes up a level
  static constexpr int kLevels = 16;             // cells up to 2^15 times level 0's
  static constexpr int kAxisBits = 20;           // per axis in a key; wrapping only adds candidates
  static constexpr std::uint64_t kAxisMask = (1u << kAxisBits) - 1;

  static std::uint64_t key(int level, std::int64_t x, std::int64_t y, std::int64_t z) {
    return static_cast<std::uint64_t>(level) << (3 * kAxisBits) |
           (static_cast<std::uint64_t>(x) & kAxisMask) << (2 * kAxisBits) |
           (static_cast<std::uint64_t>(y) & kAxisMask) << kAxisBits | (static_cast<std::uint64_t>(z) & kAxisMask);
  }
  CellRange cells_of(const Box3& b, int level) const {
    const double cell = std::ldexp(cell_, level);
    auto at = [&](double v, double o) { return static_cast<std::int64_t>((v - o) / cell); };
    return {at(b.lo.x, origin_.x), at(b.hi.x, origin_.x), at(b.lo.y, origin_.y),
            at(b.hi.y, origin_.y), at(b.lo.z, origin_.z), at(b.hi.z, origin_.z)};
  }

  double cell_ = 1;
  Vec3 origin_;
  std::vector<Cell> cells_;                         // sorted by key, whose top bits are the level
  std::vector<std::vector<std::uint32_t>> levels_;  // each level's boxes
  std::vector<std::uint32_t> large_;
};

template <typename F>
void BoxGrid::candidates(const Box3& q, F&& f) const {
  for (auto i : large_)
    if (!f(i)) return;
  for (int level = 0; level < static_cast<int>(levels_.size()); ++level) {
    const auto& members = levels_[level];
    if (members.empty()) continue;
    const auto [x0, x1, y0, y1, z0, z1] = cells_of(q, level);
    const double columns = double(x1 - x0 + 1) * double(y1 - y0 + 1);
    const bool wraps = z1 - z0 >= static_cast<std::int64_t>(kAxisMask) || (z0 & kAxisMask) > (z1 & kAxisMask);
    if (wraps || columns * 32 >= double(members.size())) {
      for (auto i : members)
        if (!f(i)) return;
      continue;
    }
    for (auto x = x0; x <= x1; ++x)
      for (auto y = y0; y <= y1; ++y) {
        const std::uint64_t first = key(level, x, y, z0), last = key(level, x, y, z1);
        auto it = std::lower_bound(cells_.begin(), cells_.end(), first,
                                   [](const Cell& c, std::uint64_t v) { return c.key < v; });
        for (; it != cells_.end() && it->key <= last; ++it)
          if (!f(it->box)) return;
      }
  }
}

}  // namespace sdl
