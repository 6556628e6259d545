// The mesh IR: index arrays whose vertices are the data points. Connectivity
// (triangles) is kept apart from geometry (positions); every vertex records
// which data point it is, every triangle which pass and tube made it.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/geometry/vec.hpp"

namespace sdl {

// Which data point a vertex is: indices into the stack (section, contour)
// and the point's 0-based index as written in the file.
struct VertexOrigin {
  std::uint32_t section = 0;
  std::uint32_t contour = 0;
  std::uint32_t point = 0;
};

enum class TrianglePass : std::uint8_t { Tile, Cap, Canyon, Other };

// Packed in 8 bytes, not 12: one is kept for every triangle from tiling to
// the writer, and at the checker's peak 4 bytes a triangle are 5% of the
// tube's. The pass takes two bits beside the section pair's 30: a file has
// fewer than 2^30 sections (offsets are 32-bit and a section takes more than
// 4 bytes of text); the tube keeps all 32 bits, as a mesh file read back may
// give any.
struct TriangleOrigin {
  TriangleOrigin() = default;
  TriangleOrigin(TrianglePass p, std::uint32_t t, std::uint32_t s) : tube(t), pass(p), section_pair(s) {}

  std::uint32_t tube = 0;                          // index into Mesh::tube_names
  TrianglePass pass : 2 = TrianglePass::Other;
  std::uint32_t section_pair : 30 = 0;             // lower section of the pair (caps: the capped section)
};
static_assert(sizeof(TriangleOrigin) == 8);

using Triangle = std::array<std::uint32_t, 3>;

struct Mesh {
  std::vector<Vec3> positions;
  std::vector<VertexOrigin> origins;  // parallel to positions
  std::vector<std::uint8_t> added;    // parallel to positions: 1 when a pass added the vertex
  std::vector<Triangle> triangles;    // counter-clockwise seen from outside
  std::vector<TriangleOrigin> triangle_origins;  // parallel to triangles
  std::vector<std::string> tube_names;
  // Optional per-vertex unit normals (fit-surface's limit normals, for
  // --normals); empty when none were computed, else parallel to positions.
  std::vector<Vec3> normals;

  std::uint32_t add_vertex(Vec3 p, VertexOrigin o, bool is_added = false) {
    positions.push_back(p);
    origins.push_back(o);
    added.push_back(is_added ? 1 : 0);
    return static_cast<std::uint32_t>(positions.size() - 1);
  }
  void add_triangle(Triangle t, TriangleOrigin o) {
    triangles.push_back(t);
    triangle_origins.push_back(o);
  }
  std::size_t added_vertex_count() const {
    std::size_t n = 0;
    for (auto a : added) n += a;
    return n;
  }
};

// The mesh without the vertices no triangle uses (e.g. the points of a
// contour that makes no surface), triangles renumbered; origins are kept.
// This is what the back ends write and the checker judges. O(V + F).
Mesh compact_mesh(const Mesh& mesh);

// `mesh` itself when every vertex is used (the usual case: no copy), else
// compact_mesh(mesh) kept in `storage`.
const Mesh& compacted(const Mesh& mesh, Mesh& storage);

}  // namespace sdl
