// VTK XML PolyData writer, ASCII: every reader of VTK's XML formats takes
// it, and no base64 or compression is needed to produce it.
#include "runtime/mesh/mesh_vtp.hpp"

#include <fmt/compile.h>
#include <fmt/format.h>
#include <iterator>

namespace sdl {

std::string write_vtp(const Mesh& mesh) {
  const std::size_t nv = mesh.positions.size(), nt = mesh.triangles.size();
  std::string out;
  out.reserve(1024 + nv * 60 + nt * 48);
  auto it = std::back_inserter(out);
  fmt::format_to(it,
                 "<?xml version=\"1.0\"?>\n"
                 "<!-- sdlc mesh: {} vertices, {} triangles -->\n"
                 "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
                 "<PolyData>\n",
                 nv, nt);
  // Names as VTK writes string arrays in ASCII: each character's code, a 0 after each name.
  if (!mesh.tube_names.empty()) {
    fmt::format_to(it,
                   "<FieldData>\n<Array type=\"String\" Name=\"tube_names\" NumberOfTuples=\"{}\" format=\"ascii\">\n",
                   mesh.tube_names.size());
    for (const auto& name : mesh.tube_names) {
      for (unsigned char c : name) fmt::format_to(it, FMT_COMPILE("{} "), static_cast<unsigned>(c));
      out += "0\n";
    }
    out += "</Array>\n</FieldData>\n";
  }
  fmt::format_to(it,
                 "<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
                 "NumberOfPolys=\"{}\">\n",
                 nv, nt);
  out += "<Points>\n<DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Vec3& p : mesh.positions) fmt::format_to(it, FMT_COMPILE("{} {} {}\n"), p.x, p.y, p.z);
  out += "</DataArray>\n</Points>\n<Polys>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const Triangle& t : mesh.triangles) fmt::format_to(it, FMT_COMPILE("{} {} {}\n"), t[0], t[1], t[2]);
  out += "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t t = 0; t < nt; ++t) fmt::format_to(it, FMT_COMPILE("{}\n"), 3 * (t + 1));
  out += "</DataArray>\n</Polys>\n<CellData Scalars=\"tube\">\n";
  out += "<DataArray type=\"Int32\" Name=\"tube\" format=\"ascii\">\n";
  for (std::size_t t = 0; t < nt; ++t)
    fmt::format_to(it, FMT_COMPILE("{}\n"), t < mesh.triangle_origins.size() ? mesh.triangle_origins[t].tube : 0u);
  out += "</DataArray>\n</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return out;
}

}  // namespace sdl
