#include "runtime/geometry/box_pairs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sdl {
namespace {

// Boxes of `b` covering more cells than this go to the list of big boxes.
constexpr double kMaxCellsPerBox = 64;
// Up to this many pairs a sweep along x beats any grid.
constexpr std::size_t kSweepPairs = 4096;

bool finite(const Box2& x) {
  return std::isfinite(x.lo.x) && std::isfinite(x.lo.y) && std::isfinite(x.hi.x) && std::isfinite(x.hi.y);
}

// A box's left side and its index, sorted by the first: the sweep reads
// boxes in this order, and keys beside the indices sort without a lookup.
struct Left {
  double x;
  std::uint32_t i;
};

// The sweep's buffers, kept per thread: overlap areas run it on every pair
// of contours, and a fresh allocation each time cost more than the sweep.
struct SweepScratch {
  std::vector<Left> order;
  std::vector<std::uint32_t> hits;
};

// The pairs by a sweep along x: b's boxes sorted by their left sides; a box
// of a meets those that start between its left side less the widest box of
// b and its right side, a few beside it, not all of them. In order of a,
// each box's hits sorted, so the pairs come out sorted; a pair meets by
// Box2::overlaps, so boxes of any shape give what a double loop gives.
void sweep(std::span<const Box2> a, std::span<const Box2> b, std::vector<std::pair<std::uint32_t, std::uint32_t>>& out) {
  thread_local SweepScratch scratch;
  auto& order = scratch.order;
  auto& hits = scratch.hits;
  order.clear();
  double widest = 0;
  for (std::uint32_t j = 0; j < b.size(); ++j)
    if (finite(b[j])) order.push_back({b[j].lo.x, j}), widest = std::max(widest, b[j].hi.x - b[j].lo.x);
  std::sort(order.begin(), order.end(), [](const Left& x, const Left& y) { return x.x < y.x; });
  constexpr double eps = std::numeric_limits<double>::epsilon();
  for (std::uint32_t i = 0; i < a.size(); ++i) {
    const Box2& x = a[i];
    if (!finite(x)) continue;
    // Every box reaching x.lo.x starts at or after this (a margin over the roundings of both widths).
    const double from = x.lo.x - widest - 4 * eps * (std::abs(x.lo.x) + widest);
    auto p = std::lower_bound(order.begin(), order.end(), from, [](const Left& l, double v) { return l.x < v; });
    hits.clear();
    for (; p != order.end() && p->x <= x.hi.x; ++p)
      if (x.overlaps(b[p->i])) hits.push_back(p->i);
    // Usually a handful: by insertion.
    for (std::size_t h = 1; h < hits.size(); ++h)
      for (std::size_t g = h; g > 0 && hits[g] < hits[g - 1]; --g) std::swap(hits[g], hits[g - 1]);
    for (auto j : hits) out.emplace_back(i, j);
  }
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> direct(std::span<const Box2> a, std::span<const Box2> b) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::uint32_t i = 0; i < a.size(); ++i)
    for (std::uint32_t j = 0; j < b.size(); ++j)
      if (finite(a[i]) && finite(b[j]) && a[i].overlaps(b[j])) out.emplace_back(i, j);
  return out;
}

}  // namespace

