#include "compiler/annotate.hpp"

#include <algorithm>
#include <map>
#include <tuple>

namespace sdl {
namespace {

std::uint32_t file_point(const ir::Contour& c, std::uint32_t i) {
  return i < c.file_index.size() ? c.file_index[i] : i;
}

ast::Bridge written_bridge(const ir::Section& sec, const ir::Bridge& b) {
  ast::Bridge out;
  out.contour.text = sec.contours[b.b].name;
  out.from = ast::Count{file_point(sec.contours[b.a], b.a_point), {}};
  out.to = ast::Count{file_point(sec.contours[b.b], b.b_point), {}};
  return out;
}

}  // namespace

void annotate_bridges(Unit& unit) {
  auto& file = unit.ast;
  const auto& stack = unit.stack;
  if (stack.sections.size() != file.sections.size()) return;  // lower-to-ir did not run
  for (std::size_t k = 0; k < stack.sections.size(); ++k) {
    const auto& sec = stack.sections[k];
    auto& asec = file.sections[k];
    // Chosen bridges by the written bridge they came from: its span, and
    // since a pass (inference) may write several without spans, also its
    // direction and its two contours.
    using Key = std::tuple<std::uint32_t, int, std::uint32_t, std::uint32_t>;
    std::map<Key, std::vector<const ir::Bridge*>> by_source;
    for (const auto& b : sec.bridges)
      if (b.automatic && b.has_points)
        by_source[{b.range.span.begin, static_cast<int>(b.direction), b.a, b.b}].push_back(&b);
    for (auto& [key, chosen] : by_source) {
      const std::uint32_t begin = std::get<0>(key);
      const ir::Bridge& first = *chosen.front();
      if (first.a >= asec.contours.size()) continue;
      auto& contour = asec.contours[first.a];
      // A bridge written without points: fill them in where it stands.
      ast::Adjacency* item = nullptr;
      std::size_t slot = 0;
      const auto kind = first.direction == ir::Direction::Next ? ast::AdjacencyKind::Next : ast::AdjacencyKind::Prev;
      const std::string& target = sec.contours[first.b].name;
      for (auto& adj : contour.adjacencies)
        for (std::size_t i = 0; i < adj.bridges.size() && !item; ++i)
          if (adj.kind == kind && adj.bridges[i].span.begin == begin && !adj.bridges[i].from &&
              adj.bridges[i].contour.text == target)
            item = &adj, slot = i;
      std::uint32_t at;
      if (item) {
        std::vector<ast::Bridge> filled;
        for (const auto* b : chosen) {
          filled.push_back(written_bridge(sec, *b));
          filled.back().span = item->bridges[slot].span;
        }
        item->bridges.erase(item->bridges.begin() + static_cast<std::ptrdiff_t>(slot));
        item->bridges.insert(item->bridges.begin() + static_cast<std::ptrdiff_t>(slot), filled.begin(), filled.end());
        at = item->span.begin;
      } else {
        // Added by --auto-bridges: a new item before the contour's closing brace.
        ast::Adjacency adj;
        adj.kind = first.direction == ir::Direction::Next ? ast::AdjacencyKind::Next : ast::AdjacencyKind::Prev;
        adj.position = static_cast<std::uint32_t>(contour.points.size());
        at = contour.span.end > 0 ? contour.span.end - 1 : 0;
        adj.span = {at, at};
        for (const auto* b : chosen) adj.bridges.push_back(written_bridge(sec, *b));
        contour.adjacencies.push_back(std::move(adj));
      }
      // An own-line comment just before the item (the printer places by offset).
      ast::Comment why;
      why.text = " " + first.why;
      why.span = {at > 0 ? at - 1 : 0, at > 0 ? at - 1 : 0};
      why.own_line = true;
      file.comments.push_back(std::move(why));
    }
  }
  std::stable_sort(file.comments.begin(), file.comments.end(),
                   [](const ast::Comment& a, const ast::Comment& b) { return a.span.begin < b.span.begin; });
}

}  // namespace sdl
