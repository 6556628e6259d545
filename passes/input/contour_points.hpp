// The points of a written contour as the compiler uses them: consecutive
// repeats and a repeated closing point dropped (lower-to-ir does the same
// and remembers where each point came from). For passes that read the AST.
#pragma once
#include <vector>

#include "grammar/ast.hpp"
#include "runtime/geometry/vec.hpp"

namespace sdl {

// Appended to `out` (one buffer for many contours, as inference keeps them).
inline void append_effective_points(const ast::Contour& c, std::vector<Vec3>& out) {
  const std::size_t first = out.size();
  for (const auto& p : c.points) {
    Vec3 v{p.x, p.y, p.z};
    if (out.size() == first || !(out.back() == v)) out.push_back(v);
  }
  while (out.size() - first > 1 && out[first] == out.back()) out.pop_back();
}

inline std::vector<Vec3> effective_points(const ast::Contour& c) {
  std::vector<Vec3> pts;
  pts.reserve(c.points.size());
  append_effective_points(c, pts);
  return pts;
}

}  // namespace sdl
