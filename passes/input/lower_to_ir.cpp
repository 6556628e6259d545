// lower-to-ir: the one pass that reads the syntax tree and writes the IR.
// Contours become point arrays that remember where each point was written;
// repeated points and a repeated closing point are dropped here (the checker
// warned about them), and bridges become index pairs between contours.
// Runs only on a tree that passed `check` without errors. The IR's
// contour arrays come from the stack's pool (runtime/pool.hpp), which is
// the tree's when the tree is dropped after lowering (lower_in_place).
#include <algorithm>
#include <cstddef>
#include <cstring>
#include <unordered_map>

#include "passes/pass.hpp"
#include "runtime/parallel.hpp"

namespace sdl {
namespace {

// The points the IR keeps: their written indices (ascending) and source
// offsets. A repeated point and a repeated closing point are dropped.
struct Kept {
  std::vector<std::uint32_t> index, offset;
};

Vec3 xyz(const ast::Point& p) { return {p.x, p.y, p.z}; }

// Fills `kept`; returns, for each written point index, the IR index it maps
// to (a dropped repeat maps to the point it repeats).
std::vector<std::uint32_t> keep_points(const ast::Contour& c, Kept& kept) {
  std::vector<std::uint32_t> map(c.points.size(), 0);
  kept.index.clear();
  kept.offset.clear();
  for (std::uint32_t i = 0; i < c.points.size(); ++i) {
    if (!kept.index.empty() && xyz(c.points[kept.index.back()]) == xyz(c.points[i])) {
      map[i] = static_cast<std::uint32_t>(kept.index.size() - 1);
      continue;
    }
    map[i] = static_cast<std::uint32_t>(kept.index.size());
    kept.index.push_back(i);
    kept.offset.push_back(c.points[i].span.begin);
  }
  while (kept.index.size() > 1 && xyz(c.points[kept.index.front()]) == xyz(c.points[kept.index.back()])) {
    kept.index.pop_back();
    kept.offset.pop_back();
    for (auto& m : map)
      if (m >= kept.index.size()) m = 0;
  }
  return map;
}

// The IR's three arrays, one allocation each, in this order: points, file
// indices, offsets. In place (see lower_in_place) that order is what keeps
// every tree point read before anything is written over it.
void write_points(const ast::Contour& c, const Kept& kept, ir::Contour& out, BlockPool* pool) {
  const std::size_t m = kept.index.size();
  const auto* tree = reinterpret_cast<const unsigned char*>(c.points.data());
  out.points = pooled_vector<Vec3>(pool);
  out.points.reserve(m);
  for (const std::uint32_t i : kept.index) {
    // Copied as bytes: in place, this storage is also written as Vec3s, and
    // a byte copy is ordered against those writes whatever the types.
    Vec3 v;
    std::memcpy(&v, tree + i * sizeof(ast::Point) + offsetof(ast::Point, x), sizeof v);
    out.points.push_back(v);
  }
  out.file_index = pooled_vector<std::uint32_t>(pool);
  out.file_index.reserve(m);
  out.file_index.insert(out.file_index.end(), kept.index.begin(), kept.index.end());
  out.point_offsets = pooled_vector<std::uint32_t>(pool);
  out.point_offsets.reserve(m);
  out.point_offsets.insert(out.point_offsets.end(), kept.offset.begin(), kept.offset.end());
}

// Lowering in place: when the tree is dropped after lowering and a
// contour's points are in the tree's pool, the IR's arrays for it are
// written over them, and the tree's pool becomes the stack's. Why: the
// copy was a second array as large as the tree's points (32 bytes a point
// either way), first touched by lowering and then given back, so the
// front end's peak stood on both and every page of the copy was faulted
// in fresh. Safe because kept point j is written point i >= j: point j's
// 24 bytes go below point i's 32, which were read just before (points in
// ascending order, the indices and offsets copied out first), and the
// indices and offsets go where points already read lay.
static_assert(offsetof(ast::Point, x) == 0 && offsetof(ast::Point, z) == 2 * sizeof(double));
static_assert(sizeof(ast::Point) >= sizeof(Vec3) + 2 * sizeof(std::uint32_t));
static_assert(alignof(ast::Point) >= alignof(Vec3) && alignof(Vec3) >= alignof(std::uint32_t));

bool in_tree_pool(const ast::Contour& c, const BlockPool* pool) {
  return pool && c.points.get_allocator().pool() == pool && !c.points.empty();
}

void lower_in_place(ast::Contour& c, const Kept& kept, ir::Contour& out, BlockPool& pool) {
  BlockPool::Reuse reuse(pool, c.points.data(), c.points.size() * sizeof(ast::Point));
  write_points(c, kept, out, &pool);
}

}  // namespace

// Sections lower independently: on worker threads, each into its own slot.
void run_lower_to_ir(Unit& unit, const CompileOptions& options, DiagnosticEngine&) {
  ir::Stack& stack = unit.stack;
  stack = ir::Stack{};
  // In place (lower_in_place) only when nothing reads the tree afterwards.
  const bool in_place = unit.tree_dropped_after_lowering && unit.ast.pool;
  stack.contour_pool = in_place ? unit.ast.pool : std::make_shared<BlockPool>();
  stack.source = unit.source;
  stack.sections.resize(unit.ast.sections.size());
  const std::size_t n = unit.ast.sections.size();
  parallel_for(n, threads_for(n, 64, options.threads), [&](std::size_t k) {
    ast::Section& s = unit.ast.sections[k];
    ir::Section& sec = stack.sections[k];
    sec.name = s.name.text;
    sec.range = {unit.source, s.span};
    sec.name_range = {unit.source, s.name.span};
    std::unordered_map<std::string_view, std::uint32_t> index;
    std::vector<std::vector<std::uint32_t>> maps;
    Kept kept;
    sec.contours.reserve(s.contours.size());
    for (auto& c : s.contours) {
      ir::Contour ic;
      ic.name = c.name.text;
      ic.range = {unit.source, c.span};
      ic.name_range = {unit.source, c.name.span};
      maps.push_back(keep_points(c, kept));
      if (in_place && in_tree_pool(c, stack.contour_pool.get()))
        lower_in_place(c, kept, ic, *stack.contour_pool);
      else
        write_points(c, kept, ic, stack.contour_pool.get());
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
