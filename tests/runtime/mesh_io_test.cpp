#include "runtime/mesh/mesh_io.hpp"

#include <catch2/catch.hpp>
#include <cstring>
#include <fmt/format.h>

#include "runtime/mesh/mesh_check.hpp"
#include "tests/runtime/mesh_test_shapes.hpp"

using namespace sdl;
using sdl::test::cube;
using sdl::test::torus;

namespace {

// A torus with coordinates that need all 17 digits, in two tubes.
Mesh sample_mesh() {
  Mesh m = torus(12, 6, 2.0 / 3, 0.1);
  m.tube_names = {"outer wall", "inner"};
  for (std::size_t i = 0; i < m.triangles.size(); ++i) m.triangle_origins[i].tube = i < 72 ? 0 : 1;
  return m;
}

Mesh read_ply_ok(const std::string& bytes) {
  std::string error;
  auto m = read_ply(bytes, error);
  INFO(error);
  REQUIRE(m);
  return *m;
}

std::string ply_error(std::string_view bytes) {
  std::string error;
  auto m = read_ply(bytes, error);
  CHECK(!m);
  CHECK(!error.empty());
  return error;
}

std::string obj_error(std::string_view text) {
  std::string error;
  auto m = read_obj(text, error);
  CHECK(!m);
  CHECK(!error.empty());
  return error;
}

// GCC 12.2 at -O2 folds (double)(float)x to x when the SLP vectorizer pairs
// struct members (seen on Debian's 12.2.0-14); volatile keeps the rounding.
double to_float(double x) {
  volatile float f = static_cast<float>(x);
  return f;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

template <class T>
void append_be(std::string& s, T v) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  for (std::size_t i = 0; i < sizeof(T); ++i) s += static_cast<char>(b[sizeof(T) - 1 - i]);  // host is little
}

}  // namespace

TEST_CASE("OBJ round trip keeps positions exactly, faces and tubes", "[mesh_io]") {
  Mesh m = sample_mesh();
  std::string text = write_obj(m);
  CHECK(text.rfind("# ", 0) == 0);
  CHECK(contains(text, "\ng outer_wall\n"));
  CHECK(contains(text, "\ng inner\n"));
  std::string error;
  auto back = read_obj(text, error);
  INFO(error);
  REQUIRE(back);
  CHECK(back->positions == m.positions);
  CHECK(back->triangles == m.triangles);
  CHECK(back->tube_names == std::vector<std::string>{"outer_wall", "inner"});
  CHECK(back->triangle_origins[0].tube == 0);
  CHECK(back->triangle_origins.back().tube == 1);
  CHECK(check_mesh(*back).ok());
}

TEST_CASE("OBJ groups faces by tube and writes normals", "[mesh_io]") {
  Mesh m = cube();
  m.tube_names = {"a", "b"};
  for (std::size_t i = 0; i < 12; i += 2) m.triangle_origins[i].tube = 1;
  ObjOptions o;
  o.normals = true;
  std::string text = write_obj(m, o);
  CHECK(contains(text, "vn "));
  CHECK(contains(text, "\nf 1//1 3//3 4//4\n"));
  auto ga = text.find("g a\n"), gb = text.find("g b\n");
  REQUIRE(ga != std::string::npos);
  REQUIRE(gb != std::string::npos);
  CHECK(ga < gb);
  std::string error;
  auto back = read_obj(text, error);
  REQUIRE(back);
  CHECK(back->triangles.size() == 12);
  CHECK(back->triangles[0] == m.triangles[1]);  // tube a first, in mesh order
  MeshReport r = check_mesh(*back);
  CHECK(r.ok());
  REQUIRE(r.tubes.size() == 2);
  CHECK(r.tubes[0].triangles == 6);
}

