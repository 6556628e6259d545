// cap-ends: closes every tube where it ends with a flat cap, the contour's
// own polygon triangulated in its section plane and improved by Delaunay
// flips. A contour that no link carries on toward the next section is a top
// end (cap faces +normal), one that none reaches from the previous section a
// bottom end (cap faces -normal); a contour alone in the stack is both.
//
// Reads: section planes (unit normal toward stack.up), contour points with
// first_vertex and tube, stack.links. Writes: triangles only; never a vertex.
#include <algorithm>
#include <vector>

#include "passes/pass.hpp"
#include "runtime/polygon.hpp"
#include "runtime/triangulate.hpp"

namespace sdl {

namespace {

// The file's numbering of a contour point, for messages.
std::uint32_t file_point(const ir::Contour& c, std::uint32_t i) {
  return i < c.file_index.size() ? c.file_index[i] : i;
}

void report_uncappable(const ir::Section& s, const ir::Contour& c, std::span<const Vec2> ring,
                       DiagnosticEngine& diags) {
  auto d = diags.report(DiagKind::MeshInvalid, c.range,
                        "cannot cap {}/{}: its projection onto the section plane is not a simple polygon",
                        s.name, c.name);
  const auto hits = find_self_intersections(ring, 1);
  if (hits.empty() || c.point_offsets.size() != c.points.size()) return;
  const std::uint32_t a = hits[0].edge_a, b = hits[0].edge_b;
  const std::uint32_t n = static_cast<std::uint32_t>(c.points.size());
  const std::uint32_t at = c.point_offsets[b];
  d.note(SourceRange{c.range.file, {at, at}}, "the edge from point {} to point {} meets the edge from point {} to point {}",
         file_point(c, a), file_point(c, (a + 1) % n), file_point(c, b), file_point(c, (b + 1) % n));
}

}  // namespace

void run_cap_ends(Unit& unit, const CompileOptions& options, DiagnosticEngine& diags) {
  if (options.caps == CapMode::None) return;
  ir::Stack& stack = unit.stack;
  const std::size_t ns = stack.sections.size();

  // linked_up[k][c]: contour c of section k is tiled to section k+1;
  // linked_down[k][c]: it is tiled to section k-1.
  std::vector<std::vector<bool>> linked_up(ns), linked_down(ns);
  for (std::size_t k = 0; k < ns; ++k) {
    linked_up[k].assign(stack.sections[k].contours.size(), false);
    linked_down[k].assign(stack.sections[k].contours.size(), false);
  }
  for (const ir::Link& link : stack.links) {
    const std::size_t k = link.lower_section;
    if (k + 1 >= ns) continue;  // a malformed link cannot reach past the last section
    for (std::uint32_t c : link.lower)
      if (c < linked_up[k].size()) linked_up[k][c] = true;
    for (std::uint32_t c : link.upper)
      if (c < linked_down[k + 1].size()) linked_down[k + 1][c] = true;
  }

  Mesh& mesh = stack.mesh;
  for (std::size_t k = 0; k < ns; ++k) {
    const ir::Section& section = stack.sections[k];
    for (std::size_t ci = 0; ci < section.contours.size(); ++ci) {
      const bool top = !linked_up[k][ci], bottom = !linked_down[k][ci];
      if (!top && !bottom) continue;
      const ir::Contour& contour = section.contours[ci];
      // Linked to nothing: a lone contour would cap to a zero-volume sheet.
      if (contour.tube == ir::kNoTube) continue;
      const std::size_t n = contour.points.size();
      if (contour.first_vertex + n > mesh.positions.size()) {
        diags.report(DiagKind::MeshInvalid, contour.range,
                     "cannot cap {}/{}: its points are not all mesh vertices", section.name, contour.name);
        continue;
      }
      const std::vector<Vec2> ring = project(section.plane, contour.points);
      std::vector<Tri> tris = triangulate_polygon(ring);
      if (tris.empty()) {
        report_uncappable(section, contour, ring, diags);
        continue;
      }
      improve_by_flips(ring, tris);
      // Triangles are CCW in (u, v), and cross(u, v) is the normal.
      const TriangleOrigin origin{TrianglePass::Cap, contour.tube, static_cast<std::uint32_t>(k)};
      const std::uint32_t v0 = contour.first_vertex;
      if (top)
        for (const Tri& t : tris) mesh.add_triangle({v0 + t[0], v0 + t[1], v0 + t[2]}, origin);
      if (bottom)
        for (const Tri& t : tris) mesh.add_triangle({v0 + t[0], v0 + t[2], v0 + t[1]}, origin);
    }
  }
}

}  // namespace sdl
