// VTK XML PolyData (.vtp) back end, for ParaView, 3D Slicer and VTK scripts.
#pragma once
#include <string>

#include "runtime/mesh/mesh.hpp"

namespace sdl {

// An ASCII .vtp file: Points (Float64, the shortest text that reads back to
// the same double), the triangles as Polys (Int64 connectivity and offsets),
// cell data `tube` (Int32: the tube, i.e. connected object, each triangle
// belongs to; the one id the mesh records per triangle, as PLY's `tube`
// property) and field data `tube_names` (String, one per tube id).
// Linear in the size of the mesh.
std::string write_vtp(const Mesh& mesh);

}  // namespace sdl
