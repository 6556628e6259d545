// lower-to-ir: the one pass that reads the syntax tree and writes the IR.
// Contours become point arrays that remember where each point was written;
// repeated points and a repeated closing point are dropped here (the checker
// warned about them), and bridges become index pairs between contours.
// Runs only on a tree that passed `check` without errors. The IR's
// contour arrays come from the stack's pool (runtime/pool.hpp).
#include <algorithm>
#include <unordered_map>

#include "passes/pass.hpp"
#include "runtime/parallel.hpp"

namespace sdl {
namespace {

// For each written point index, the IR index it maps to (a dropped repeat
// maps to the point it repeats).
std::vector<std::uint32_t> lower_points(const ast::Contour& c, ir::Contour& out, BlockPool* pool) {
  std::vector<std::uint32_t> map(c.points.size(), 0);
  out.points = pooled_vector<Vec3>(pool);
  out.file_index = pooled_vector<std::uint32_t>(pool);
  out.point_offsets = pooled_vector<std::uint32_t>(pool);
  out.points.reserve(c.points.size());  // one allocation each, not a doubling series
  out.file_index.reserve(c.points.size());
  out.point_offsets.reserve(c.points.size());
  for (std::uint32_t i = 0; i < c.points.size(); ++i) {
    const auto& p = c.points[i];
    Vec3 v{p.x, p.y, p.z};
    if (!out.points.empty() && out.points.back() == v) {
      map[i] = static_cast<std::uint32_t>(out.points.size() - 1);
      continue;
    }
    map[i] = static_cast<std::uint32_t>(out.points.size());
    out.points.push_back(v);
    out.file_index.push_back(i);
    out.point_offsets.push_back(p.span.begin);
  }
  while (out.points.size() > 1 && out.points.front() == out.points.back()) {
    out.points.pop_back();
    out.file_index.pop_back();
    out.point_offsets.pop_back();
    for (auto& m : map)
      if (m >= out.points.size()) m = 0;
  }
  return map;
}

}  // namespace

// Sections lower independently: on worker threads, each into its own slot.
void run_lower_to_ir(Unit& unit, const CompileOptions& options, DiagnosticEngine&) {
  ir::Stack& stack = unit.stack;
  stack = ir::Stack{};
  stack.contour_pool = std::make_shared<BlockPool>();
  stack.source = unit.source;
  stack.sections.resize(unit.ast.sections.size());
  const std::size_t n = unit.ast.sections.size();
  parallel_for(n, threads_for(n, 64, options.threads), [&](std::size_t k) {
    const ast::Section& s = unit.ast.sections[k];
    ir::Section& sec = stack.sections[k];
    sec.name = s.name.text;
    sec.range = {unit.source, s.span};
    sec.name_range = {unit.source, s.name.span};
    std::unordered_map<std::string_view, std::uint32_t> index;
    std::vector<std::vector<std::uint32_t>> maps;
    sec.contours.reserve(s.contours.size());
    for (const auto& c : s.contours) {
      ir::Contour ic;
      ic.name = c.name.text;
      ic.range = {unit.source, c.span};
      ic.name_range = {unit.source, c.name.span};
      maps.push_back(lower_points(c, ic, stack.contour_pool.get()));
      index.emplace(c.name.text, static_cast<std::uint32_t>(sec.contours.size()));
      sec.contours.push_back(std::move(ic));
    }
    for (std::uint32_t a = 0; a < s.contours.size(); ++a) {
      for (const auto& adj : s.contours[a].adjacencies) {
        for (const auto& b : adj.bridges) {
          auto it = index.find(b.contour.text);
          if (it == index.end() || it->second == a) continue;  // the checker reported it
          ir::Bridge br;
          br.direction = adj.kind == ast::AdjacencyKind::Next ? ir::Direction::Next : ir::Direction::Prev;
          br.a = a;
          br.b = it->second;
          br.has_points = b.from.has_value();
          if (br.has_points) {
            br.a_point = maps[a].at(static_cast<std::size_t>(b.from->value));
            br.b_point = maps[br.b].at(static_cast<std::size_t>(b.to->value));
          }
          br.range = {unit.source, b.span};
          // A bridge written in both of its contours is one bridge.
          bool duplicate = std::any_of(sec.bridges.begin(), sec.bridges.end(), [&](const ir::Bridge& o) {
            if (o.direction != br.direction || o.has_points != br.has_points) return false;
            bool same = o.a == br.a && o.b == br.b && o.a_point == br.a_point && o.b_point == br.b_point;
            bool swapped = o.a == br.b && o.b == br.a && o.a_point == br.b_point && o.b_point == br.a_point;
            return br.has_points ? (same || swapped) : false;
          });
          if (!duplicate) sec.bridges.push_back(std::move(br));
        }
      }
    }
  });
}

}  // namespace sdl
