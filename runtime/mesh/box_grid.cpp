#include "runtime/mesh/box_grid.hpp"

namespace sdl {

BoxGrid::BoxGrid(const std::vector<Box3>& boxes, double pad) {
  const std::size_t n = boxes.size();
  if (n == 0) return;
  std::vector<double> extent(n);
  Box3 all;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = boxes[i].hi - boxes[i].lo;
    extent[i] = std::max({d.x, d.y, d.z});
    all.add(boxes[i].lo), all.add(boxes[i].hi);
  }
  origin_ = all.lo;
  std::vector<double> sorted = extent;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n / 2), sorted.end());
  cell_ = sorted[n / 2] > 0 && std::isfinite(sorted[n / 2]) ? sorted[n / 2] : 1.0;
  const double grow = pad * cell_;
  levels_.resize(kLevels);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(extent[i])) {
      large_.push_back(static_cast<std::uint32_t>(i));
      continue;
    }
    Box3 bx = boxes[i];
    bx.add(bx.lo - Vec3{grow, grow, grow});
    bx.add(bx.hi + Vec3{grow, grow, grow});
    int level = 0;
    CellRange range = cells_of(bx, 0);
    while (range.count() > kMaxCells && ++level < kLevels) range = cells_of(bx, level);
    if (level == kLevels) {
      large_.push_back(static_cast<std::uint32_t>(i));
      continue;
    }
    levels_[level].push_back(static_cast<std::uint32_t>(i));
    const auto [x0, x1, y0, y1, z0, z1] = range;
    for (auto x = x0; x <= x1; ++x)
      for (auto y = y0; y <= y1; ++y)
        for (auto z = z0; z <= z1; ++z) cells_.push_back({key(level, x, y, z), static_cast<std::uint32_t>(i)});
  }
  std::sort(cells_.begin(), cells_.end(),
            [](const Cell& l, const Cell& r) { return l.key < r.key || (l.key == r.key && l.box < r.box); });
}

}  // namespace sdl
