// The mesh checker: the project's own judge of every mesh it writes.
// Watertight, manifold, consistently oriented with positive volume, no
// degenerate triangles, no self-intersections (exact predicates), made of
// data points only; plus area, volume, components, Euler characteristic, genus.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/mesh/mesh.hpp"

namespace sdl {

struct MeshCheckOptions {
  bool require_closed = true;           // false: boundary loops are reported, not failures
  bool check_self_intersections = true; // exact, for meshes up to ~1e5-1e6 triangles
  // Before the pair search, try the linear proof for layered meshes
  // (runtime/mesh/layered_check.hpp); the same report either way.
  bool layered_proof = true;
  bool allow_added_vertices = false;
  bool allow_unused_vertices = false;   // true: unused vertices are counted, not failures
  // How many intersecting pairs the report lists (the smallest indices);
  // fit-surface asks for all (SIZE_MAX) to settle every crossing in one round.
  std::size_t pairs_kept = 16;
  unsigned threads = 0;                 // for every pass that splits; 0 = all cores; same report
};

struct TubeStats {
  std::string name;
  std::size_t triangles = 0;
  double area = 0;
  double volume = 0;  // signed contribution to the enclosed volume
};

// One connected component (triangles joined through shared edges).
struct ComponentStats {
  std::size_t triangles = 0;
  std::uint32_t first_triangle = 0;
  long euler = 0;     // V - E + F of the component alone
  long genus = -1;    // -1 unless closed, manifold and orientable
  double area = 0;
  double volume = 0;  // signed; the inner wall of a hollow solid is negative
};

struct MeshReport {
  std::size_t vertices = 0;        // referenced vertices
  std::size_t unused_vertices = 0;
  std::size_t added_vertices = 0;
  std::size_t triangles = 0;
  std::size_t edges = 0;
  std::size_t boundary_edges = 0;
  std::size_t boundary_loops = 0;
  std::size_t nonmanifold_edges = 0;    // in 3 or more triangles
  std::size_t nonmanifold_vertices = 0; // fan around the vertex not one disc/half-disc
  std::size_t misoriented_edges = 0;    // neighbours traverse the shared edge the same way
  std::size_t degenerate_triangles = 0; // repeated index or zero area (exact)
  std::size_t self_intersections = 0;   // pairs of non-adjacent triangles that intersect
  std::size_t invalid_triangles = 0;    // a vertex index out of range; ignored otherwise
  std::size_t nonfinite_vertices = 0;   // referenced, with a NaN or infinite coordinate
  bool self_intersections_checked = false;
  bool self_intersections_proven_layered = false;  // decided by the layered proof, no pair search
  // The first options.pairs_kept intersecting pairs (smallest triangle indices first), each {i, j} with i < j.
  std::vector<std::array<std::uint32_t, 2>> intersecting_pairs;
  std::size_t components = 0;
  long euler = 0;          // V - E + F
  long genus = -1;         // sum over components; -1 unless each is closed, manifold, orientable
  double area = 0;
  double volume = 0;       // enclosed volume (divergence theorem); > 0 when outward
  std::vector<ComponentStats> component_stats;  // ordered by first triangle
  std::vector<TubeStats> tubes;  // one per tube name, plus "(no tube)" for out-of-range tube indices
  std::vector<std::string> problems;  // one human-readable line per failure kind

  bool ok() const { return problems.empty(); }
};

// Checks everything above. Topology is O(n) in the number of triangles: each
// vertex's fan (its triangles) gives its edges and its link, with a sort only
// where the fan is not a closed, consistently oriented disc. Self-
// intersections: on a clean layered mesh (runtime/mesh/layered_check.hpp) first
// the linear proof; otherwise, or when it cannot prove, a bounding-volume
// hierarchy over a Morton order and exact predicates, O(n log n + k) for k
// pairs with overlapping boxes. The per-triangle and per-vertex passes and
// the pair search run on `threads` threads. For the 1.6e6-triangle tube of
// bench/mesh_driver: 0.1 s CPU for topology and geometry, as much for the
// layered proof (the pair search alone, with layered_proof off, 1.0 s wall).
// Fans of long thin triangles sharing a vertex give O(fan^2) pairs.
// Triangles with out-of-range indices are counted and ignored; repeated-index
// triangles are degenerate and take no part in topology; zero-area and
// non-finite triangles take no part in intersection tests.
MeshReport check_mesh(const Mesh& mesh, const MeshCheckOptions& options = {});

// The report of check_mesh(compacted(mesh)), what the back ends write,
// without compacting when the mesh passes: its unused vertices are allowed,
// then taken out of the counts (the mesh of a compile with contours linked to
// nothing has some, and its copy would add a fifth to the checker's peak). A
// failing mesh is checked again on the compacted copy, so that its problems
// number vertices as the written mesh does. O(size) more than check_mesh.
MeshReport check_compacted_mesh(const Mesh& mesh, const MeshCheckOptions& options = {});

// Multi-line human-readable report (what `sdlc --stats` and `check-mesh` print),
// ending with `mesh check: ok` or `mesh check: FAILED` and one line per problem. O(size).
std::string format_report(const MeshReport& report);

}  // namespace sdl
