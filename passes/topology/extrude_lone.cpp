// extrude-lone: with --lone=slab, every contour that link-contours left linked
// to nothing (an object traced in one section, or alone between sections
// without it) becomes a slab, the way Reconstruct and PyReconstruct show a
// trace: the contour is the bottom; a copy moved by the slab thickness along
// the section normal (toward the stack's `up`) is the top, one added vertex
// per point, flagged as added in the mesh IR; the side is a strip of quads
// split into two triangles each; both ends are capped in their planes (ear
// clipping and Delaunay flips, around the contour's own lone holes) unless
// --caps=none.
//
// Thickness: --slab-thickness, else the section thickness the importer read
// from the series, else half the spacing to the nearest section, so a slab
// never reaches another section's plane. A lone contour inside a contour that
// makes a surface is left out: a slab there would cut through that surface.
// Reads: contours' tube, depth, parent, first_vertex; section planes. Writes:
// vertices (added), triangles, tube names, the extruded contours' tube.
#include <cmath>
#include <string>
#include <vector>

#include "passes/pass.hpp"
#include "runtime/geometry/polygon.hpp"
#include "runtime/geometry/triangulate.hpp"

namespace sdl {
namespace {

struct Thickness {
  double value = 0;
  std::string why;
};

// Half the distance along the normal of section k to its nearest neighbour.
Thickness thickness_for(const ir::Stack& st, std::size_t k, const CompileOptions& options) {
  if (options.slab_thickness > 0) return {options.slab_thickness, "--slab-thickness"};
  if (options.import_thickness > 0) return {options.import_thickness, "the series' section thickness"};
  const ir::Plane& p = st.sections[k].plane;
  double best = INFINITY;
  std::size_t near = k;
  for (std::size_t j : {k - 1, k + 1}) {
    if (j >= st.sections.size() || st.sections[j].contours.empty()) continue;  // k - 1 wraps when k == 0
    const double d = std::fabs(dot(st.sections[j].plane.origin - p.origin, p.normal));
    if (d > 0 && d < best) best = d, near = j;
  }
  if (!(best < INFINITY)) return {};
  return {0.5 * best, "half the spacing to " + st.sections[near].name};
}

// The innermost contour around c that makes a surface, or -1.
int surface_around(const ir::Section& sec, const ir::Contour& c) {
  for (int p = c.parent; p >= 0; p = sec.contours[static_cast<std::size_t>(p)].parent)
    if (sec.contours[static_cast<std::size_t>(p)].tube != ir::kNoTube) return p;
  return -1;
}

}  // namespace

bool slabs_lone(const ir::Stack& stack, const CompileOptions& options) {
  return options.lone == LoneMode::Slab ||
         (options.lone == LoneMode::Auto && options.infer != InferMethod::Name && options.import_thickness > 0 &&
          stack.links.empty());
}

void run_extrude_lone(Unit& unit, const CompileOptions& options, DiagnosticEngine& diags) {
  if (!slabs_lone(unit.stack, options)) return;
  const bool automatic = options.lone == LoneMode::Auto;
  ir::Stack& st = unit.stack;
  Mesh& mesh = st.mesh;
  for (std::size_t k = 0; k < st.sections.size(); ++k) {
    ir::Section& sec = st.sections[k];
    const std::size_t nc = sec.contours.size();
    // Decided before any contour of the section gets a tube.
    std::vector<std::uint8_t> lone(nc, 0);
    for (std::size_t ci = 0; ci < nc; ++ci) {
      const ir::Contour& c = sec.contours[ci];
      if (c.tube != ir::kNoTube) continue;
      const int around = surface_around(sec, c);
      lone[ci] = around < 0;
      if (around >= 0)
        diags.report(DiagKind::IsolatedContour, c.name_range,
                     "{}/{} {} and lies inside {}/{}, which makes a surface: it is left out (a slab would cut "
                     "through that surface)",
                     sec.name, c.name, unlinked_reason(options), sec.name,
                     sec.contours[static_cast<std::size_t>(around)].name);
    }
    for (std::size_t ci = 0; ci < nc; ++ci) {
      if (!lone[ci] || sec.contours[ci].depth % 2 == 1) continue;  // holes go with their contour
      ir::Contour& c = sec.contours[ci];
      if (c.first_vertex + c.points.size() > mesh.positions.size()) continue;  // normalize did not lay it out
      const Thickness t = thickness_for(st, k, options);
      if (!(t.value > 0)) {
        diags.report(DiagKind::SlabThickness, c.name_range,
                     "cannot extrude {}/{} into a slab: the stack has no other section to measure a thickness "
                     "by; give --slab-thickness",
                     sec.name, c.name);
        continue;
      }
      std::vector<std::size_t> rings{ci};
      for (std::size_t h = 0; h < nc; ++h)
        if (lone[h] && sec.contours[h].parent == static_cast<int>(ci)) rings.push_back(h);

      const auto tube = static_cast<std::uint32_t>(mesh.tube_names.size());
      mesh.tube_names.push_back(c.name + "#slab");
      const Vec3 lift = t.value * sec.plane.normal;
      // Bottom and top vertex ids of every ring, and the 2D points of the caps.
      std::vector<std::vector<std::uint32_t>> bottom(rings.size()), top(rings.size());
      std::vector<Vec2> pts;
      std::size_t added = 0;
      for (std::size_t r = 0; r < rings.size(); ++r) {
        ir::Contour& rc = sec.contours[rings[r]];
        rc.tube = tube;
        for (std::uint32_t i = 0; i < rc.points.size(); ++i) {
          bottom[r].push_back(rc.first_vertex + i);
          top[r].push_back(mesh.add_vertex(rc.points[i] + lift,
                                           VertexOrigin{static_cast<std::uint32_t>(k),
                                                        static_cast<std::uint32_t>(rings[r]), rc.file_index[i]},
                                           true));
          pts.push_back(sec.plane.project(rc.points[i]));
          ++added;
        }
      }
      // Sides: outer rings run counter-clockwise and holes clockwise seen
      // from `up`, so (b_i, b_i+1, t_i+1), (b_i, t_i+1, t_i) face out of the material.
      const TriangleOrigin side{TrianglePass::Tile, tube, static_cast<std::uint32_t>(k)};
      for (std::size_t r = 0; r < rings.size(); ++r) {
        const std::size_t n = bottom[r].size();
        for (std::size_t i = 0; i < n; ++i) {
          const std::size_t j = (i + 1) % n;
          mesh.add_triangle({bottom[r][i], bottom[r][j], top[r][j]}, side);
          mesh.add_triangle({bottom[r][i], top[r][j], top[r][i]}, side);
        }
      }
      if (automatic)
        diags.report(DiagKind::AutoSlab, c.name_range,
                     "no contour of this imported object links to another section: {}/{} extruded into a slab "
                     "{:.6g} thick ({}), adding {} points (--lone=skip leaves it out)",
                     sec.name, c.name, t.value, t.why, added);
      else
        diags.report(DiagKind::LoneSlab, c.name_range,
                     "{}/{} is linked to nothing; extruded into a slab {:.6g} thick ({}), adding {} points", sec.name,
                     c.name, t.value, t.why, added);
      if (options.caps == CapMode::None) continue;  // open, like every tube end under --caps=none
      // Caps: one triangulation of the face, facing down at the bottom and up at the top.
      std::vector<Tri> tris;
      if (rings.size() == 1) {
        tris = triangulate_polygon(pts);
      } else {
        std::vector<std::uint32_t> outer;
        std::vector<std::vector<std::uint32_t>> holes(rings.size() - 1);
        std::uint32_t at = 0;
        for (std::size_t r = 0; r < rings.size(); ++r)
          for (std::size_t i = 0; i < bottom[r].size(); ++i) (r == 0 ? outer : holes[r - 1]).push_back(at++);
        tris = triangulate_polygon_with_holes(pts, outer, holes);
      }
      if (tris.empty()) {
        diags.report(DiagKind::MeshInvalid, c.range, "cannot cap the slab of {}/{}: no triangulation of its face",
                     sec.name, c.name);
        continue;
      }
      improve_by_flips(pts, tris);
      std::vector<std::uint32_t> flat_bottom, flat_top;
      for (std::size_t r = 0; r < rings.size(); ++r) {
        flat_bottom.insert(flat_bottom.end(), bottom[r].begin(), bottom[r].end());
        flat_top.insert(flat_top.end(), top[r].begin(), top[r].end());
      }
      // Triangles are counter-clockwise in (u, v), and cross(u, v) is the normal.
      const TriangleOrigin cap{TrianglePass::Cap, tube, static_cast<std::uint32_t>(k)};
      for (const Tri& tr : tris) {
        mesh.add_triangle({flat_bottom[tr[0]], flat_bottom[tr[2]], flat_bottom[tr[1]]}, cap);
        mesh.add_triangle({flat_top[tr[0]], flat_top[tr[1]], flat_top[tr[2]]}, cap);
      }
    }
  }
}

}  // namespace sdl
