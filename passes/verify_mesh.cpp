// verify-mesh: runs the project's mesh checker on what the passes built, so
// that no mesh leaves sdlc unverified: watertight (unless caps were turned
// off), manifold, outward, data points only. fit-surface, which may follow,
// checks its fitted mesh the same way (verify_unit_mesh).
#include "passes/pass.hpp"

namespace sdl {

MeshCheckOptions unit_check_options(const Unit& unit, const CompileOptions& options) {
  MeshCheckOptions check;
  check.require_closed = options.caps != CapMode::None;
  check.threads = options.threads;
  // Slabs, half-slab ends and fitting add points (Loop also moves the data
  // points); each says how many.
  check.allow_added_vertices =
      slabs_lone(unit.stack, options) || options.ends == EndsMode::HalfSlab || unit.flat_report.has_value() ||
      unit.band_points > 0;
  return check;
}

void verify_unit_mesh(Unit& unit, const CompileOptions& options, DiagnosticEngine& diags, std::string_view what) {
  unit.mesh_report = check_compacted_mesh(unit.stack.mesh, unit_check_options(unit, options));
  report_mesh_check(unit, diags, what);
}

void report_mesh_check(const Unit& unit, DiagnosticEngine& diags, std::string_view what) {
  if (unit.mesh_report.ok()) return;
  auto d = diags.report(DiagKind::MeshInvalid, SourceRange{}, "{} built from {} fails the mesh check", what,
                        unit.source ? unit.source->name() : std::string("the input"));
  for (const auto& p : unit.mesh_report.problems) d.note(SourceRange{}, p);
}

void run_verify_mesh(Unit& unit, const CompileOptions& options, DiagnosticEngine& diags) {
  // No triangles is not a mesh the checker rejected but input that describes
  // no solid: the user's to fix, under its own code.
  if (unit.stack.mesh.triangles.empty()) {
    diags.report(DiagKind::NothingToMesh, SourceRange{},
                 "nothing to mesh in {}: no contour is linked to a contour of a neighbouring section (a surface "
                 "needs at least two sections; --lone=slab extrudes such contours into slabs)",
                 unit.source ? unit.source->name() : std::string("the input"));
    return;
  }
  // No trim here: the contours' arrays, most of what the passes before
  // leave freed, went back whole with their pool (ir::release_contour_points,
  // runtime/pool.hpp). A trim of the rest cost the tree 25 ms of CPU and
  // lowered no workload's peak by more than 1.2 MB.
  verify_unit_mesh(unit, options, diags, "the mesh");
}

}  // namespace sdl
