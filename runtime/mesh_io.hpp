// Mesh back ends and readers: OBJ and PLY (ASCII, binary little-endian).
// Writers produce bytes in memory; the driver writes files atomically.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "runtime/mesh.hpp"

namespace sdl {

struct ObjOptions {
  bool normals = false;  // per-vertex normals (area-weighted)
};
std::string write_obj(const Mesh& mesh, const ObjOptions& options = {});

enum class PlyEncoding : std::uint8_t { Ascii, BinaryLittleEndian };
struct PlyOptions {
  PlyEncoding encoding = PlyEncoding::BinaryLittleEndian;
  bool double_precision = true;  // float64 positions, else float32
  bool tube_ids = true;          // per-face `tube` property
};
std::string write_ply(const Mesh& mesh, const PlyOptions& options = {});

// Readers for `sdlc check-mesh`: positions and triangles only (polygons with
// more sides are fan-split). On failure, returns nullopt and sets `error`
// to a message with the line or byte where the file is wrong.
std::optional<Mesh> read_ply(std::string_view bytes, std::string& error);
std::optional<Mesh> read_obj(std::string_view text, std::string& error);

}  // namespace sdl
