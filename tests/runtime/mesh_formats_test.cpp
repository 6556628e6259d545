// STL and VTP back ends: what a 3D printer's slicer or ParaView reads back
// is the mesh sdlc checked.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "runtime/mesh/mesh_check.hpp"
#include "runtime/mesh/mesh_stl.hpp"
#include "runtime/mesh/mesh_vtp.hpp"
#include "tests/runtime/mesh_test_shapes.hpp"
#include "tests/support_vtp.hpp"

using namespace sdl;

namespace {

// A torus with coordinates that need all 17 digits, in two tubes.
Mesh sample_mesh() {
  Mesh m = test::torus(12, 6, 2.0 / 3, 0.1);
  m.tube_names = {"outer wall", "inner"};
  for (std::size_t i = 0; i < m.triangles.size(); ++i) m.triangle_origins[i].tube = i < 72 ? 0 : 1;
  return m;
}

// See mesh_io_test.cpp: volatile keeps GCC from folding the rounding away.
double to_float(double x) {
  volatile float f = static_cast<float>(x);
  return f;
}

Mesh read_stl_ok(const std::string& bytes) {
  std::string error;
  auto m = read_stl(bytes, error);
  INFO(error);
  REQUIRE(m);
  return *m;
}

std::string stl_error(std::string_view bytes) {
  std::string error;
  CHECK_FALSE(read_stl(bytes, error));
  CHECK(!error.empty());
  return error;
}

// Every triangle of `back` has, corner by corner, the positions `round` gives
// the original's: the same surface, whatever the vertex numbering.
void same_surface(const Mesh& m, const Mesh& back, double (*round)(double)) {
  REQUIRE(back.triangles.size() == m.triangles.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = m.positions[m.triangles[t][k]], q = back.positions[back.triangles[t][k]];
      CHECK(q.x == round(p.x));
      CHECK(q.y == round(p.y));
      CHECK(q.z == round(p.z));
    }
}

}  // namespace

TEST_CASE("binary STL: 84 + 50 bytes a triangle, float32 corners welded back into the vertices", "[mesh_stl]") {
  const Mesh m = sample_mesh();
  const std::string bytes = write_stl(m);
  REQUIRE(bytes.size() == 84 + 50 * m.triangles.size());
  CHECK(bytes.rfind("sdlc mesh: 72 vertices, 144 triangles", 0) == 0);  // never "solid": not ASCII
  std::uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);
  CHECK(n == m.triangles.size());
  const Mesh back = read_stl_ok(bytes);
  CHECK(back.positions.size() == m.positions.size());
  same_surface(m, back, to_float);
  auto report = check_mesh(back);
  CHECK(report.ok());
  CHECK(report.genus == 1);
  CHECK(report.volume == Approx(check_mesh(m).volume).epsilon(1e-6));
}

TEST_CASE("ASCII STL keeps every double exactly", "[mesh_stl]") {
  const Mesh m = sample_mesh();
  const std::string text = write_stl(m, {StlEncoding::Ascii});
  CHECK(text.rfind("solid sdlc\nfacet normal ", 0) == 0);
  CHECK(text.size() >= 14);
  CHECK(text.substr(text.size() - 14) == "endsolid sdlc\n");
  const Mesh back = read_stl_ok(text);
  CHECK(back.positions.size() == m.positions.size());
  same_surface(m, back, [](double x) { return x; });
  CHECK(back.tube_names == std::vector<std::string>{"sdlc"});
  CHECK(check_mesh(back).ok());
}

TEST_CASE("STL normals are unit and point outward", "[mesh_stl]") {
  const Mesh cube = test::cube(2);
  const Mesh back = read_stl_ok(write_stl(cube, {StlEncoding::Ascii}));
  CHECK(check_mesh(back).volume == Approx(8));
  const std::string bytes = write_stl(cube);
  for (std::size_t t = 0; t < cube.triangles.size(); ++t) {
    float n[3], a[3];
    std::memcpy(n, bytes.data() + 84 + 50 * t, 12);
    std::memcpy(a, bytes.data() + 84 + 50 * t + 12, 12);
    CHECK(n[0] * n[0] + n[1] * n[1] + n[2] * n[2] == Approx(1));
    // The cube spans [0, 2]^3: outward is away from its centre.
    const Vec3 c = (1.0 / 3) * (cube.positions[cube.triangles[t][0]] + cube.positions[cube.triangles[t][1]] +
                                cube.positions[cube.triangles[t][2]]);
    CHECK(dot(Vec3{n[0], n[1], n[2]}, c - Vec3{1, 1, 1}) > 0);
  }
}

