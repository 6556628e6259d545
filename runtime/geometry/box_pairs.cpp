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
  std::vector<Left> order_a, order_b;
  std::vector<std::uint32_t> open_a, open_b;
};

// The pairs by a sweep along x over both sets sorted by their left sides:
// a box meets the few boxes of the other set beside it, not all of them.
// A box closes once the sweep has passed its right side; a pair meets by
// Box2::overlaps, so boxes of any shape give what a double loop gives.
void sweep(std::span<const Box2> a, std::span<const Box2> b, std::vector<std::pair<std::uint32_t, std::uint32_t>>& out) {
  thread_local SweepScratch scratch;
  SweepScratch& s = scratch;
  auto by_left = [](std::span<const Box2> boxes, std::vector<Left>& order) {
    order.clear();
    for (std::uint32_t i = 0; i < boxes.size(); ++i)
      if (finite(boxes[i])) order.push_back({boxes[i].lo.x, i});
    std::sort(order.begin(), order.end(), [](const Left& x, const Left& y) { return x.x < y.x; });
  };
  by_left(a, s.order_a);
  by_left(b, s.order_b);
  // Boxes begun and not yet known to end left of the sweep, as plain arrays:
  // with vectors every pair written would reload their ends.
  s.open_a.resize(s.order_a.size());
  s.open_b.resize(s.order_b.size());
  std::uint32_t* const open_a = s.open_a.data();
  std::uint32_t* const open_b = s.open_b.data();
  std::size_t na = 0, nb = 0;
  // The box `x` meets the open boxes of the other set; those ending before it close.
  auto meet = [](const Box2& x, std::span<const Box2> other, std::uint32_t* open, std::size_t& count, auto&& hit) {
    for (std::size_t k = 0; k < count;) {
      const Box2& y = other[open[k]];
      if (y.hi.x < x.lo.x) {
        open[k] = open[--count];
        continue;
      }
      if (x.overlaps(y)) hit(open[k]);
      ++k;
    }
  };
  const Left *pa = s.order_a.data(), *const ea = pa + s.order_a.size();
  const Left *pb = s.order_b.data(), *const eb = pb + s.order_b.size();
  while (pa != ea || pb != eb) {
    if (pb == eb || (pa != ea && pa->x <= pb->x)) {
      const std::uint32_t i = (pa++)->i;
      meet(a[i], b, open_b, nb, [&](std::uint32_t j) { out.emplace_back(i, j); });
      open_a[na++] = i;
    } else {
      const std::uint32_t j = (pb++)->i;
      meet(b[j], a, open_a, na, [&](std::uint32_t i) { out.emplace_back(i, j); });
      open_b[nb++] = j;
    }
  }
  std::sort(out.begin(), out.end());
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
