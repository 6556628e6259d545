// tile-contours: the band of triangles between each link's two rings, by the
// optimal toroidal-graph tiling (runtime/tiling/tiling.hpp). A side with one contour
// is that contour; a side with several is the composite ring lower-branches
// built (a link whose composite could not be built is skipped: that pass
// reported why). Section pairs are independent, so links are tiled on
// worker threads and appended in link order: the output does not depend on
// the thread count. Adds triangles only, never vertices.
#include <algorithm>
#include <atomic>
#include <cassert>
#include <optional>
#include <vector>

#include "passes/pass.hpp"
#include "runtime/first_touch.hpp"
#include "runtime/parallel.hpp"
#include "runtime/tiling/composite_band.hpp"

namespace sdl {
namespace {

// More than triangulate-canyons and cap-ends will append: a canyon gets
// fewer triangles than its points, each capped side (top, bottom) of a
// section fewer than twice its points plus four per contour (a ring is in at
// most two faces: its own and its parent's).
std::size_t later_triangles(const ir::Stack& s) {
  std::size_t total = 0;
  for (const ir::Canyon& c : s.canyons) total += c.ring.size();
  std::vector<std::size_t> up(s.sections.size()), down(s.sections.size());
  for (const ir::Link& l : s.links)
    if (l.lower_section + 1 < s.sections.size()) {
      up[l.lower_section] += l.lower.size();
      down[l.lower_section + 1] += l.upper.size();
    }
  for (std::size_t k = 0; k < s.sections.size(); ++k) {
    const auto& contours = s.sections[k].contours;
    std::size_t points = 0;
    for (const ir::Contour& c : contours) points += c.points.size() + 2;
    total += (up[k] < contours.size()) * 2 * points + (down[k] < contours.size()) * 2 * points;
  }
  return total;
}

// How many triangles tile_contours gives rings of m and n points (see
// runtime/tiling/tiling.hpp): what each band's slot in the mesh is sized by.
std::size_t band_triangles(std::size_t m, std::size_t n) {
  if (m == 0 || n == 0) return 0;
  return m == 1 ? n : n == 1 ? m : m + n;
}

std::size_t side_size(const ir::Stack& s, const ir::Link& link, bool upper) {
  const std::vector<std::uint32_t>& group = upper ? link.upper : link.lower;
  if (group.size() != 1) return (upper ? link.upper_ring : link.lower_ring).size();
  return s.sections[link.lower_section + (upper ? 1 : 0)].contours[group[0]].points.size();
}

}  // namespace

// Each band's slot is known before it is tiled, so the workers write the
// triangles straight into the mesh: no band's tiling outlives its placing
// (all of them held at once were as large as the mesh's triangles).
void run_tile_contours(Unit& unit, const CompileOptions& options, DiagnosticEngine&) {
  ir::Stack& stack = unit.stack;
  Mesh& mesh = stack.mesh;
  std::vector<std::size_t> work;  // links with both rings
  std::vector<std::size_t> at{mesh.triangles.size()};
  for (std::size_t i = 0; i < stack.links.size(); ++i) {
    const ir::Link& link = stack.links[i];
    assert(link.lower_section + 1 < stack.sections.size());
    const std::size_t m = side_size(stack, link, false), n = side_size(stack, link, true);
    if (m == 0 || n == 0) continue;
    work.push_back(i);
    at.push_back(at.back() + band_triangles(m, n));
  }
  if (work.empty()) return;

  // Room for the later passes too: growing past the bands would copy them all.
  const std::size_t bands = at.back() - at.front(), total = bands + later_triangles(stack);
  mesh.triangles.reserve(mesh.triangles.size() + total);
  mesh.triangle_origins.reserve(mesh.triangle_origins.size() + total);
  resize_touched(mesh.triangles, at.back(), options.threads);
  resize_touched(mesh.triangle_origins, at.back(), options.threads);
  // A tiling of another size than its slot (none is known) waits here.
  std::vector<std::optional<Tiling>> odd(work.size());
  std::atomic<bool> any_odd{false};
  auto place = [&](std::size_t w, const std::vector<std::uint32_t>& lo, const std::vector<std::uint32_t>& hi,
                   const Tiling& tiling, std::size_t i) {
    const ir::Link& link = stack.links[work[w]];
    const auto m = static_cast<std::uint32_t>(lo.size());
    const TriangleOrigin origin{TrianglePass::Tile, link.tube, link.lower_section};
    for (const Triangle& t : tiling.triangles) {
      Triangle g;
      for (int e = 0; e < 3; ++e) g[e] = t[e] < m ? lo[t[e]] : hi[t[e] - m];
      mesh.triangles[i] = g;
      mesh.triangle_origins[i++] = origin;
    }
  };
  auto tile = [&](std::size_t w) {
    const ir::Link& link = stack.links[work[w]];
    const std::vector<std::uint32_t> lower = ir::side_ring(stack, link, false), upper = ir::side_ring(stack, link, true);
    std::vector<Vec3> P, Q;
    P.reserve(lower.size());
    Q.reserve(upper.size());
    for (auto v : lower) P.push_back(mesh.positions[v]);
    for (auto v : upper) Q.push_back(mesh.positions[v]);
    Tiling tiling = tile_contours(P, Q, options.tiling);
    // A composite joined at a single bridge visits vertices twice: keep the band manifold there.
    if ((link.lower.size() > 1 || link.upper.size() > 1) && band_repeats_edge(lower, upper, tiling))
      if (auto fixed = tile_composite_band(P, Q, lower, upper)) tiling = std::move(*fixed);
    if (tiling.triangles.size() == at[w + 1] - at[w]) {
      place(w, lower, upper, tiling, at[w]);
    } else {
      odd[w] = std::move(tiling);
      any_odd.store(true, std::memory_order_relaxed);
    }
  };
  parallel_for(work.size(), options.threads, tile);
  if (!any_odd.load()) return;

  // Slots by the true sizes: the placed bands move, the odd ones go in.
  const std::vector<Triangle> placed(mesh.triangles.begin() + static_cast<std::ptrdiff_t>(at.front()), mesh.triangles.end());
  std::vector<std::size_t> real{at.front()};
  for (std::size_t w = 0; w < work.size(); ++w)
    real.push_back(real.back() + (odd[w] ? odd[w]->triangles.size() : at[w + 1] - at[w]));
  mesh.triangles.resize(real.back());
  mesh.triangle_origins.resize(real.back());
  for (std::size_t w = work.size(); w-- > 0;) {
    const ir::Link& link = stack.links[work[w]];
    if (odd[w]) {
      place(w, ir::side_ring(stack, link, false), ir::side_ring(stack, link, true), *odd[w], real[w]);
      continue;
    }
    const TriangleOrigin origin{TrianglePass::Tile, link.tube, link.lower_section};
    for (std::size_t k = 0; k < at[w + 1] - at[w]; ++k) {
      mesh.triangles[real[w] + k] = placed[at[w] - at.front() + k];
      mesh.triangle_origins[real[w] + k] = origin;
    }
  }
}

}  // namespace sdl
