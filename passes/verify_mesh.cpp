// verify-mesh: the last pass of every compilation. Runs the project's mesh
// checker on what the passes built, so that no mesh leaves sdlc unverified:
// watertight (unless caps were turned off), manifold, outward, data points only.
#include "passes/pass.hpp"

namespace sdl {

void run_verify_mesh(Unit& unit, const CompileOptions& options, DiagnosticEngine& diags) {
  if (unit.stack.mesh.triangles.empty()) {
    diags.report(DiagKind::MeshInvalid, SourceRange{},
                 "nothing to mesh in {}: no contour is linked to a contour of a neighbouring section (a surface "
                 "needs at least two sections; --lone=slab extrudes such contours into slabs)",
                 unit.source ? unit.source->name() : std::string("the input"));
    return;
  }
  MeshCheckOptions check;
  check.require_closed = options.caps != CapMode::None;
  check.threads = options.threads;
  check.allow_added_vertices = options.lone == LoneMode::Slab || options.ends == EndsMode::HalfSlab;
  Mesh storage;
  unit.mesh_report = check_mesh(compacted(unit.stack.mesh, storage), check);
  if (unit.mesh_report.ok()) return;
  auto d = diags.report(DiagKind::MeshInvalid, SourceRange{},
                        "the mesh built from {} fails the mesh check",
                        unit.source ? unit.source->name() : std::string("the input"));
  for (const auto& p : unit.mesh_report.problems) d.note(SourceRange{}, p);
}

}  // namespace sdl