TEST_CASE("OBJ reader: index forms, negative indices, polygons", "[mesh_io]") {
  std::string text =
      "# a square and a triangle\n"
      "mtllib x.mtl\no thing\n"
      "v 0 0 0\nv 1 0 0 1.0\nv 1 1 0 0.5 0.5 0.5\nv 0 1 0\n"
      "vt 0 0\nvt 1 0\nvn 0 0 1\n"
      "s off\nusemtl red\n"
      "f 1/1 2/2 3/1/1 4//1\n"
      "v +2 -0 1e0\n"
      "f -3 -2 -1\n"
      "l 1 2\n";
  std::string error;
  auto m = read_obj(text, error);
  INFO(error);
  REQUIRE(m);
  CHECK(m->positions.size() == 5);
  CHECK(m->positions[4] == Vec3{2, 0, 1});
  REQUIRE(m->triangles.size() == 3);
  CHECK(m->triangles[0] == Triangle{0, 1, 2});
  CHECK(m->triangles[1] == Triangle{0, 2, 3});
  CHECK(m->triangles[2] == Triangle{2, 3, 4});
  CHECK(m->tube_names.empty());
}

TEST_CASE("OBJ reader errors carry line numbers", "[mesh_io]") {
  CHECK(contains(obj_error("v 0 0 0\nv 1 x 0\n"), "line 2: 'x' is not a number"));
  CHECK(contains(obj_error("v 0 0\n"), "line 1: a vertex needs x, y and z"));
  CHECK(contains(obj_error("v 0 0 0\nv 1 0 0\nf 1 2\n"), "line 3: a face needs at least 3 vertices"));
  CHECK(contains(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n"), "line 4: '0' is not a valid vertex index"));
  CHECK(contains(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n"), "line 4: vertex index -4 reaches before"));
  CHECK(contains(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 9\n"), "line 5: vertex index 9 but the file has 3"));
  CHECK(contains(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/2 2 3\n"), "line 4: no texture coordinate 2"));
  CHECK(contains(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2 3\n"), "line 4: no normal 1"));
  CHECK(contains(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1/1 2 3\n"), "line 4: '1/1/1/1' is not a vertex reference"));
  CHECK(contains(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3x\n"), "line 4: '3x'"));
  // Forward references are allowed when the vertex comes later.
  std::string error;
  CHECK(read_obj("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", error));
}

TEST_CASE("PLY round trips in every encoding", "[mesh_io]") {
  Mesh m = sample_mesh();
  for (PlyEncoding enc : {PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian})
    for (bool dbl : {true, false})
      for (bool tubes : {true, false}) {
        PlyOptions o;
        o.encoding = enc;
        o.double_precision = dbl;
        o.tube_ids = tubes;
        INFO("ascii " << (enc == PlyEncoding::Ascii) << " double " << dbl << " tubes " << tubes);
        std::string bytes = write_ply(m, o);
        CHECK(contains(bytes, "comment tube outer wall\ncomment tube inner\n"));
        Mesh back = read_ply_ok(bytes);
        REQUIRE(back.positions.size() == m.positions.size());
        CHECK(back.triangles == m.triangles);
        CHECK(back.tube_names == m.tube_names);
        for (std::size_t i = 0; i < m.positions.size(); ++i) {
          const Vec3 p = m.positions[i];
          Vec3 want = p;
          if (!dbl) want = {to_float(p.x), to_float(p.y), to_float(p.z)};
          CHECK(back.positions[i] == want);
        }
        CHECK(back.triangle_origins[100].tube == (tubes ? 1u : 0u));
        if (enc == PlyEncoding::BinaryLittleEndian) {
          std::size_t header = bytes.find("end_header\n") + 11;
          std::size_t per_face = 13 + (tubes ? 4 : 0);
          CHECK(bytes.size() == header + m.positions.size() * 3 * (dbl ? 8 : 4) + m.triangles.size() * per_face);
        }
      }
}

TEST_CASE("PLY reader: big endian, other types, extra properties, polygons", "[mesh_io]") {
  std::string s =
      "ply\r\nformat binary_big_endian 1.0\r\ncomment made by hand\r\nobj_info nothing\r\n"
      "element vertex 4\r\nproperty uchar red\r\nproperty short x\r\nproperty float y\r\nproperty int z\r\n"
      "property list uchar float texture\r\n"
      "element face 1\r\nproperty list ushort short vertex_index\r\nproperty double quality\r\n"
      "element edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\n"
      "end_header\r\n";
  const std::int16_t xs[4] = {0, 1, 1, -3};
  const float ys[4] = {0, 0, 1.5f, 1};
  const std::int32_t zs[4] = {0, 0, 0, 70000};
  for (int i = 0; i < 4; ++i) {
    append_be<std::uint8_t>(s, 200);
    append_be(s, xs[i]);
    append_be(s, ys[i]);
    append_be(s, zs[i]);
    append_be<std::uint8_t>(s, 1);
    append_be<float>(s, 0.25f);
  }
  append_be<std::uint16_t>(s, 4);
  for (std::int16_t v : {0, 1, 2, 3}) append_be(s, v);
  append_be<double>(s, 1.0);
  append_be<std::int32_t>(s, 0);
  append_be<std::int32_t>(s, 1);
  Mesh m = read_ply_ok(s);
  REQUIRE(m.positions.size() == 4);
  CHECK(m.positions[2] == Vec3{1, 1.5, 0});
  CHECK(m.positions[3] == Vec3{-3, 1, 70000});
  REQUIRE(m.triangles.size() == 2);
  CHECK(m.triangles[0] == Triangle{0, 1, 2});
  CHECK(m.triangles[1] == Triangle{0, 2, 3});

  std::string a =
      "ply\nformat ascii 1.0\nelement face 1\nproperty list int uint vertex_indices\n"
      "element vertex 3\nproperty double z\nproperty double y\nproperty double x\nproperty uint8 flags\n"
      "end_header\n3 0 1 2\n0.5 0 0 1\n0 1e-300 +1 2\n-0 0 1.0000000000000002 3\n";
  Mesh ma = read_ply_ok(a);
  REQUIRE(ma.positions.size() == 3);
  CHECK(ma.positions[1] == Vec3{1, 1e-300, 0});
  CHECK(ma.positions[2].x == 1.0000000000000002);
  CHECK(ma.triangles.size() == 1);
}

TEST_CASE("PLY reader errors: malformed headers", "[mesh_io]") {
  CHECK(contains(ply_error(""), "not a PLY file"));
  CHECK(contains(ply_error("OFF\n"), "not a PLY file"));
  CHECK(contains(ply_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\n"), "no end_header"));
  CHECK(contains(ply_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n"),
                 "line 4: unknown property type 'quad'"));
  CHECK(contains(ply_error("ply\nformat ascii 2.0\nend_header\n"), "line 2: unsupported PLY version"));
  CHECK(contains(ply_error("ply\nformat mine 1.0\nend_header\n"), "line 2: unknown format 'mine'"));
  CHECK(contains(ply_error("ply\nproperty float x\nend_header\n"), "line 2: property before any element"));
  CHECK(contains(ply_error("ply\nformat ascii 1.0\nelement vertex -1\nend_header\n"), "line 3: expected 'element"));
  CHECK(contains(ply_error("ply\nformat ascii 1.0\nbogus\nend_header\n"), "line 3: unknown header keyword"));
  CHECK(contains(ply_error("ply\nelement vertex 0\nend_header\n"), "no format line"));
  CHECK(contains(ply_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n"),
                 "line 3: element vertex needs scalar x, y and z"));
  CHECK(contains(ply_error("ply\nformat ascii 1.0\nelement face 1\nproperty int vertex_indices\nend_header\n1\n"),
                 "element face needs a list property vertex_indices"));
  CHECK(contains(ply_error("ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\nend_header\n"),
                 "list count must have an integer type"));
  CHECK(contains(ply_error("ply\nformat ascii 1.0\nelement face 1\nproperty list uchar float vertex_indices\nend_header\n"),
                 "face vertex indices must have an integer type"));
}

TEST_CASE("PLY reader errors: bodies, with line or byte", "[mesh_io]") {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                           "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  CHECK(contains(ply_error(head + "0 0 0\n1 0 0\n0 1 zero\n3 0 1 2\n"), "line 12: 'zero' is not a number for property z of vertex 2"));
  CHECK(contains(ply_error(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"), "line 13: face 0 refers to vertex 3 but there are 3"));
  CHECK(contains(ply_error(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n"), "face 0 refers to vertex -1"));
  CHECK(contains(ply_error(head + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n"), "face 0 has 2 vertices"));
  CHECK(contains(ply_error(head + "0 0 0\n1 0 0\n0 1 0\n300 0 1 2\n"), "'300' is not a valid uchar"));
  CHECK(contains(ply_error(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2.5\n"), "'2.5' is not a valid int"));
  CHECK(contains(ply_error(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n7\n"), "line 14: unexpected data after the last element"));
  CHECK(contains(ply_error(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1"), "line 13: the list vertex_indices of face 0 declares 3 items but only 4 bytes remain"));
  CHECK(contains(ply_error(head + "0 0 0\n1 0 0\n0 1 0\n200 0 1 2\n"), "declares 200 items"));
  CHECK(contains(ply_error(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1    \n"), "line 14: file ends before the list vertex_indices of face 0"));

  // Bogus counts fail before anything is allocated for them.
  CHECK(contains(ply_error("ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty double x\n"
                           "property double y\nproperty double z\nend_header\nabc"),
                 "byte 127: element vertex declares 4000000000 elements but only 3 bytes remain"));
  CHECK(contains(ply_error("ply\nformat binary_little_endian 1.0\nelement vertex 5000000000\nproperty double x\n"
                           "property double y\nproperty double z\nend_header\n"),
                 "5000000000 vertices is more than this reader supports"));
  CHECK(contains(ply_error("ply\nformat ascii 1.0\nelement junk 18446744073709551615\nproperty uchar a\nend_header\n1 2 3\n"),
                 "element junk declares 18446744073709551615 elements"));
  std::string list = "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uint int vertex_indices\nend_header\n";
  list += std::string("\xff\xff\xff\xff", 4);
  CHECK(contains(ply_error(list), "declares 4294967295 items but only 0 bytes remain"));
}

TEST_CASE("PLY reader survives every truncation and byte damage", "[mesh_io]") {
  Mesh m = cube();
  m.tube_names = {"t"};
  for (PlyEncoding enc : {PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian}) {
    PlyOptions o;
    o.encoding = enc;
    std::string bytes = write_ply(m, o);
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      std::string error;
      auto r = read_ply(std::string_view(bytes).substr(0, n), error);
      // Only the final newline of a text file can go without loss (its last token is one digit).
      bool may_succeed = enc == PlyEncoding::Ascii && n == bytes.size() - 1;
      INFO("cut at " << n << " of " << bytes.size());
      CHECK(static_cast<bool>(r) == may_succeed);
      CHECK(error.empty() == may_succeed);
    }
    for (std::size_t i = 0; i < bytes.size(); ++i)
      for (int v : {0x00, 0x7f, 0xff, int{'\n'}, int{' '}}) {
        std::string damaged = bytes;
        damaged[i] = static_cast<char>(v);
        std::string error;
        auto r = read_ply(damaged, error);
        if (r) {
          for (const auto& t : r->triangles)
            for (auto x : t) REQUIRE(x < r->positions.size());
        } else {
          CHECK(!error.empty());
        }
      }
  }
}

TEST_CASE("OBJ reader survives every truncation", "[mesh_io]") {
  std::string text = write_obj(cube());
  for (std::size_t n = 0; n <= text.size(); ++n) {
    std::string error;
    auto r = read_obj(std::string_view(text).substr(0, n), error);
    if (r)
      for (const auto& t : r->triangles)
        for (auto x : t) REQUIRE(x < r->positions.size());
  }
}
