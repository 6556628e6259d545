#include "compiler/report/locate.hpp"

#include <span>

namespace sdl {
namespace {

bool holds(SourceRange r, std::uint32_t offset) { return r.span.begin <= offset && offset < r.span.end; }

Vec3 centre(std::span<const Vec3> points) {
  Vec3 sum{0, 0, 0};
  for (Vec3 p : points) sum += p;
  return points.empty() ? sum : (1.0 / static_cast<double>(points.size())) * sum;
}

// The point written last at or before `offset`, else the contour's centre.
Vec3 in_contour(const ir::Contour& c, std::uint32_t offset) {
  std::size_t best = c.points.size();
  for (std::size_t i = 0; i < c.points.size() && i < c.point_offsets.size(); ++i)
    if (c.point_offsets[i] <= offset && (best == c.points.size() || c.point_offsets[i] > c.point_offsets[best]))
      best = i;
  return best < c.points.size() ? c.points[best] : centre(c.points);
}

Vec3 vec(const ast::Point& p) { return {p.x, p.y, p.z}; }

bool holds(Span s, std::uint32_t offset) { return s.begin <= offset && offset < s.end; }

// The same over the syntax tree, for a compile the front end stopped (no IR).
Located locate_in_ast(const ast::File& file, std::uint32_t offset) {
  Located r;
  for (const auto& sec : file.sections) {
    if (!holds(sec.span, offset)) continue;
    std::vector<Vec3> all;
    for (const auto& c : sec.contours) {
      if (holds(c.span, offset) && !c.points.empty()) {
        r.found = true;
        std::vector<Vec3> ps;
        for (const auto& p : c.points) ps.push_back(vec(p));
        r.position = centre(ps);
        for (const auto& p : c.points)
          if (p.span.begin <= offset) r.position = vec(p);
        return r;
      }
      for (const auto& p : c.points) all.push_back(vec(p));
    }
    if (all.empty()) return r;
    r.found = true;
    r.position = centre(all);
    return r;
  }
  return r;
}

}  // namespace

Located locate(const Unit& unit, const Diagnostic& d) {
  Located r;
  if (!d.range.file || d.range.file != unit.source) return r;
  const std::uint32_t offset = d.range.span.begin;
  for (const auto& sec : unit.stack.sections) {
    if (!holds(sec.range, offset)) continue;
    for (const auto& c : sec.contours) {
      if (!holds(c.range, offset) || c.points.empty()) continue;
      r.found = true;
      r.position = in_contour(c, offset);
      r.tube = c.tube;
      return r;
    }
    Vec3 sum{0, 0, 0};
    std::size_t n = 0;
    for (const auto& c : sec.contours)
      for (Vec3 p : c.points) sum += p, ++n;
    if (n == 0) return r;
    r.found = true;
    r.position = (1.0 / static_cast<double>(n)) * sum;
    return r;
  }
  return unit.stack.sections.empty() ? locate_in_ast(unit.ast, offset) : r;
}

}  // namespace sdl
