// cap-ends: closes every tube where it ends with a flat cap, the contour's
// own polygon triangulated in its section plane and improved by Delaunay
// flips. A contour that no link carries on toward the next section is a top
// end, one that none reaches from the previous section a bottom end; a
// contour alone in the stack is both.
//
// With nesting, a section's contours cut its plane into faces: inside a
// contour and outside its children. Below a top end (above a bottom end)
// a face is material when its contour's depth is even; on the far side it
// is whatever lies just outside an ending contour, or its own state where
// the contour goes on. A face is capped where the two differ, facing the
// empty side, as a polygon with its children's rings as holes: a tube that
// ends around holes gets an annular cap; a hole that ends inside material
// gets a cap that closes the cavity; a hole ending with its outer contour
// opens and needs none.
//
// With --ends=half-slab each capped face moves out, away from the material
// it closes, by half the spacing to the section its tube comes from: a copy
// of its rings (added vertices, flagged in the mesh IR) joined to the rings
// by walls, capped. The enclosed volume grows by the face's area times that
// half spacing, as where planning systems give an end contour half a slice.
//
// Reads: section planes (unit normal toward stack.up), contour points with
// first_vertex, tube, depth and parent, stack.links. Writes: triangles, and
// under --ends=half-slab the moved caps' vertices.
#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>
#include <utility>
#include <vector>

#include "passes/pass.hpp"
#include "runtime/geometry/polygon.hpp"
#include "runtime/geometry/triangulate.hpp"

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

// Half the distance along section k's normal to section k - 1 (a top end,
// whose tube comes from below) or k + 1 (a bottom end), else the other one;
// 0 when there is neither.
double half_spacing(const ir::Stack& stack, std::size_t k, bool top) {
  const ir::Plane& p = stack.sections[k].plane;
  for (std::size_t j : top ? std::array{k - 1, k + 1} : std::array{k + 1, k - 1})
    if (j < stack.sections.size())  // k - 1 wraps when k == 0
      if (const double d = std::fabs(dot(stack.sections[j].plane.origin - p.origin, p.normal)); d > 0) return 0.5 * d;
  return 0;
}

// --ends=half-slab: copies of the face's rings (ids, in spans) moved by
// `shift`, each joined to its ring by a wall of two triangles per edge.
// Every ring runs with the material of section k on its left seen from
// +normal, so walls facing right of each edge face out of the material on
// both sides of the face. Returns the copies' ids, parallel to ids.
std::vector<std::uint32_t> move_out(Mesh& mesh, const std::vector<std::uint32_t>& ids,
                                    const std::vector<std::pair<std::size_t, std::size_t>>& spans, Vec3 shift,
                                    bool up, TriangleOrigin origin) {
  std::vector<std::uint32_t> moved(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i)
    moved[i] = mesh.add_vertex(mesh.positions[ids[i]] + shift, mesh.origins[ids[i]], true);
  for (const auto& [b, e] : spans)
    for (std::size_t i = b; i < e; ++i) {
      const std::size_t j = i + 1 < e ? i + 1 : b;
      const auto& lo = up ? ids : moved;  // the lower ring along +normal
      const auto& hi = up ? moved : ids;
      mesh.add_triangle({lo[i], lo[j], hi[j]}, origin);
      mesh.add_triangle({lo[i], hi[j], hi[i]}, origin);
    }
  return moved;
}

// What --ends=half-slab moved, for its warning.
struct Moved {
  std::size_t faces = 0, vertices = 0;
};

