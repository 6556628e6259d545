// The points of a written contour as the compiler uses them: consecutive
// repeats and a repeated closing point dropped (lower-to-ir does the same
// and remembers where each point came from). For passes that read the AST.
#pragma once
#include <vector>

#include "grammar/ast.hpp"
#include "runtime/geometry/vec.hpp"

namespace sdl {

inline std::vector<Vec3> effective_points(const ast::Contour& c) {
  std::vector<Vec3> pts;
  pts.reserve(c.points.size());
  for (const auto& p : c.points) {
    Vec3 v{p.x, p.y, p.z};
    if (pts.empty() || !(pts.back() == v)) pts.push_back(v);
  }
  while (pts.size() > 1 && pts.front() == pts.back()) pts.pop_back();
  return pts;
}

}  // namespace sdl
