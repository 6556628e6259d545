// Mesh back ends and readers: OBJ and PLY (ASCII, binary little-endian).
// Writers produce bytes in memory; the driver writes files atomically.
// Positions are written in the shortest form that reads back to the same
// double (or float); every call is linear in the size of the mesh or file.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "runtime/mesh/byte_sink.hpp"
#include "runtime/mesh/mesh.hpp"

namespace sdl {

struct ObjOptions {
  bool normals = false;  // per-vertex normals: Mesh::normals when set, else area-weighted
};
// A header comment, `v x y z` per vertex, then one `g <tube name>` group per
// tube (spaces in names become '_'; out-of-range tubes go last, in `g no_tube`)
// with 1-based `f a b c` (or `f a//a b//b c//c` with normals). No groups when
// the mesh has no tube names.
std::string write_obj(const Mesh& mesh, const ObjOptions& options = {});

enum class PlyEncoding : std::uint8_t { Ascii, BinaryLittleEndian };
struct PlyOptions {
  PlyEncoding encoding = PlyEncoding::BinaryLittleEndian;
  bool double_precision = true;  // float64 positions, else float32
  bool tube_ids = true;          // per-face `tube` property
  bool normals = false;          // nx, ny, nz per vertex: Mesh::normals when set, else area-weighted
};
// `comment tube <name>` per tube in order, `element vertex` (x, y, z[, nx, ny, nz]),
// `element face` (`list uchar uint vertex_indices`, then `int tube`).
std::string write_ply(const Mesh& mesh, const PlyOptions& options = {});
// The same bytes to a sink, its total size announced first; binary bodies
// go in pieces of a few hundred KiB, never as one block.
void write_ply(const Mesh& mesh, const PlyOptions& options, ByteSink& sink);
// write_ply(compacted(mesh), options, sink), the same bytes: a binary PLY
// without normals is streamed from `mesh` itself through a renumbering of its
// vertices (4 bytes a vertex, not a copy of the mesh); otherwise the copy.
void write_compacted_ply(const Mesh& mesh, const PlyOptions& options, ByteSink& sink);

// Readers for `sdlc check-mesh`: positions and triangles only (polygons with
// more sides are fan-split). On failure, returns nullopt and sets `error`
// to a message with the line or byte where the file is wrong ("line 12: ...",
// "byte 4096: ..."). No count in a file is trusted: memory is bounded by the
// input size. Tubes come back too: read_ply from `comment tube` lines and the
// `tube` face property, read_obj from `g` groups.
// read_ply: ascii, binary_little_endian, binary_big_endian; x/y/z of any
// numeric type, face lists of any integer type; other properties and
// elements are skipped. read_obj: `v`, `f` with a, a/b, a/b/c, a//c and
// negative indices, `g`; other statements are ignored.
std::optional<Mesh> read_ply(std::string_view bytes, std::string& error);
std::optional<Mesh> read_obj(std::string_view text, std::string& error);

}  // namespace sdl
