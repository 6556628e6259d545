// normalize: gives the IR the orientation every later pass assumes. Fits each
// section's least-squares plane, decides which way the stack runs (`up`, from
// the first section toward the last), turns every plane's normal toward `up`
// and every contour counter-clockwise in its plane's (u, v) projection, and
// lays out one mesh vertex per data point. Either input orientation is
// accepted; tiling and caps then face outward without case analysis.
// Nesting is found by containment in the plane; a hole (odd depth) is then
// turned clockwise, so the tiler's "outward" for it is into the hole.
#include <algorithm>
#include <span>

#include "passes/pass.hpp"
#include "runtime/first_touch.hpp"
#include "runtime/parallel.hpp"
#include "runtime/geometry/box_pairs.hpp"
#include "runtime/geometry/polygon.hpp"

namespace sdl {
namespace {

void reverse_contour(ir::Contour& c, std::vector<ir::Bridge>& bridges, std::uint32_t index) {
  std::reverse(c.points.begin(), c.points.end());
  std::reverse(c.file_index.begin(), c.file_index.end());
  std::reverse(c.point_offsets.begin(), c.point_offsets.end());
  c.reversed = !c.reversed;
  auto n = static_cast<std::uint32_t>(c.points.size());
  for (auto& b : bridges) {
    if (!b.has_points) continue;
    if (b.a == index) b.a_point = n - 1 - b.a_point;
    if (b.b == index) b.b_point = n - 1 - b.b_point;
  }
}

// Nesting depth by containment (even/odd: odd depth is a hole); the parent
// is the innermost enclosing contour. Only pairs whose boxes nest are tested
// (an enclosed ring's box lies in its encloser's), found by a grid.
void assign_nesting(ir::Section& sec, const std::vector<std::vector<Vec2>>& rings) {
  const auto n = sec.contours.size();
  std::vector<double> area(n);
  std::vector<Box2> boxes(n);
  for (std::size_t i = 0; i < n; ++i) area[i] = signed_area(rings[i]), boxes[i] = bounding_box(rings[i]);
  for (auto& c : sec.contours) c.depth = 0, c.parent = -1;
  auto within = [](const Box2& in, const Box2& out) {
    return out.lo.x <= in.lo.x && out.lo.y <= in.lo.y && in.hi.x <= out.hi.x && in.hi.y <= out.hi.y;
  };
  for (auto [i, j] : overlapping_boxes(boxes, boxes)) {
    if (i == j || area[j] <= area[i] || !within(boxes[i], boxes[j]) || !ring_inside(rings[i], rings[j])) continue;
    auto& c = sec.contours[i];
    ++c.depth;
    if (c.parent < 0 || area[j] < area[static_cast<std::size_t>(c.parent)]) c.parent = static_cast<int>(j);
  }
}

// signed_area(project(pl, points)) without the projected copy: the same
// projections and sums, in the same order.
double projected_area(const ir::Plane& pl, std::span<const Vec3> points) {
  const std::size_t n = points.size();
  if (n < 3) return 0;
  const Vec2 o = pl.project(points[0]);
  double twice = 0;
  Vec2 a = pl.project(points[1]);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Vec2 b = pl.project(points[i + 1]);
    twice += cross(a - o, b - o);
    a = b;
  }
  return 0.5 * twice;
}

}  // namespace

// Sections are independent but for `up` and the vertex numbering: planes,
// orientation, nesting and the section's vertices are done on worker threads.
void run_normalize(Unit& unit, const CompileOptions& options, DiagnosticEngine&) {
  ir::Stack& stack = unit.stack;
  const std::size_t n = stack.sections.size();
  const unsigned threads = threads_for(n, 64, options.threads);
  // Vertices are numbered in section order now and filled per section by
  // the workers once the section's contours face their way: the same mesh as
  // adding them one by one. The mesh's arrays (tens of MB) are first touched
  // by all the workers (runtime/first_touch.hpp).
  std::size_t points = 0;
  for (auto& sec : stack.sections)
    for (auto& c : sec.contours) {
      c.first_vertex = static_cast<std::uint32_t>(points);
      points += c.points.size();
    }
  Mesh& mesh = stack.mesh;
  mesh = Mesh{};
  resize_touched(mesh.positions, points, threads);
  resize_touched(mesh.origins, points, threads);
  resize_touched(mesh.added, points, threads);
  parallel_for(n, threads, [&](std::size_t k) {
    auto& sec = stack.sections[k];
    // Check fitted the same points (lowering keeps the effective ones, in order).
    if (k < unit.section_planes.size() && unit.section_planes[k]) {
      sec.plane = *unit.section_planes[k];
      return;
    }
    if (sec.contours.size() == 1) {  // its points as they are, not a copy
      if (!sec.contours[0].points.empty()) sec.plane = fit_plane(sec.contours[0].points).plane;
      return;
    }
    std::vector<Vec3> all;
    for (const auto& c : sec.contours) all.insert(all.end(), c.points.begin(), c.points.end());
    if (!all.empty()) sec.plane = fit_plane(all).plane;
  });
  // A fitted plane's origin is the centroid of its points.
  std::vector<Vec3> centroids;
  for (const auto& sec : stack.sections)
    if (std::any_of(sec.contours.begin(), sec.contours.end(), [](const ir::Contour& c) { return !c.points.empty(); }))
      centroids.push_back(sec.plane.origin);
  Vec3 up{0, 0, 1};
  if (centroids.size() >= 2 && norm(centroids.back() - centroids.front()) > 0) {
    up = normalized(centroids.back() - centroids.front());
  } else {
    for (const auto& sec : stack.sections)
      if (!sec.contours.empty()) {
        up = sec.plane.normal;
        break;
      }
  }
  stack.up = up;
  parallel_for(n, threads, [&](std::size_t k) {
    auto& sec = stack.sections[k];
    auto& pl = sec.plane;
    if (dot(pl.normal, up) < 0) {
      pl.normal = -pl.normal;
      std::swap(pl.u, pl.v);  // keeps cross(u, v) == normal
    }
    if (sec.contours.size() == 1) {  // counter-clockwise, and nothing to nest in
      auto& c = sec.contours[0];
      if (projected_area(pl, c.points) < 0) reverse_contour(c, sec.bridges, 0);
      c.depth = 0;
      c.parent = -1;
    } else {
      std::vector<std::vector<Vec2>> rings;
      for (std::uint32_t i = 0; i < sec.contours.size(); ++i) {
        auto& c = sec.contours[i];
        rings.push_back(project(pl, c.points));
        if (signed_area(rings.back()) < 0) {
          reverse_contour(c, sec.bridges, i);
          std::reverse(rings.back().begin(), rings.back().end());
        }
      }
      assign_nesting(sec, rings);
    }
    for (std::uint32_t i = 0; i < sec.contours.size(); ++i) {
      auto& c = sec.contours[i];
      if (c.depth % 2 == 1) reverse_contour(c, sec.bridges, i);
      for (std::size_t j = 0; j < c.points.size(); ++j) {
        mesh.positions[c.first_vertex + j] = c.points[j];
        mesh.origins[c.first_vertex + j] = VertexOrigin{static_cast<std::uint32_t>(k), i, c.file_index[j]};
      }
    }
  });
}

}  // namespace sdl