// Caps the face of contour ci of section k minus the rings of `holes` on
// the top side (facing +normal when top_up) and the bottom side (facing
// +normal when bottom_up), as asked, moved out under --ends=half-slab.
void cap_face(ir::Stack& stack, std::size_t k, std::size_t ci, const std::vector<std::size_t>& holes, bool top,
              bool top_up, bool bottom, bool bottom_up, EndsMode ends, Moved& moved, DiagnosticEngine& diags) {
  const ir::Section& section = stack.sections[k];
  const ir::Contour& contour = section.contours[ci];
  Mesh& mesh = stack.mesh;
  // Points of all rings in one array; ids[i] is point i's mesh vertex.
  std::vector<Vec2> pts = project(section.plane, contour.points);
  std::vector<std::uint32_t> ids(pts.size());
  for (std::uint32_t i = 0; i < ids.size(); ++i) ids[i] = contour.first_vertex + i;
  std::vector<Tri> tris;
  std::vector<std::pair<std::size_t, std::size_t>> spans{{0, pts.size()}};  // each ring's points
  if (holes.empty()) {
    tris = triangulate_polygon(pts);
    if (tris.empty()) {
      report_uncappable(section, contour, pts, diags);
      return;
    }
  } else {
    std::vector<std::uint32_t> outer(pts.size());
    for (std::uint32_t i = 0; i < outer.size(); ++i) outer[i] = i;
    std::vector<std::vector<std::uint32_t>> rings;
    for (auto h : holes) {
      const ir::Contour& hc = section.contours[h];
      rings.emplace_back();
      for (std::uint32_t i = 0; i < hc.points.size(); ++i) {
        rings.back().push_back(static_cast<std::uint32_t>(pts.size()));
        pts.push_back(section.plane.project(hc.points[i]));
        ids.push_back(hc.first_vertex + i);
      }
      spans.emplace_back(pts.size() - hc.points.size(), pts.size());
    }
    tris = triangulate_polygon_with_holes(pts, outer, rings);
    if (tris.empty()) {
      std::string names;
      for (auto h : holes) names += (names.empty() ? "" : ", ") + section.name + "/" + section.contours[h].name;
      diags.report(DiagKind::MeshInvalid, contour.range,
                   "cannot cap {}/{} around its holes {}: no triangulation of the polygon with holes was found",
                   section.name, contour.name, names);
      return;
    }
  }
  improve_by_flips(pts, tris);
  // Triangles are CCW in (u, v), and cross(u, v) is the normal.
  const TriangleOrigin origin{TrianglePass::Cap, contour.tube, static_cast<std::uint32_t>(k)};
  for (const auto& [want, up, side_up] : {std::tuple{top, top_up, true}, std::tuple{bottom, bottom_up, false}}) {
    if (!want) continue;
    std::vector<std::uint32_t> at = ids;
    if (const double h = half_spacing(stack, k, side_up); ends == EndsMode::HalfSlab && h > 0) {
      at = move_out(mesh, ids, spans, (side_up ? h : -h) * section.plane.normal, side_up, origin);
      moved.faces += 1, moved.vertices += at.size();
    }
    for (const Tri& t : tris) {
      if (up) mesh.add_triangle({at[t[0]], at[t[1]], at[t[2]]}, origin);
      else mesh.add_triangle({at[t[0]], at[t[2]], at[t[1]]}, origin);
    }
  }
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
  Moved moved;
  for (std::size_t k = 0; k < ns; ++k) {
    const ir::Section& section = stack.sections[k];
    const std::size_t nc = section.contours.size();
    // Contours linked to nothing make no surface: they are not there.
    auto alive = [&](std::size_t c) { return section.contours[c].tube != ir::kNoTube; };
    auto parent = [&](std::size_t c) {
      int p = section.contours[c].parent;
      while (p >= 0 && !alive(static_cast<std::size_t>(p))) p = section.contours[static_cast<std::size_t>(p)].parent;
      return p;
    };
    auto solid = [&](std::size_t c) { return section.contours[c].depth % 2 == 0; };
    bool bad_points = false;
    for (std::size_t ci = 0; ci < nc; ++ci)
      if (alive(ci) && section.contours[ci].first_vertex + section.contours[ci].points.size() > mesh.positions.size()) {
        diags.report(DiagKind::MeshInvalid, section.contours[ci].range,
                     "cannot cap {}/{}: its points are not all mesh vertices", section.name,
                     section.contours[ci].name);
        bad_points = true;
      }
    if (bad_points) continue;
    // The state just beyond contour c's face, on the side it ends toward.
    auto beyond = [&](std::size_t c, bool top) {
      for (int p = parent(c); p >= 0; p = parent(static_cast<std::size_t>(p))) {
        auto q = static_cast<std::size_t>(p);
        if (!(top ? !linked_up[k][q] : !linked_down[k][q])) return solid(q);
      }
      return false;
    };
    for (std::size_t ci = 0; ci < nc; ++ci) {
      if (!alive(ci)) continue;
      // Capped toward the empty side: +normal when the material is below.
      const bool top = !linked_up[k][ci] && beyond(ci, true) != solid(ci);
      const bool bottom = !linked_down[k][ci] && beyond(ci, false) != solid(ci);
      if (!top && !bottom) continue;
      std::vector<std::size_t> holes;
      for (std::size_t h = 0; h < nc; ++h)
        if (alive(h) && parent(h) == static_cast<int>(ci)) holes.push_back(h);
      cap_face(stack, k, ci, holes, top, solid(ci), bottom, !solid(ci), options.ends, moved, diags);
    }
  }
  if (moved.vertices > 0)
    diags.report(DiagKind::HalfSlabEnds, SourceRange{},
                 "--ends=half-slab: {} end {} moved out by half the section spacing, adding {} points",
                 moved.faces, moved.faces == 1 ? "face" : "faces", moved.vertices);
}

}  // namespace sdl
