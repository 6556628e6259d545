// The mesh checker: the project's own judge of every mesh it writes.
// Watertight, manifold, consistently oriented with positive volume, no
// degenerate triangles, no self-intersections (exact predicates), made of
// data points only; plus area, volume, components, Euler characteristic, genus.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/mesh.hpp"

namespace sdl {

struct MeshCheckOptions {
  bool require_closed = true;           // false: boundary loops are reported, not failures
  bool check_self_intersections = true; // exact, for meshes up to ~1e5-1e6 triangles
  bool allow_added_vertices = false;
};

struct TubeStats {
  std::string name;
  std::size_t triangles = 0;
  double area = 0;
  double volume = 0;  // signed contribution to the enclosed volume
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
  std::size_t components = 0;
  long euler = 0;          // V - E + F
  long genus = -1;         // per closed orientable surface; -1 when not closed
  double area = 0;
  double volume = 0;       // enclosed volume (divergence theorem); > 0 when outward
  std::vector<TubeStats> tubes;
  std::vector<std::string> problems;  // one human-readable line per failure kind

  bool ok() const { return problems.empty(); }
};

MeshReport check_mesh(const Mesh& mesh, const MeshCheckOptions& options = {});

// Multi-line human-readable report (what `sdlc --stats` and `check-mesh` print).
std::string format_report(const MeshReport& report);

}  // namespace sdl
