// STL back end and reader (binary and ASCII), for 3D printing and CAD.
// STL stores each triangle's three corners by value, with no shared
// vertices and no tube ids: the reader welds corners back into vertices by
// exact coordinates.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "runtime/mesh/mesh.hpp"

namespace sdl {

enum class StlEncoding : std::uint8_t { Binary, Ascii };
struct StlOptions {
  StlEncoding encoding = StlEncoding::Binary;
};

// Binary: an 80-byte header ("sdlc mesh: V vertices, T triangles", never
// starting with "solid"), the triangle count, then per triangle its unit
// normal and corners as float32 and a zero attribute word. ASCII: one
// `solid sdlc` with a facet per triangle, coordinates in the shortest form
// that reads back to the same double. Linear in the size of the mesh.
std::string write_stl(const Mesh& mesh, const StlOptions& options = {});

// Either encoding (binary when the size is exactly 84 + 50 x the count in
// its header, else ASCII, which must begin with `solid`). Corners with the
// same coordinates (bit for bit, -0 = +0) become one vertex, numbered in
// order of first use; normals are ignored. Each ASCII `solid` becomes a
// tube named as it is. On failure, nullopt and `error` says where ("line 7:
// ...", "byte 84: ..."). Memory is bounded by the input size.
std::optional<Mesh> read_stl(std::string_view bytes, std::string& error);

}  // namespace sdl
