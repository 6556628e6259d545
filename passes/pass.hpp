// What every pass sees: the unit being compiled (syntax tree and IR), the
// options, and the diagnostics engine. Each pass is one file in passes/ with
// one entry point of type PassFn, listed in passes/registry.def.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "grammar/ast.hpp"
#include "runtime/diagnostics.hpp"
#include "runtime/ir.hpp"
#include "runtime/mesh/mesh_check.hpp"
#include "runtime/tiling/tiling.hpp"

namespace sdl {

enum class CapMode : std::uint8_t { Flat, None };

// Where a tube's flat end lies (passes/surface/cap_ends.cpp): in its end
// contour's plane, or moved out by half the spacing to the neighbouring
// section, as radiotherapy planning systems give each end contour half a
// slice of thickness (adds the moved cap's points).
enum class EndsMode : std::uint8_t { Contour, HalfSlab };

// Contours linked to nothing in either neighbouring section: left out
// (warned), or each extruded into a slab (passes/topology/extrude_lone.cpp);
// Auto (sdlc's default): under --infer, slabs for an imported object with
// a section thickness of which no contour links (one traced in a single
// section, which would otherwise make nothing), with a warning; else Skip.
enum class LoneMode : std::uint8_t { Skip, Slab, Auto };

// The evaluation function that edge flips minimise in canyon triangulations.
enum class CanyonScore : std::uint8_t {
  Delaunay,     // the larger circumradius of the two triangles
  CrossCanyon,  // the same, tripled for a triangle with all corners on one wall
};

// How contours of consecutive sections are put in correspondence
// (passes/input/infer_correspondence.cpp): by name as written, or inferred.
enum class InferMethod : std::uint8_t { Name, Mst, Cylinders, Overlap, Auto };
std::optional<InferMethod> infer_method_from_name(std::string_view name);
std::string_view infer_method_name(InferMethod method);

// --repair: whether repair-contours (passes/input/repair_contours.cpp) fixes
// self-crossing and overlapping contours, with a warning each, or whether
// they stay the checker's errors.
enum class RepairMode : std::uint8_t { None, Auto };
// Surface fitting (passes/surface/fit_surface.cpp): none (the flat mesh),
// interpolating (modified butterfly) or approximating (Loop).
enum class FitMode : std::uint8_t { None, Interpolating, Approximating };
// A flat cap's rim: a crease, the cap rising to a dome where the last band
// says the solid closes (runtime/mesh/cap_domes.hpp), planar elsewhere;
// a crease, every cap planar; or smooth.
enum class FitCaps : std::uint8_t { Dome, Crease, Smooth };

struct FitOptions {
  FitMode mode = FitMode::None;
  unsigned levels = 2;
  FitCaps caps = FitCaps::Dome;
  bool normals = false;  // compute limit normals (--normals)
  // Slide new points to the height of their linear position, so that a stack
  // of parallel sections stays layered (see runtime/mesh/subdivision.hpp).
  bool keep_layers = true;
};

struct CompileOptions {
  TilingOptions tiling;
  CapMode caps = CapMode::Flat;
  EndsMode ends = EndsMode::Contour;
  CanyonScore canyon_score = CanyonScore::Delaunay;
  InferMethod infer = InferMethod::Name;
  // --auto-bridges: where the linking rule is ambiguous, link-contours adds
  // the missing bridge (points chosen by lower-branches) with a remark.
  bool auto_bridges = false;
  LoneMode lone = LoneMode::Skip;
  // --slab-thickness; 0: the importer's section thickness, else half the
  // spacing to the nearest neighbouring section.
  double slab_thickness = 0;
  double import_thickness = 0;  // from the importer, 0 when unknown
  bool verify_each = false;
  unsigned threads = 0;  // 0 = hardware concurrency
  RepairMode repair = RepairMode::None;
  // --no-added-points: where a band needs mend-bands' construction, refuse
  // (an error naming the band) instead of adding its points.
  bool no_added_points = false;
  FitOptions fit;
};

// Whether extrude-lone makes slabs of this unit's lone contours (after link-contours).
bool slabs_lone(const ir::Stack& stack, const CompileOptions& options);

// Why a contour is in no tube, after "S0/c ": by name, or under --infer,
// where the names are inference's.
std::string unlinked_reason(const CompileOptions& options);

struct Unit {
  const SourceFile* source = nullptr;
  ast::File ast;
  ir::Stack stack;
  MeshReport mesh_report;  // written by verify-mesh, then by fit-surface for the fitted mesh
  std::optional<MeshReport> flat_report;  // the flat mesh's, kept by fit-surface when it fits
  // With --repair=auto: self-intersections and overlaps check left for
  // repair-contours instead of reporting them.
  std::size_t left_to_repair = 0;
  // Links whose band check-tiling could not keep from crossing itself, for
  // mend-bands; and the points mend-bands added (the checker allows them).
  std::vector<std::uint32_t> crossing_links;
  std::size_t band_points = 0;
  // Nothing reads the syntax tree after lower-to-ir (the pipeline frees it
  // then, PipelineOptions::release_front_end; its points go back whole with
  // its pool, runtime/pool.hpp). So infer-correspondence writes no
  // comment saying why each contour was linked (what `sdlc infer` prints):
  // a string per contour and the method's reason per link saved, the
  // diagnostics the same either way.
  bool tree_dropped_after_lowering = false;
  // Check's least-squares plane of each section whose contours are all
  // valid (fit_plane over their effective points, in order), for the
  // passes that fit the same points again (inference, normalize); empty
  // where unknown. Repair-contours, which moves points, runs check again.
  std::vector<std::optional<ir::Plane>> section_planes;
};

// The mesh checker on unit.stack.mesh, as verify-mesh runs it: the report
// goes to unit.mesh_report, a mesh-invalid error when it fails; `what`
// names the mesh in that error ("the mesh", "the fitted mesh").
void verify_unit_mesh(Unit& unit, const CompileOptions& options, DiagnosticEngine& diags, std::string_view what);
MeshCheckOptions unit_check_options(const Unit& unit, const CompileOptions& options);
// The mesh-invalid error for a failed unit.mesh_report (nothing when it passed).
void report_mesh_check(const Unit& unit, DiagnosticEngine& diags, std::string_view what);

// Structural invariants of the IR that every pass must keep (indices in
// range, one vertex per data point, links between consecutive sections).
// Returns an empty string when they hold, else what is broken.
std::string verify_ir(const Unit& unit);

using PassFn = void (*)(Unit&, const CompileOptions&, DiagnosticEngine&);

// Entry points (one per pass file).
void run_check(Unit&, const CompileOptions&, DiagnosticEngine&);
void run_repair_contours(Unit&, const CompileOptions&, DiagnosticEngine&);
void run_infer_correspondence(Unit&, const CompileOptions&, DiagnosticEngine&);
void run_lower_to_ir(Unit&, const CompileOptions&, DiagnosticEngine&);
void run_normalize(Unit&, const CompileOptions&, DiagnosticEngine&);
void run_link_contours(Unit&, const CompileOptions&, DiagnosticEngine&);
void run_lower_branches(Unit&, const CompileOptions&, DiagnosticEngine&);
void run_tile_contours(Unit&, const CompileOptions&, DiagnosticEngine&);
void run_check_tiling(Unit&, const CompileOptions&, DiagnosticEngine&);
void run_mend_bands(Unit&, const CompileOptions&, DiagnosticEngine&);
void run_triangulate_canyons(Unit&, const CompileOptions&, DiagnosticEngine&);
void run_cap_ends(Unit&, const CompileOptions&, DiagnosticEngine&);
void run_extrude_lone(Unit&, const CompileOptions&, DiagnosticEngine&);
void run_verify_mesh(Unit&, const CompileOptions&, DiagnosticEngine&);
void run_fit_surface(Unit&, const CompileOptions&, DiagnosticEngine&);

}  // namespace sdl
