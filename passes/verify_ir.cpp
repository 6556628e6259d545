// The IR verifier behind --verify-each: cheap structural invariants checked
// after every pass, so a pass that breaks the IR is named at once instead of
// surfacing later as a bad mesh.
#include <fmt/format.h>

#include "passes/pass.hpp"

namespace sdl {

std::string verify_ir(const Unit& unit) {
  const auto& st = unit.stack;
  const auto& mesh = st.mesh;
  const auto nv = mesh.positions.size();
  if (mesh.origins.size() != nv || mesh.added.size() != nv)
    return fmt::format("mesh arrays disagree: {} positions, {} origins, {} added flags", nv, mesh.origins.size(),
                       mesh.added.size());
  if (mesh.triangle_origins.size() != mesh.triangles.size())
    return fmt::format("{} triangles but {} triangle origins", mesh.triangles.size(), mesh.triangle_origins.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (auto v : mesh.triangles[t])
      if (v >= nv) return fmt::format("triangle {} refers to vertex {} of {}", t, v, nv);
    auto tube = mesh.triangle_origins[t].tube;
    if (tube >= mesh.tube_names.size())
      return fmt::format("triangle {} belongs to tube {} of {}", t, tube, mesh.tube_names.size());
  }
  for (std::size_t k = 0; k < st.sections.size(); ++k) {
    const auto& sec = st.sections[k];
    for (std::size_t i = 0; i < sec.contours.size(); ++i) {
      const auto& c = sec.contours[i];
      if (st.contour_points_released) continue;  // the mesh alone holds them
      if (c.file_index.size() != c.points.size() || c.point_offsets.size() != c.points.size())
        return fmt::format("{}/{}: point arrays disagree", sec.name, c.name);
      if (nv == 0) continue;  // vertices are laid out by normalize
      if (c.first_vertex + c.points.size() > nv)
        return fmt::format("{}/{}: vertices {}..{} beyond the mesh's {}", sec.name, c.name, c.first_vertex,
                           c.first_vertex + c.points.size(), nv);
      for (std::size_t j = 0; j < c.points.size(); ++j) {
        const auto& o = mesh.origins[c.first_vertex + j];
        // A data point's vertex is at the point unless a pass moved it and flagged it added (--fit=approximating).
        if (o.section != k || o.contour != i || o.point != c.file_index[j] ||
            (!(mesh.positions[c.first_vertex + j] == c.points[j]) && !mesh.added[c.first_vertex + j]))
          return fmt::format("{}/{}: vertex {} is not point {}", sec.name, c.name, c.first_vertex + j, j);
      }
    }
    for (const auto& b : sec.bridges) {
      if (b.a >= sec.contours.size() || b.b >= sec.contours.size())
        return fmt::format("section {}: a bridge names a contour out of range", sec.name);
      if (b.has_points && !st.contour_points_released &&
          (b.a_point >= sec.contours[b.a].points.size() || b.b_point >= sec.contours[b.b].points.size()))
        return fmt::format("section {}: a bridge point is out of range", sec.name);
    }
  }
  for (const auto& l : st.links) {
    if (l.lower_section + 1 >= st.sections.size()) return "a link starts at the last section";
    for (auto c : l.lower)
      if (c >= st.sections[l.lower_section].contours.size()) return "a link names a contour out of range";
    for (auto c : l.upper)
      if (c >= st.sections[l.lower_section + 1].contours.size()) return "a link names a contour out of range";
  }
  return {};
}

}  // namespace sdl