TEST_CASE("the STL reader welds by exact coordinates only", "[mesh_stl]") {
  const std::string text =
      "solid a\n"
      "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n endloop\nendfacet\n"
      "facet normal 0 0 1\n outer loop\n  vertex -0 0 0\n  vertex 1.0000000000000002 0 0\n  vertex 0 1e0 0\n"
      " endloop\nendfacet\n"
      "endsolid a\n"
      "solid second part\n"
      "facet normal 0 0 0\n outer loop\n  vertex 0 0 0\n  vertex 0 0 1\n  vertex +1 0 0\n endloop\nendfacet\n"
      "endsolid second part\n";
  const Mesh m = read_stl_ok(text);
  CHECK(m.positions.size() == 5);  // -0 is 0, 1e0 is 1; 1 + 2^-52 is not 1
  CHECK(m.triangles[0] == Triangle{0, 1, 2});
  CHECK(m.triangles[1] == Triangle{0, 3, 2});
  CHECK(m.triangles[2] == Triangle{0, 4, 1});
  CHECK(m.tube_names == std::vector<std::string>{"a", "second part"});
  CHECK(m.triangle_origins[2].tube == 1);
}

TEST_CASE("malformed STL files are errors that say where", "[mesh_stl]") {
  CHECK(stl_error("") == "line 1: not an STL file (neither binary nor 'solid ...')");
  CHECK(stl_error("ply\nformat ascii 1.0\n") == "line 1: not an STL file (neither binary nor 'solid ...')");
  // A binary file cut short is not binary; read as text, it is no STL either.
  std::string bin = write_stl(test::cube());
  bin.resize(bin.size() - 1);
  CHECK(stl_error(bin).rfind("line 1: not an STL file", 0) == 0);
  const std::string facet = "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n";
  CHECK(stl_error("solid x\n" + facet + "  vertex 0 one 0\n") == "line 6: 'one' is not a number");
  CHECK(stl_error("solid x\n" + facet) == "line 5: the file ends where 'vertex' should be");
  CHECK(stl_error("solid x\n" + facet + "  vertex 0 1 0\n endloop\nendfacet\n") ==
        "line 8: the file ends inside a solid (no 'endsolid')");
  CHECK(stl_error("solid x\nfacet normal 0 0 1\n inner loop\n") == "line 3: expected 'outer', found 'inner'");
  CHECK(stl_error("solid x\nendsolid x\ngarbage\n") == "line 3: expected 'solid' or the end of the file, found 'garbage'");
}

TEST_CASE("VTP: points exactly, triangles in order, the tube of each as cell data", "[mesh_vtp]") {
  const Mesh m = sample_mesh();
  const std::string xml = write_vtp(m);
  CHECK(xml.rfind("<?xml version=\"1.0\"?>\n", 0) == 0);
  CHECK(xml.find("<VTKFile type=\"PolyData\"") != std::string::npos);
  CHECK(xml.find("NumberOfPoints=\"72\"") != std::string::npos);
  CHECK(xml.find("NumberOfPolys=\"144\"") != std::string::npos);
  std::string error;
  auto back = test::read_vtp(xml, error);
  INFO(error);
  REQUIRE(back);
  CHECK(back->positions == m.positions);
  CHECK(back->triangles == m.triangles);
  CHECK(back->tube_names == m.tube_names);
  for (std::size_t t = 0; t < m.triangles.size(); ++t) CHECK(back->triangle_origins[t].tube == m.triangle_origins[t].tube);
}

TEST_CASE("VTP of a mesh without tube names has no names, and still a tube per cell", "[mesh_vtp]") {
  const Mesh m = test::tetrahedron();
  const std::string xml = write_vtp(m);
  CHECK(xml.find("tube_names") == std::string::npos);
  std::string error;
  auto back = test::read_vtp(xml, error);
  REQUIRE(back);
  CHECK(back->triangles == m.triangles);
  CHECK(check_mesh(*back).volume == Approx(check_mesh(m).volume));
}