void overlapping_boxes(std::span<const Box2> a, std::span<const Box2> b,
                       std::vector<std::pair<std::uint32_t, std::uint32_t>>& out) {
  out.clear();
  if (a.size() * b.size() <= kSweepPairs) return sweep(a, b, out);
  out = overlapping_boxes(a, b);
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> overlapping_boxes(std::span<const Box2> a,
                                                                       std::span<const Box2> b) {
  if (a.size() * b.size() <= kSweepPairs) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    sweep(a, b, out);
    return out;
  }
  // The grid over b's bounding box: cells the median extent of the boxes of
  // both sets (b may be all points), and never many more cells than boxes.
  Box2 all{{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()},
           {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}};
  std::vector<double> extents;
  extents.reserve(a.size() + b.size());
  for (const Box2& x : b) {
    if (!finite(x)) continue;
    all.lo.x = std::min(all.lo.x, x.lo.x), all.lo.y = std::min(all.lo.y, x.lo.y);
    all.hi.x = std::max(all.hi.x, x.hi.x), all.hi.y = std::max(all.hi.y, x.hi.y);
    extents.push_back(std::max(x.hi.x - x.lo.x, x.hi.y - x.lo.y));
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  if (extents.empty()) return out;
  for (const Box2& x : a)
    if (finite(x)) extents.push_back(std::max(x.hi.x - x.lo.x, x.hi.y - x.lo.y));
  std::nth_element(extents.begin(), extents.begin() + static_cast<std::ptrdiff_t>(extents.size() / 2), extents.end());
  const double w = all.hi.x - all.lo.x, h = all.hi.y - all.lo.y;
  const double most_cells = 4.0 * static_cast<double>(b.size()) + 16;
  double cell = std::max({extents[extents.size() / 2], std::sqrt(w * h / most_cells), std::max(w, h) / most_cells,
                          std::numeric_limits<double>::min()});
  if (!std::isfinite(cell)) return direct(a, b);
  const auto cells_x = static_cast<std::int64_t>(w / cell) + 1;
  const auto cells_y = static_cast<std::int64_t>(h / cell) + 1;
  auto cell_of = [&](double v, double lo, std::int64_t n) {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((v - lo) / cell)), 0, n - 1);
  };
  // Buckets as one array, counted then filled (no per-cell vectors).
  std::vector<std::uint32_t> big;
  std::vector<std::uint32_t> start(static_cast<std::size_t>(cells_x * cells_y) + 1, 0);
  auto for_cells = [&](const Box2& x, auto&& f) {
    const auto x0 = cell_of(x.lo.x, all.lo.x, cells_x), x1 = cell_of(x.hi.x, all.lo.x, cells_x);
    const auto y0 = cell_of(x.lo.y, all.lo.y, cells_y), y1 = cell_of(x.hi.y, all.lo.y, cells_y);
    for (auto cy = y0; cy <= y1; ++cy)
      for (auto cx = x0; cx <= x1; ++cx) f(static_cast<std::size_t>(cy * cells_x + cx));
  };
  auto is_big = [&](const Box2& x) {
    const double w = (x.hi.x - x.lo.x) / cell + 1, h = (x.hi.y - x.lo.y) / cell + 1;
    return w * h > kMaxCellsPerBox;
  };
  for (std::uint32_t j = 0; j < b.size(); ++j) {
    if (!finite(b[j])) continue;
    if (is_big(b[j])) {
      big.push_back(j);
      continue;
    }
    for_cells(b[j], [&](std::size_t c) { ++start[c + 1]; });
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<std::uint32_t> items(start.back());
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t j = 0; j < b.size(); ++j)
      if (finite(b[j]) && !is_big(b[j])) for_cells(b[j], [&](std::size_t c) { items[fill[c]++] = j; });
  }
  // Each a: the boxes of the cells it covers (clipped to the grid), and the big ones.
  std::vector<std::uint32_t> hits;
  for (std::uint32_t i = 0; i < a.size(); ++i) {
    const Box2& x = a[i];
    if (!finite(x) || !x.overlaps(all)) continue;
    hits.clear();
    for (auto j : big)
      if (x.overlaps(b[j])) hits.push_back(j);
    const Box2 clipped{{std::max(x.lo.x, all.lo.x), std::max(x.lo.y, all.lo.y)},
                       {std::min(x.hi.x, all.hi.x), std::min(x.hi.y, all.hi.y)}};
    const double covered = ((clipped.hi.x - clipped.lo.x) / cell + 1) * ((clipped.hi.y - clipped.lo.y) / cell + 1);
    if (covered > static_cast<double>(b.size())) {  // a box of a over most of the grid: b directly
      for (std::uint32_t j = 0; j < b.size(); ++j)
        if (finite(b[j]) && !is_big(b[j]) && x.overlaps(b[j])) hits.push_back(j);
    } else {
      for_cells(clipped, [&](std::size_t c) {
        for (auto k = start[c]; k < start[c + 1]; ++k)
          if (x.overlaps(b[items[k]])) hits.push_back(items[k]);
      });
    }
    std::sort(hits.begin(), hits.end());
    hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
    for (auto j : hits) out.emplace_back(i, j);
  }
  return out;
}

}  // namespace sdl
