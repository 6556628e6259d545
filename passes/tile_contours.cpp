// tile-contours: the band of triangles between each simple link's two
// contours, by the optimal toroidal-graph tiling (runtime/tiling.hpp).
// Links with several contours on a side are composites and are left to the
// pass that lowers them. Section pairs are independent, so links are tiled on
// worker threads and appended in link order: the output does not depend on
// the thread count. Adds triangles only, never vertices.
#include <algorithm>
#include <atomic>
#include <cassert>
#include <exception>
#include <thread>
#include <vector>

#include "passes/pass.hpp"

namespace sdl {
namespace {

bool is_simple(const ir::Link& link) { return link.lower.size() == 1 && link.upper.size() == 1; }

const ir::Contour& lower_contour(const ir::Stack& s, const ir::Link& link) {
  return s.sections[link.lower_section].contours[link.lower[0]];
}
const ir::Contour& upper_contour(const ir::Stack& s, const ir::Link& link) {
  return s.sections[link.lower_section + 1].contours[link.upper[0]];
}

}  // namespace

void run_tile_contours(Unit& unit, const CompileOptions& options, DiagnosticEngine&) {
  ir::Stack& stack = unit.stack;
  std::vector<std::size_t> work;
  for (std::size_t i = 0; i < stack.links.size(); ++i) {
    const ir::Link& link = stack.links[i];
    if (!is_simple(link)) continue;
    assert(link.lower_section + 1 < stack.sections.size());
    assert(link.lower[0] < stack.sections[link.lower_section].contours.size());
    assert(link.upper[0] < stack.sections[link.lower_section + 1].contours.size());
    work.push_back(i);
  }
  if (work.empty()) return;

  std::vector<Tiling> tilings(work.size());
  auto tile = [&](std::size_t w) {
    const ir::Link& link = stack.links[work[w]];
    tilings[w] = tile_contours(lower_contour(stack, link).points, upper_contour(stack, link).points,
                               options.tiling);
  };

  unsigned threads = options.threads ? options.threads : std::thread::hardware_concurrency();
  threads = static_cast<unsigned>(std::clamp<std::size_t>(threads, 1, work.size()));
  if (threads == 1) {
    for (std::size_t w = 0; w < work.size(); ++w) tile(w);
  } else {
    std::atomic<std::size_t> next{0};
    std::vector<std::exception_ptr> errors(threads);
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (unsigned t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        try {
          for (std::size_t w; (w = next.fetch_add(1, std::memory_order_relaxed)) < work.size();) tile(w);
        } catch (...) {
          errors[t] = std::current_exception();
          next.store(work.size());  // stop the others early
        }
      });
    for (auto& th : pool) th.join();
    for (auto& e : errors)
      if (e) std::rethrow_exception(e);
  }

  std::size_t total = 0;
  for (const Tiling& t : tilings) total += t.triangles.size();
  stack.mesh.triangles.reserve(stack.mesh.triangles.size() + total);
  stack.mesh.triangle_origins.reserve(stack.mesh.triangle_origins.size() + total);
  for (std::size_t w = 0; w < work.size(); ++w) {
    const ir::Link& link = stack.links[work[w]];
    const std::uint32_t p0 = lower_contour(stack, link).first_vertex;
    const std::uint32_t q0 = upper_contour(stack, link).first_vertex;
    const auto m = static_cast<std::uint32_t>(lower_contour(stack, link).points.size());
    const TriangleOrigin origin{TrianglePass::Tile, link.tube, link.lower_section};
    for (const Triangle& t : tilings[w].triangles) {
      Triangle g;
      for (int e = 0; e < 3; ++e) g[e] = t[e] < m ? p0 + t[e] : q0 + (t[e] - m);
      stack.mesh.add_triangle(g, origin);
    }
  }
}

}  // namespace sdl
