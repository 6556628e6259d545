#include "runtime/mesh/moving_check.hpp"

#include <algorithm>
#include <limits>

#include "runtime/geometry/tri_intersect.hpp"

namespace sdl {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

Box3 box(const Triangle& t, const std::vector<Vec3>& p) {
  Box3 b;
  for (auto v : t) b.add(p[v]);
  return b;
}

bool degenerate(const Triangle& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; }

std::vector<Box3> swept_boxes(const std::vector<Triangle>& triangles, const std::vector<Vec3>& a,
                              const std::vector<Vec3>& b) {
  std::vector<Box3> boxes(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    boxes[t] = box(triangles[t], a);
    for (auto v : triangles[t]) boxes[t].add(b[v]);
  }
  return boxes;
}

}  // namespace

// Boxes grown by a millionth of a cell: a blended point may round an ulp
// outside its segment.
MovingCheck::MovingCheck(const std::vector<Triangle>& triangles, const std::vector<Vec3>& a,
                         const std::vector<Vec3>& b)
    : tris_(triangles), grid_(swept_boxes(triangles, a, b), 1e-6) {}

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
    grid_.candidates(bm, [&](std::uint32_t u) {
      if (u == m || stamp[u] == m) return true;
      stamp[u] = m;
      if (degenerate(tris_[u]) || !bm.overlaps(box(tris_[u], p))) return true;
      const detail::TrianglePoints tu = points(u);
      if (detail::is_collinear(tu) || !detail::triangles_intersect_improperly(tm, tris_[m], tu, tris_[u])) return true;
      pairs.push_back({std::min(m, u), std::max(m, u)});
      return true;
    });
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

}  // namespace sdl
