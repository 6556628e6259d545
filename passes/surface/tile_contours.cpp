// tile-contours: the band of triangles between each link's two rings, by the
// optimal toroidal-graph tiling (runtime/tiling/tiling.hpp). A side with one contour
// is that contour; a side with several is the composite ring lower-branches
// built (a link whose composite could not be built is skipped: that pass
// reported why). Section pairs are independent, so links are tiled on
// worker threads and appended in link order: the output does not depend on
// the thread count. Adds triangles only, never vertices.
#include <algorithm>
#include <cassert>
#include <vector>

#include "passes/pass.hpp"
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

}  // namespace

void run_tile_contours(Unit& unit, const CompileOptions& options, DiagnosticEngine&) {
  ir::Stack& stack = unit.stack;
  struct Work {
    std::size_t link;
    std::vector<std::uint32_t> lower, upper;  // vertex ids
  };
  std::vector<Work> work;
  for (std::size_t i = 0; i < stack.links.size(); ++i) {
    const ir::Link& link = stack.links[i];
    assert(link.lower_section + 1 < stack.sections.size());
    Work w{i, ir::side_ring(stack, link, false), ir::side_ring(stack, link, true)};
    if (w.lower.empty() || w.upper.empty()) continue;
    work.push_back(std::move(w));
  }
  if (work.empty()) return;

  std::vector<Tiling> tilings(work.size());
  auto tile = [&](std::size_t w) {
    std::vector<Vec3> P, Q;
    P.reserve(work[w].lower.size());
    Q.reserve(work[w].upper.size());
    for (auto v : work[w].lower) P.push_back(stack.mesh.positions[v]);
    for (auto v : work[w].upper) Q.push_back(stack.mesh.positions[v]);
    tilings[w] = tile_contours(P, Q, options.tiling);
    // A composite joined at a single bridge visits vertices twice: keep the band manifold there.
    const ir::Link& link = stack.links[work[w].link];
    if ((link.lower.size() > 1 || link.upper.size() > 1) && band_repeats_edge(work[w].lower, work[w].upper, tilings[w]))
      if (auto fixed = tile_composite_band(P, Q, work[w].lower, work[w].upper)) tilings[w] = std::move(*fixed);
  };

  parallel_for(work.size(), options.threads, tile);

  // Room for the later passes too: growing past the bands would copy them all.
  // Each band's slot is known up front, so they are filled on the workers.
  std::vector<std::size_t> at(work.size() + 1, stack.mesh.triangles.size());
  for (std::size_t w = 0; w < work.size(); ++w) at[w + 1] = at[w] + tilings[w].triangles.size();
  const std::size_t bands = at.back() - at.front(), total = bands + later_triangles(stack);
  stack.mesh.triangles.reserve(stack.mesh.triangles.size() + total);
  stack.mesh.triangle_origins.reserve(stack.mesh.triangle_origins.size() + total);
  stack.mesh.triangles.resize(at.back());
  stack.mesh.triangle_origins.resize(at.back());
  auto place = [&](std::size_t w) {
    const ir::Link& link = stack.links[work[w].link];
    const auto& lo = work[w].lower;
    const auto& hi = work[w].upper;
    const auto m = static_cast<std::uint32_t>(lo.size());
    const TriangleOrigin origin{TrianglePass::Tile, link.tube, link.lower_section};
    std::size_t i = at[w];
    for (const Triangle& t : tilings[w].triangles) {
      Triangle g;
      for (int e = 0; e < 3; ++e) g[e] = t[e] < m ? lo[t[e]] : hi[t[e] - m];
      stack.mesh.triangles[i] = g;
      stack.mesh.triangle_origins[i++] = origin;
    }
  };
  parallel_for(work.size(), threads_for(bands, 1 << 16, options.threads), place);
}

}  // namespace sdl
