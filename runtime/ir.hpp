// The contour IR every pass after the front end speaks: sections of contours
// as point arrays with their origins, the bridges and links the passes
// decide, and the mesh they build. Passes add to it; none goes back to text.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/mesh/mesh.hpp"
#include "runtime/pool.hpp"
#include "runtime/source.hpp"
#include "runtime/geometry/vec.hpp"

namespace sdl::ir {

enum class Direction : std::uint8_t { Next, Prev };

// Contour::tube of a contour that belongs to no tube (linked to nothing).
inline constexpr std::uint32_t kNoTube = 0xFFFFFFFFu;

// A least-squares plane: origin on the plane, unit normal, and an
// orthonormal in-plane basis (u, v) with cross(u, v) == normal.
struct Plane {
  Vec3 origin;
  Vec3 normal{0, 0, 1};
  Vec3 u{1, 0, 0};
  Vec3 v{0, 1, 0};
  Vec2 project(Vec3 p) const { return {dot(p - origin, u), dot(p - origin, v)}; }
  double distance(Vec3 p) const { return dot(p - origin, normal); }
};

struct Contour {
  std::string name;
  // The three from Stack::contour_pool when lowered (runtime/pool.hpp).
  PooledVector<Vec3> points;
  // For each point, its 0-based index as written in the file (points may have
  // been dropped, e.g. a repeated closing point, or reversed by orientation).
  PooledVector<std::uint32_t> file_index;
  // Source offset of each point as written (parallel to points).
  PooledVector<std::uint32_t> point_offsets;
  SourceRange range;       // the whole CONTOUR block
  SourceRange name_range;  // the contour's name
  bool reversed = false;   // orientation was flipped by normalisation
  int depth = 0;           // nesting depth in its section: odd = hole
  int parent = -1;         // enclosing contour (index in the section), -1 if none
  // First mesh vertex of this contour's points (vertex = first_vertex + i).
  std::uint32_t first_vertex = 0;
  // The tube (index into Mesh::tube_names) this contour belongs to, or
  // kNoTube when it is linked to nothing and makes no surface.
  std::uint32_t tube = 0;
};

// A bridge joins point a_point of contour a to point b_point of contour b in
// the same section, for tiling toward the next or previous section.
struct Bridge {
  Direction direction = Direction::Next;
  std::uint32_t a = 0, a_point = 0;  // contour index, point index (IR, after normalisation)
  std::uint32_t b = 0, b_point = 0;
  bool automatic = false;  // chosen by the compiler; `why` says how
  bool has_points = true;  // false for `{ ADJNEXT { C1 } }` until a pass chooses
  std::string why;
  SourceRange range;
};

struct Section {
  std::string name;
  std::vector<Contour> contours;
  std::vector<Bridge> bridges;
  Plane plane;
  SourceRange range;
  SourceRange name_range;
};

// Between sections k and k+1: a group of contours of k tiled to a group of k+1.
struct Link {
  std::uint32_t lower_section = 0;
  std::vector<std::uint32_t> lower;  // contour indices in section k
  std::vector<std::uint32_t> upper;  // contour indices in section k+1
  std::uint32_t tube = 0;            // index into Mesh::tube_names
  // Composite rings written by lower-branches for a side with several
  // contours: mesh vertex ids, counter-clockwise in the section's plane; a
  // vertex at a single bridge appears twice. Empty for a one-contour side.
  std::vector<std::uint32_t> lower_ring;
  std::vector<std::uint32_t> upper_ring;
};

// The planar polygon between two bridged contours (paper, Figure 4): it is
// not part of the composite and is triangulated in its section's plane.
struct Canyon {
  std::uint32_t section = 0;
  std::uint32_t link = 0;              // the link whose composite skips it
  std::vector<std::uint32_t> ring;     // mesh vertex ids, counter-clockwise in the plane
  bool faces_up = false;               // the surface lies below it (an ADJPREV composite)
  std::uint32_t tube = 0;
};

struct Stack {
  // The pool of the contours' arrays: the tree's when lowering wrote over
  // its points (lower_in_place), else lowering's own. First, so that it
  // goes last.
  std::shared_ptr<BlockPool> contour_pool;
  const SourceFile* source = nullptr;
  std::vector<Section> sections;
  // Unit vector from the first section toward the last: contours are
  // counter-clockwise seen from the tip of `up` after normalisation.
  Vec3 up{0, 0, 1};
  std::vector<Link> links;
  std::vector<Canyon> canyons;
  Mesh mesh;
  // Set by release_contour_points: the contours' point arrays are empty.
  bool contour_points_released = false;
};

// Frees every contour's points, file indices and source offsets once the
// mesh holds them (vertex first_vertex + i is point i, its origin the file
// index) and nothing after reads them: from verify-mesh on the passes and
// back ends read the mesh alone. The points were a sixth to a fifth of the
// peak, which is the checker's (bench/workload_driver's workloads).
inline void release_contour_points(Stack& s) {
  for (Section& sec : s.sections)
    for (Contour& c : sec.contours) {
      PooledVector<Vec3>().swap(c.points);
      PooledVector<std::uint32_t>().swap(c.file_index);
      PooledVector<std::uint32_t>().swap(c.point_offsets);
    }
  s.contour_pool.reset();  // one munmap a block
  s.contour_points_released = true;
}

// The mesh vertex ids of one side of a link, counter-clockwise: the contour's
// own vertices, or the composite ring lower-branches built for a side of
// several contours (empty when it could not be built).
inline std::vector<std::uint32_t> side_ring(const Stack& s, const Link& link, bool upper) {
  const std::vector<std::uint32_t>& group = upper ? link.upper : link.lower;
  if (group.size() != 1) return upper ? link.upper_ring : link.lower_ring;
  const Contour& c = s.sections[link.lower_section + (upper ? 1 : 0)].contours[group[0]];
  std::vector<std::uint32_t> ids(c.points.size());
  for (std::uint32_t i = 0; i < ids.size(); ++i) ids[i] = c.first_vertex + i;
  return ids;
}

}  // namespace sdl::ir
