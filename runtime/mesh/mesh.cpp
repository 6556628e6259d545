#include "runtime/mesh/mesh.hpp"

#include <algorithm>

namespace sdl {

const Mesh& compacted(const Mesh& mesh, Mesh& storage) {
  std::vector<std::uint8_t> used(mesh.positions.size(), 0);
  for (const auto& t : mesh.triangles)
    for (auto v : t)
      if (v < used.size()) used[v] = 1;
  if (std::find(used.begin(), used.end(), 0) == used.end()) return mesh;
  storage = compact_mesh(mesh);
  return storage;
}

Mesh compact_mesh(const Mesh& mesh) {
  constexpr std::uint32_t unused = 0xFFFFFFFFu;
  std::vector<std::uint32_t> remap(mesh.positions.size(), unused);
  for (const auto& t : mesh.triangles)
    for (auto v : t)
      if (v < remap.size()) remap[v] = 0;
  std::size_t used = 0;
  for (auto r : remap) used += r != unused;
  Mesh out;
  out.tube_names = mesh.tube_names;
  out.positions.reserve(used);
  out.origins.reserve(used);
  out.added.reserve(used);
  for (std::uint32_t v = 0; v < remap.size(); ++v)
    if (remap[v] != unused) {
      remap[v] = out.add_vertex(mesh.positions[v], mesh.origins[v], mesh.added[v] != 0);
      if (mesh.normals.size() == mesh.positions.size()) out.normals.push_back(mesh.normals[v]);
    }
  out.triangles.reserve(mesh.triangles.size());
  out.triangle_origins = mesh.triangle_origins;
  for (const auto& t : mesh.triangles) {
    Triangle r = t;
    for (auto& v : r) v = v < remap.size() ? remap[v] : v;
    out.triangles.push_back(r);
  }
  return out;
}

}  // namespace sdl
