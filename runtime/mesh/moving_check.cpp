#include "runtime/mesh/moving_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "runtime/geometry/tri_intersect.hpp"

namespace sdl {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr std::int64_t kMaxCells = 64;  // a box over more goes up a level
constexpr int kLevels = 16;             // cells up to 2^15 times level 0's
constexpr int kAxisBits = 20;           // per axis in a key; wrapping only adds candidates
constexpr std::uint64_t kAxisMask = (1u << kAxisBits) - 1;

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

// The grid cells (of size cell, from origin) a box covers.
struct CellRange {
  std::int64_t x0, x1, y0, y1, z0, z1;
  std::int64_t count() const { return (x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1); }
};

CellRange cells_of(const Box3& b, Vec3 origin, double cell) {
  auto at = [&](double v, double o) { return static_cast<std::int64_t>((v - o) / cell); };
  return {at(b.lo.x, origin.x), at(b.hi.x, origin.x), at(b.lo.y, origin.y),
          at(b.hi.y, origin.y), at(b.lo.z, origin.z), at(b.hi.z, origin.z)};
}

Box3 box(const Triangle& t, const std::vector<Vec3>& p) {
  Box3 b;
  for (auto v : t) b.add(p[v]);
  return b;
}

bool degenerate(const Triangle& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; }

std::uint64_t key(int level, std::int64_t x, std::int64_t y, std::int64_t z) {
  return static_cast<std::uint64_t>(level) << (3 * kAxisBits) |
         (static_cast<std::uint64_t>(x) & kAxisMask) << (2 * kAxisBits) |
         (static_cast<std::uint64_t>(y) & kAxisMask) << kAxisBits | (static_cast<std::uint64_t>(z) & kAxisMask);
}

double level_cell(double cell, int level) { return std::ldexp(cell, level); }

}  // namespace

MovingCheck::MovingCheck(const std::vector<Triangle>& triangles, const std::vector<Vec3>& a,
                         const std::vector<Vec3>& b)
    : tris_(triangles) {
  const std::size_t nt = triangles.size();
  std::vector<Box3> boxes(nt);
  std::vector<double> extent(nt);
  Box3 all;
  for (std::size_t t = 0; t < nt; ++t) {
    boxes[t] = box(triangles[t], a);
    for (auto v : triangles[t]) boxes[t].add(b[v]);
    const Vec3 d = boxes[t].hi - boxes[t].lo;
    extent[t] = std::max({d.x, d.y, d.z});
    all.add(boxes[t].lo), all.add(boxes[t].hi);
  }
  if (nt == 0) return;
  origin_ = all.lo;
  std::vector<double> sorted = extent;
  std::nth_element(sorted.begin(), sorted.begin() + nt / 2, sorted.end());
  cell_ = sorted[nt / 2] > 0 && std::isfinite(sorted[nt / 2]) ? sorted[nt / 2] : 1.0;
  const double pad = 1e-6 * cell_;  // a blended point may round an ulp outside its segment
  levels_.resize(kLevels);
  for (std::size_t t = 0; t < nt; ++t) {
    Box3 bx = boxes[t];
    if (!std::isfinite(extent[t])) {
      large_.push_back(static_cast<std::uint32_t>(t));
      continue;
    }
    bx.add(bx.lo - Vec3{pad, pad, pad});
    bx.add(bx.hi + Vec3{pad, pad, pad});
    int level = 0;
    CellRange range = cells_of(bx, origin_, cell_);
    while (range.count() > kMaxCells && ++level < kLevels) range = cells_of(bx, origin_, level_cell(cell_, level));
    if (level == kLevels) {
      large_.push_back(static_cast<std::uint32_t>(t));
      continue;
    }
    levels_[level].push_back(static_cast<std::uint32_t>(t));
    const auto [x0, x1, y0, y1, z0, z1] = range;
    for (auto x = x0; x <= x1; ++x)
      for (auto y = y0; y <= y1; ++y)
        for (auto z = z0; z <= z1; ++z) cells_.push_back({key(level, x, y, z), static_cast<std::uint32_t>(t)});
  }
  std::sort(cells_.begin(), cells_.end(),
            [](const Cell& l, const Cell& r) { return l.key < r.key || (l.key == r.key && l.triangle < r.triangle); });
}

std::vector<std::array<std::uint32_t, 2>> MovingCheck::crossings(const std::vector<Vec3>& p,
                                                                 const std::vector<std::uint32_t>& moved) const {
  std::vector<std::array<std::uint32_t, 2>> pairs;
  std::vector<std::uint32_t> stamp(tris_.size(), kNone);
  auto points = [&](std::uint32_t t) {
    return detail::TrianglePoints{p[tris_[t][0]], p[tris_[t][1]], p[tris_[t][2]]};
  };
  for (const std::uint32_t m : moved) {
    if (degenerate(tris_[m])) continue;
    const detail::TrianglePoints tm = points(m);
    if (detail::is_collinear(tm)) continue;
    const Box3 bm = box(tris_[m], p);
    auto test = [&](std::uint32_t u) {
      if (u == m || stamp[u] == m) return;
      stamp[u] = m;
      if (degenerate(tris_[u]) || !bm.overlaps(box(tris_[u], p))) return;
      const detail::TrianglePoints tu = points(u);
      if (detail::is_collinear(tu) || !detail::triangles_intersect_improperly(tm, tris_[m], tu, tris_[u])) return;
      pairs.push_back({std::min(m, u), std::max(m, u)});
    };
    for (auto u : large_) test(u);
    for (int level = 0; level < kLevels; ++level) {
      const auto& members = levels_[level];
      if (members.empty()) continue;
      const auto [x0, x1, y0, y1, z0, z1] = cells_of(bm, origin_, level_cell(cell_, level));
      // One search per column of cells (z is the key's lowest field, so a
      // column's cells are one run), unless the level has fewer triangles.
      const double columns = double(x1 - x0 + 1) * double(y1 - y0 + 1);
      const bool wraps = z1 - z0 >= static_cast<std::int64_t>(kAxisMask) || (z0 & kAxisMask) > (z1 & kAxisMask);
      if (wraps || columns * 32 >= double(members.size())) {
        for (auto u : members) test(u);
        continue;
      }
      for (auto x = x0; x <= x1; ++x)
        for (auto y = y0; y <= y1; ++y) {
          const std::uint64_t first = key(level, x, y, z0), last = key(level, x, y, z1);
          auto it = std::lower_bound(cells_.begin(), cells_.end(), first,
                                     [](const Cell& c, std::uint64_t v) { return c.key < v; });
          for (; it != cells_.end() && it->key <= last; ++it) test(it->triangle);
        }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

}  // namespace sdl
