#include "runtime/mesh/mesh_check.hpp"

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <random>

#include "runtime/geometry/predicates.hpp"

#include "runtime/geometry/tri_intersect.hpp"
#include "tests/runtime/mesh_test_shapes.hpp"

using namespace sdl;
using sdl::test::cube;
using sdl::test::make_mesh;
using sdl::test::tetrahedron;
using sdl::test::torus;

namespace {

bool has_problem(const MeshReport& r, const std::string& text) {
  for (const auto& p : r.problems)
    if (p.find(text) != std::string::npos) return true;
  return false;
}

// Appends b's vertices and triangles to a; vertex `glue_b` of b becomes `glue_a` of a.
Mesh join(Mesh a, const Mesh& b, std::int64_t glue_a = -1, std::int64_t glue_b = -1) {
  std::vector<std::uint32_t> map(b.positions.size());
  for (std::size_t i = 0; i < b.positions.size(); ++i) {
    if (static_cast<std::int64_t>(i) == glue_b) map[i] = static_cast<std::uint32_t>(glue_a);
    else map[i] = a.add_vertex(b.positions[i], b.origins[i]);
  }
  for (const auto& t : b.triangles) a.add_triangle({map[t[0]], map[t[1]], map[t[2]]}, {});
  return a;
}

Mesh flipped(Mesh m) {
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

}  // namespace

TEST_CASE("tetrahedron is closed, genus 0, exact volume", "[mesh_check]") {
  MeshReport r = check_mesh(tetrahedron());
  INFO(format_report(r));
  CHECK(r.ok());
  CHECK(r.vertices == 4);
  CHECK(r.edges == 6);
  CHECK(r.euler == 2);
  CHECK(r.genus == 0);
  CHECK(r.components == 1);
  CHECK(r.volume == 1.0 / 6);
  CHECK(r.area == Approx(1.5 + std::sqrt(3.0) / 2));
  CHECK(r.self_intersections_checked);
  CHECK(r.self_intersections == 0);
}

TEST_CASE("cube is closed, genus 0, exact volume and area", "[mesh_check]") {
  MeshReport r = check_mesh(cube());
  INFO(format_report(r));
  CHECK(r.ok());
  CHECK(r.triangles == 12);
  CHECK(r.edges == 18);
  CHECK(r.euler == 2);
  CHECK(r.genus == 0);
  CHECK(r.volume == 1.0);
  CHECK(r.area == 6.0);
  CHECK(r.boundary_edges == 0);
  CHECK(r.misoriented_edges == 0);
  CHECK(format_report(r).find("mesh check: ok") != std::string::npos);
}

TEST_CASE("torus has genus 1", "[mesh_check]") {
  Mesh m = torus(24, 12);
  MeshReport r = check_mesh(m);
  INFO(format_report(r));
  CHECK(r.ok());
  CHECK(r.euler == 0);
  CHECK(r.genus == 1);
  const double pi = std::acos(-1.0);
  CHECK(r.volume == Approx(2 * pi * pi * 2).epsilon(0.1));  // inscribed polygons lose ~6%
  CHECK(r.component_stats.size() == 1);
  CHECK(r.component_stats[0].genus == 1);
}

TEST_CASE("an extruded polygon with fan caps is closed", "[mesh_check]") {
  Mesh m = sdl::test::prism(40, 6);
  m.tube_names = {"prism"};
  MeshReport r = check_mesh(m);
  INFO(format_report(r));
  CHECK(r.ok());
  CHECK(r.genus == 0);
  const double pi = std::acos(-1.0);
  CHECK(r.volume == Approx(0.5 * 40 * std::sin(2 * pi / 40) * 0.5));
  // Push section 2 below section 1: the tiles on either side of 1 overlap in their planes.
  for (std::uint32_t i = 0; i < 40; ++i) m.positions[2 * 40 + i].z = 0.05;
  MeshReport flat = check_mesh(m);
  CHECK(flat.degenerate_triangles == 0);
  CHECK(flat.self_intersections > 0);
}

TEST_CASE("an inverted mesh has negative volume", "[mesh_check]") {
  MeshReport r = check_mesh(flipped(cube()));
  CHECK(r.volume == -1.0);
  CHECK(!r.ok());
  CHECK(has_problem(r, "enclosed volume is negative"));
  CHECK(r.misoriented_edges == 0);
}

TEST_CASE("a hole is a boundary loop, allowed when not required closed", "[mesh_check]") {
  Mesh m = cube();
  m.triangles.pop_back();
  m.triangle_origins.pop_back();
  MeshReport r = check_mesh(m);
  INFO(format_report(r));
  CHECK(r.boundary_edges == 3);
  CHECK(r.boundary_loops == 1);
  CHECK(r.genus == -1);
  CHECK(has_problem(r, "3 boundary edges in 1 loop (the surface is open"));
  CHECK(r.problems.size() == 1);

  MeshCheckOptions open;
  open.require_closed = false;
  MeshReport r2 = check_mesh(m, open);
  INFO(format_report(r2));
  CHECK(r2.ok());
  CHECK(r2.boundary_edges == 3);
  CHECK(r2.boundary_loops == 1);
  CHECK(r2.euler == 1);
}

TEST_CASE("two holes are two loops", "[mesh_check]") {
  Mesh m = cube();
  // Drop the whole bottom and top faces: an open tube.
  m.triangles.erase(m.triangles.begin(), m.triangles.begin() + 4);
  m.triangle_origins.resize(m.triangles.size());
  MeshReport r = check_mesh(m);
  CHECK(r.boundary_edges == 8);
  CHECK(r.boundary_loops == 2);
  CHECK(r.euler == 0);
}

TEST_CASE("two tetrahedra sharing an edge make a non-manifold edge", "[mesh_check]") {
  Mesh m = tetrahedron();
  m.add_vertex({0, -1, 0}, {});
  m.add_vertex({0, 0, -1}, {});
  // The first tetrahedron turned half a turn about the x axis, sharing edge 0-1.
  for (Triangle t : std::vector<Triangle>{{0, 4, 1}, {0, 1, 5}, {0, 5, 4}, {1, 4, 5}}) m.add_triangle(t, {});
  MeshReport r = check_mesh(m);
  INFO(format_report(r));
  CHECK(r.nonmanifold_edges == 1);
  CHECK(r.nonmanifold_vertices == 0);
  CHECK(r.self_intersections == 0);
  CHECK(r.components == 1);
  CHECK(r.genus == -1);
  CHECK(has_problem(r, "1 non-manifold edge in 3 or more triangles (first: vertices 0 and 1)"));
}

TEST_CASE("two cubes touching at a vertex make a non-manifold vertex", "[mesh_check]") {
  Mesh m = join(cube(), cube(1, {1, 1, 1}), 7, 0);
  MeshReport r = check_mesh(m);
  INFO(format_report(r));
  CHECK(r.vertices == 15);
  CHECK(r.nonmanifold_vertices == 1);
  CHECK(r.nonmanifold_edges == 0);
  CHECK(r.components == 2);
  CHECK(r.self_intersections == 0);
  CHECK(r.volume == 2.0);
  CHECK(r.component_stats[0].genus == 0);
  CHECK(r.component_stats[1].genus == 0);
  CHECK(has_problem(r, "1 non-manifold vertex (the triangles around each form more than one fan; first: vertex 7)"));
}

TEST_CASE("a pinched surface is not a manifold component", "[mesh_check]") {
  // A torus with one meridian ring collapsed to a point: one component, two fans there.
  Mesh t = torus(8, 4);
  for (auto& tri : t.triangles)
    for (auto& v : tri)
      if (v < 4) v = 0;
  std::vector<Triangle> kept;
  for (auto& tri : t.triangles)
    if (tri[0] != tri[1] && tri[1] != tri[2] && tri[2] != tri[0]) kept.push_back(tri);
  t.triangles = kept;
  t.triangle_origins.assign(kept.size(), {});
  MeshCheckOptions o;
  o.allow_unused_vertices = true;
  MeshReport r = check_mesh(t, o);
  INFO(format_report(r));
  CHECK(r.nonmanifold_vertices == 1);
  CHECK(r.boundary_edges == 0);
  CHECK(r.components == 1);
  CHECK(r.component_stats[0].genus == -1);
  CHECK(r.genus == -1);
}

TEST_CASE("a flipped triangle gives misoriented edges", "[mesh_check]") {
  Mesh m = cube();
  std::swap(m.triangles[3][1], m.triangles[3][2]);
  MeshReport r = check_mesh(m);
  INFO(format_report(r));
  CHECK(r.misoriented_edges == 3);
  CHECK(r.boundary_edges == 0);
  CHECK(r.genus == 0);  // still orientable: flipping the triangle back fixes it
  CHECK(has_problem(r, "3 misoriented edges"));
}

TEST_CASE("a Klein bottle is closed and manifold but not orientable: no genus", "[mesh_check]") {
  // A torus's grid glued to itself with a turn at one seam: (i, m) is (n - i, 0).
  const std::uint32_t n = 12, m = 9;
  Mesh k;
  for (std::uint32_t j = 0; j < m; ++j)
    for (std::uint32_t i = 0; i < n; ++i) k.add_vertex({double(i), double(j), double((i * 7 + j * 3) % 5)}, {});
  auto v = [&](std::uint32_t i, std::uint32_t j) {
    i %= n;
    return j == m ? (n - i) % n : j * n + i;
  };
  for (std::uint32_t j = 0; j < m; ++j)
    for (std::uint32_t i = 0; i < n; ++i) {
      k.add_triangle({v(i, j), v(i + 1, j), v(i + 1, j + 1)}, {});
      k.add_triangle({v(i, j), v(i + 1, j + 1), v(i, j + 1)}, {});
    }
  MeshCheckOptions topology;
  topology.check_self_intersections = false;  // it cannot be built in space without crossing itself
  const MeshReport r = check_mesh(k, topology);
  INFO(format_report(r));
  CHECK(r.boundary_edges == 0);
  CHECK(r.nonmanifold_edges == 0);
  CHECK(r.nonmanifold_vertices == 0);
  CHECK(r.misoriented_edges > 0);
  CHECK(r.euler == 0);
  CHECK(r.genus == -1);
  // Flipping one triangle of a torus leaves it orientable.
  Mesh t = torus(12, 9);
  std::swap(t.triangles[5][1], t.triangles[5][2]);
  const MeshReport f = check_mesh(t, topology);
  CHECK(f.misoriented_edges == 3);
  CHECK(f.genus == 1);
}

TEST_CASE("degenerate triangles: repeated index and exactly collinear", "[mesh_check]") {
  // A tetrahedron whose edge 0-1 is split at 4, with the zero-area triangle 0-1-4 closing it.
  Mesh m = make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.5, 0, 0}},
                     {{0, 2, 1}, {0, 4, 3}, {4, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 1, 4}});
  MeshReport r = check_mesh(m);
  INFO(format_report(r));
  CHECK(r.degenerate_triangles == 1);
  CHECK(r.boundary_edges == 0);
  CHECK(r.euler == 2);
  CHECK(r.volume == Approx(1.0 / 6));
  CHECK(has_problem(r, "1 degenerate triangle (first: triangle 5)"));

  Mesh c = cube();
  c.add_triangle({0, 0, 1}, {});
  MeshReport r2 = check_mesh(c);
  CHECK(r2.degenerate_triangles == 1);
  CHECK(r2.edges == 18);  // repeated-index triangles take no part in topology
}

TEST_CASE("collinear in 3D is decided exactly", "[mesh_check]") {
  using detail::is_collinear;
  CHECK(is_collinear({Vec3{0, 0, 0}, Vec3{1, 1, 1}, Vec3{2, 2, 2}}));
  CHECK(is_collinear({Vec3{0.1, 0.2, 0.3}, Vec3{0.1, 0.2, 0.3}, Vec3{5, 6, 7}}));
  CHECK(!is_collinear({Vec3{0, 0, 0}, Vec3{1, 1, 1}, Vec3{2, 2, std::nextafter(2.0, 3.0)}}));
  CHECK(!is_collinear({Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}}));
}

TEST_CASE("a clean layered mesh is settled by the layered proof, with the pair search's report", "[mesh_check]") {
  Mesh m = sdl::test::prism(40, 6);
  m.tube_names = {"prism"};
  MeshCheckOptions search;
  search.layered_proof = false;
  const MeshReport proved = check_mesh(m), searched = check_mesh(m, search);
  CHECK(proved.self_intersections_proven_layered);
  CHECK_FALSE(searched.self_intersections_proven_layered);
  CHECK(proved.self_intersections_checked);
  CHECK(format_report(proved) == format_report(searched));
  // Folded onto itself, it is not proven; the search finds what it always found.
  for (std::uint32_t i = 0; i < 40; ++i) m.positions[2 * 40 + i].z = 0.05;
  const MeshReport folded = check_mesh(m), folded_searched = check_mesh(m, search);
  CHECK_FALSE(folded.self_intersections_proven_layered);
  CHECK(folded.self_intersections > 0);
  CHECK(format_report(folded) == format_report(folded_searched));
}

namespace {

// Two fans of n triangles around the apexes (0, 0, +-1) over a ring of n points.
Mesh double_cone(std::uint32_t n) {
  const double pi = std::acos(-1.0);
  Mesh m;
  const std::uint32_t top = m.add_vertex({0, 0, 1}, {});
  for (std::uint32_t i = 0; i < n; ++i) m.add_vertex({std::cos(2 * pi * i / n), std::sin(2 * pi * i / n), 0}, {});
  const std::uint32_t bottom = m.add_vertex({0, 0, -1}, {});
  auto ring = [&](std::uint32_t i) { return 1 + i % n; };
  for (std::uint32_t i = 0; i < n; ++i) m.add_triangle({ring(i), ring(i + 1), top}, {});
  for (std::uint32_t i = 0; i < n; ++i) m.add_triangle({ring(i + 1), ring(i), bottom}, {});
  return m;
}

}  // namespace

TEST_CASE("a vertex in more than 65,535 triangles has the same report on one thread and on two", "[mesh_check]") {
  // The prism's many vertices let two threads count each chunk's vertices
  // apart; the apexes' lists are then too long for those counters.
  Mesh m = join(sdl::test::prism(100, 3000), double_cone(70000));
  MeshCheckOptions one, two;
  one.threads = 1, two.threads = 2;
  one.check_self_intersections = two.check_self_intersections = false;  // the fans' boxes all overlap
  const MeshReport serial = check_mesh(m, one), parallel = check_mesh(m, two);
  CHECK(serial.ok());
  CHECK(serial.components == 2);
  CHECK(serial.genus == 0);
  CHECK(format_report(parallel) == format_report(serial));
  // One triangle of a fan turned over: the same misoriented edges either way.
  std::swap(m.triangles[m.triangles.size() - 100][0], m.triangles[m.triangles.size() - 100][1]);
  const MeshReport bad_serial = check_mesh(m, one), bad_parallel = check_mesh(m, two);
  CHECK(bad_serial.misoriented_edges == 3);
  CHECK(format_report(bad_parallel) == format_report(bad_serial));
}

TEST_CASE("interpenetrating tetrahedra self-intersect", "[mesh_check]") {
  Mesh m = join(tetrahedron(), tetrahedron(1, {0.2, 0.2, 0.2}));
  MeshReport r = check_mesh(m);
  INFO(format_report(r));
  CHECK(r.components == 2);
  CHECK(r.self_intersections > 0);
  REQUIRE(!r.intersecting_pairs.empty());
  CHECK(r.intersecting_pairs[0][0] < r.intersecting_pairs[0][1]);
  CHECK(has_problem(r, fmt::format("self-intersecting triangle pair")));
  CHECK(has_problem(r, fmt::format("(first: {} and {})", r.intersecting_pairs[0][0], r.intersecting_pairs[0][1])));

  MeshCheckOptions skip;
  skip.check_self_intersections = false;
  MeshReport r2 = check_mesh(m, skip);
  CHECK(!r2.self_intersections_checked);
  CHECK(r2.ok());
  CHECK(format_report(r2).find("self-intersecting pairs not checked") != std::string::npos);
}

TEST_CASE("separate tetrahedra touching at a point intersect", "[mesh_check]") {
  // Same point, different indices: the surfaces touch where no vertex is shared.
  Mesh m = join(tetrahedron(), tetrahedron(1, {1, 0, 0}));
  MeshReport r = check_mesh(m);
  CHECK(r.self_intersections > 0);
  Mesh apart = join(tetrahedron(), tetrahedron(1, {1.5, 0, 0}));
  CHECK(check_mesh(apart).ok());
}

TEST_CASE("a fold over a shared edge self-intersects", "[mesh_check]") {
  MeshCheckOptions open;
  open.require_closed = false;
  // Triangles 0-1-2 and 1-0-3 share edge 0-1 traversed oppositely, but 3 lies inside 0-1-2.
  Mesh fold = make_mesh({{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, 0.5, 0}}, {{0, 1, 2}, {1, 0, 3}});
  MeshReport r = check_mesh(fold, open);
  INFO(format_report(r));
  CHECK(r.misoriented_edges == 0);
  CHECK(r.self_intersections == 1);
  CHECK(has_problem(r, "1 self-intersecting triangle pair (first: 0 and 1)"));

  Mesh flat = make_mesh({{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}}, {{0, 1, 2}, {1, 0, 3}});
  CHECK(check_mesh(flat, open).ok());
  Mesh bent = make_mesh({{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, 0.5, 1e-300}}, {{0, 1, 2}, {1, 0, 3}});
  CHECK(check_mesh(bent, open).ok());  // a sharp but real dihedral angle
}

TEST_CASE("triangles sharing a vertex may still intersect elsewhere", "[mesh_check]") {
  MeshCheckOptions open;
  open.require_closed = false;
  std::vector<Vec3> p = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0.5, 0.5, -1}, {0.5, 0.5, 1}};
  CHECK(check_mesh(make_mesh(p, {{0, 1, 2}, {0, 3, 4}}), open).self_intersections == 1);
  // Touching T1's far edge counts too.
  p[3] = {1, 1, -1};
  p[4] = {1, 1, 1};
  CHECK(check_mesh(make_mesh(p, {{0, 1, 2}, {0, 3, 4}}), open).self_intersections == 1);
  // Leaning away, meeting only at the shared vertex.
  p[3] = {-1, 0, 1};
  p[4] = {0, -1, 1};
  CHECK(check_mesh(make_mesh(p, {{0, 1, 2}, {0, 3, 4}}), open).self_intersections == 0);
  // Coplanar, overlapping wedges at the shared vertex.
  p[3] = {1, 0.2, 0};
  p[4] = {0.2, 1, 0};
  CHECK(check_mesh(make_mesh(p, {{0, 1, 2}, {0, 3, 4}}), open).self_intersections == 1);
  // Coplanar, wedges apart.
  p[3] = {-1, 0.2, 0};
  p[4] = {-0.2, -1, 0};
  CHECK(check_mesh(make_mesh(p, {{0, 1, 2}, {0, 3, 4}}), open).self_intersections == 0);
}

TEST_CASE("triangle predicates on touching and coplanar cases", "[mesh_check]") {
  using detail::triangles_meet;
  detail::TrianglePoints t{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}};
  CHECK(triangles_meet(t, {Vec3{0.2, 0.2, 0}, Vec3{0.3, 0.2, 0}, Vec3{0.2, 0.3, 0}}));   // inside, coplanar
  CHECK(triangles_meet(t, {Vec3{1, 0, 0}, Vec3{2, 0, 0}, Vec3{2, 1, 0}}));               // vertex contact
  CHECK(triangles_meet(t, {Vec3{0.5, 0.5, 0}, Vec3{1, 1, 1}, Vec3{1, 1, -1}}));          // on the hypotenuse
  CHECK(!triangles_meet(t, {Vec3{0.6, 0.6, 0}, Vec3{1, 1, 1}, Vec3{1, 1, -1}}));
  CHECK(triangles_meet(t, {Vec3{0.2, 0.2, -1}, Vec3{0.2, 0.2, 1}, Vec3{5, 5, 5}}));      // piercing edge
  CHECK(!triangles_meet(t, {Vec3{0.2, 0.2, 1e-300}, Vec3{0.3, 0.2, 1}, Vec3{0.2, 0.3, 1}}));
  CHECK(!triangles_meet(t, {Vec3{2, 2, 0}, Vec3{3, 2, 0}, Vec3{2, 3, 0}}));
  CHECK(triangles_meet(t, {Vec3{-1, -1, 0}, Vec3{3, -1, 0}, Vec3{-1, 3, 0}}));           // contains t
}

TEST_CASE("orient3d_fast agrees with orient3d", "[mesh_check]") {
  std::mt19937_64 rng(12345);
  std::uniform_int_distribution<int> small(-8, 8);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> expo(-60, 60);
  long zeros = 0;
  for (int iter = 0; iter < 20000; ++iter) {
    // Points on a lattice of a plane through a random origin: exactly coplanar
    // before rounding, and often after; half get nudged by one ulp.
    double scale = std::ldexp(1.0, expo(rng));
    Vec3 o{unit(rng), unit(rng), unit(rng)};
    Vec3 u{unit(rng), unit(rng), unit(rng)}, v{unit(rng), unit(rng), unit(rng)};
    if (iter % 3 == 0) u = {1, 0.5, 0}, v = {0, 0.25, 1};  // dyadic: exact lattice
    auto at = [&](int i, int j) { return scale * (o + static_cast<double>(i) * u + static_cast<double>(j) * v); };
    Vec3 p[4] = {at(small(rng), small(rng)), at(small(rng), small(rng)), at(small(rng), small(rng)),
                 at(small(rng), small(rng))};
    if (iter % 2) p[3].x = std::nextafter(p[3].x, 10.0);
    if (iter % 7 == 0) p[2].y = std::ldexp(p[2].y, 90);  // a wide spread of exponents
    int want = orient3d(p[0], p[1], p[2], p[3]);
    zeros += want == 0;
    REQUIRE(detail::orient3d_fast(p[0], p[1], p[2], p[3]) == want);
  }
  CHECK(zeros > 300);
  // Tiny but well-shaped: products underflow, the sign does not.
  double s = 1e-120;
  CHECK(detail::orient3d_fast({0, 0, 0}, {s, 0, 0}, {0, s, 0}, {0, 0, s}) == -1);
}

TEST_CASE("orient3d_fast decides exactly the coplanar quads of extruded rings", "[mesh_check]") {
  // The walls of a tube whose sections repeat: each quad (P_i, P_i+1 below,
  // the same x, y above) is exactly planar, the float filter cannot decide,
  // and the exact stage must say 0; a nudge by one ulp must give the sign.
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> expo(-200, 200);
  long zeros = 0, nonzeros = 0;
  for (int iter = 0; iter < 20000; ++iter) {
    const double scale = std::ldexp(1.0, iter % 5 == 0 ? expo(rng) : 0);
    const double cx = 100 * unit(rng), cy = 100 * unit(rng), r = 1 + 10 * std::fabs(unit(rng));
    const double a0 = 3.2 * unit(rng), a1 = a0 + 0.3 * unit(rng), z0 = unit(rng), z1 = z0 + 1 + unit(rng);
    const Vec3 p{scale * (cx + r * std::cos(a0)), scale * (cy + r * std::sin(a0)), scale * z0};
    const Vec3 q{scale * (cx + r * std::cos(a1)), scale * (cy + r * std::sin(a1)), scale * z0};
    Vec3 pts[4] = {p, q, {q.x, q.y, scale * z1}, {p.x, p.y, scale * z1}};
    if (iter % 3 == 1) pts[3].x = std::nextafter(pts[3].x, 1e300);
    if (iter % 3 == 2) pts[2].y = std::nextafter(pts[2].y, -1e300);
    for (int k = 0; k < 4; ++k) {
      const Vec3 &a = pts[k], &b = pts[(k + 1) % 4], &c = pts[(k + 2) % 4], &d = pts[(k + 3) % 4];
      const int want = orient3d(a, b, c, d);
      (want == 0 ? zeros : nonzeros) += 1;
      REQUIRE(detail::orient3d_fast(a, b, c, d) == want);
    }
  }
  CHECK(zeros > 20000);
  CHECK(nonzeros > 20000);
}

TEST_CASE("added and unused vertices", "[mesh_check]") {
  Mesh m = tetrahedron();
  m.added[3] = 1;
  MeshReport r = check_mesh(m);
  CHECK(r.added_vertices == 1);
  CHECK(has_problem(r, "1 added vertex not from the data (first: vertex 3)"));
  MeshCheckOptions allow;
  allow.allow_added_vertices = true;
  CHECK(check_mesh(m, allow).ok());

  Mesh u = tetrahedron();
  u.add_vertex({9, 9, 9}, {});
  MeshReport ru = check_mesh(u);
  CHECK(ru.unused_vertices == 1);
  CHECK(ru.vertices == 4);
  CHECK(has_problem(ru, "1 unused vertex (first: vertex 4)"));
  MeshCheckOptions allow_unused;
  allow_unused.allow_unused_vertices = true;
  CHECK(check_mesh(u, allow_unused).ok());
}

TEST_CASE("out-of-range indices and non-finite coordinates are reported, not crashed on", "[mesh_check]") {
  Mesh m = tetrahedron();
  m.add_triangle({0, 1, 99}, {});
  MeshReport r = check_mesh(m);
  CHECK(r.invalid_triangles == 1);
  CHECK(has_problem(r, "1 triangle with vertex indices out of range (first: triangle 4)"));
  CHECK(r.edges == 6);

  Mesh n = tetrahedron();
  n.positions[3].z = std::nan("");
  MeshReport rn = check_mesh(n);
  CHECK(rn.nonfinite_vertices == 1);
  CHECK(!rn.ok());

  MeshReport empty = check_mesh(Mesh{});
  CHECK(has_problem(empty, "the mesh has no triangles"));
  CHECK(empty.genus == -1);
}

TEST_CASE("per-tube and per-component statistics", "[mesh_check]") {
  Mesh m = cube();
  m.tube_names = {"left", "right"};
  for (std::size_t i = 6; i < 12; ++i) m.triangle_origins[i].tube = 1;
  MeshReport r = check_mesh(m);
  REQUIRE(r.tubes.size() == 2);
  CHECK(r.tubes[0].name == "left");
  CHECK(r.tubes[0].triangles == 6);
  CHECK(r.tubes[0].area == 3.0);
  CHECK(r.tubes[0].volume + r.tubes[1].volume == Approx(1.0));
  m.triangle_origins[0].tube = 7;
  MeshReport r2 = check_mesh(m);
  REQUIRE(r2.tubes.size() == 3);
  CHECK(r2.tubes[2].name == "(no tube)");
  CHECK(r2.tubes[2].triangles == 1);
  std::string text = format_report(r2);
  CHECK(text.find("left: 5 triangles") != std::string::npos);

  // A hollow cube: the inner wall faces inward, the total is the shell's volume.
  Mesh hollow = join(cube(3), flipped(cube(1, {1, 1, 1})));
  MeshReport rh = check_mesh(hollow);
  INFO(format_report(rh));
  CHECK(rh.ok());
  CHECK(rh.volume == 26.0);
  CHECK(rh.components == 2);
  CHECK(rh.component_stats[1].volume == -1.0);
  CHECK(rh.genus == 0);
}

TEST_CASE("format_report lists counts and problems", "[mesh_check]") {
  std::string ok = format_report(check_mesh(cube()));
  CHECK(ok.find("mesh: 8 vertices, 12 triangles, 18 edges") != std::string::npos);
  CHECK(ok.find("Euler characteristic 2, genus 0") != std::string::npos);
  CHECK(ok.find("area 6, volume 1") != std::string::npos);
  CHECK(ok.substr(ok.size() - 15) == "mesh check: ok\n");
  Mesh m = cube();
  m.triangles.pop_back();
  std::string bad = format_report(check_mesh(m));
  CHECK(bad.find("mesh check: FAILED\n  3 boundary edges in 1 loop") != std::string::npos);
  CHECK(bad.find("genus undefined") != std::string::npos);
}

TEST_CASE("checks hold at extreme scales", "[mesh_check]") {
  for (double s : {1e-6, 1e6}) {
    INFO("scale " << s);
    MeshReport c = check_mesh(cube(s, {s, -2 * s, 3 * s}));
    INFO(format_report(c));
    CHECK(c.ok());
    CHECK(c.volume == Approx(s * s * s));
    CHECK(c.area == Approx(6 * s * s));
    MeshReport t = check_mesh(torus(16, 8, 2, 1, s));
    CHECK(t.ok());
    CHECK(t.genus == 1);
    MeshReport x = check_mesh(join(tetrahedron(s), tetrahedron(s, {0.2 * s, 0.2 * s, 0.2 * s})));
    CHECK(x.self_intersections > 0);
    MeshReport inv = check_mesh(flipped(cube(s)));
    CHECK(has_problem(inv, "negative"));
  }
}

TEST_CASE("a rotated cube with exactly coplanar faces decided exactly", "[mesh_check]") {
  // Rotating makes face triangles coplanar only up to rounding; the exact
  // predicates see tiny folds or none, but never an intersection across faces.
  Mesh m = cube();
  const double a = 0.3, b = 0.7;
  for (auto& p : m.positions) {
    Vec3 q{std::cos(a) * p.x - std::sin(a) * p.y, std::sin(a) * p.x + std::cos(a) * p.y, p.z};
    p = {q.x, std::cos(b) * q.y - std::sin(b) * q.z, std::sin(b) * q.y + std::cos(b) * q.z};
  }
  MeshReport r = check_mesh(m);
  INFO(format_report(r));
  CHECK(r.ok());
  CHECK(r.volume == Approx(1.0));
}

TEST_CASE("self-intersection check on a large torus", "[mesh_check][.bench]") {
  for (std::uint32_t n : {250u, 790u}) {
    Mesh m = torus(n, n * 4 / 5);
    auto t0 = std::chrono::steady_clock::now();
    MeshReport r = check_mesh(m);
    auto t1 = std::chrono::steady_clock::now();
    MeshCheckOptions skip;
    skip.check_self_intersections = false;
    MeshReport r2 = check_mesh(m, skip);
    auto t2 = std::chrono::steady_clock::now();
    CHECK(r.ok());
    CHECK(r.genus == 1);
    WARN(fmt::format("torus, {} triangles: check {:.3f} s, without self-intersections {:.3f} s", r.triangles,
                     std::chrono::duration<double>(t1 - t0).count(),
                     std::chrono::duration<double>(t2 - t1).count()));
    CHECK(r2.ok());
  }
  for (std::uint32_t k : {101u, 1001u}) {
    Mesh m = sdl::test::prism(500, k);
    auto t0 = std::chrono::steady_clock::now();
    MeshReport r = check_mesh(m);
    auto t1 = std::chrono::steady_clock::now();
    CHECK(r.ok());
    WARN(fmt::format("extruded 500-gon with fan caps, {} triangles: check {:.3f} s", r.triangles,
                     std::chrono::duration<double>(t1 - t0).count()));
  }
}

TEST_CASE("prepared triangle tests agree with the general ones", "[mesh_check]") {
  // Random triangle pairs on a small lattice of a random plane or of space,
  // sharing none, one, two or three vertex indices: exact coplanarity, touching,
  // folds and duplicated positions are common. side() must be orient3d's sign
  // and the prepared intersection test the general one's answer.
  std::mt19937_64 rng(4242);
  std::uniform_int_distribution<int> small(-3, 3);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> expo(-40, 40);
  long hits = 0, coplanar = 0;
  for (int iter = 0; iter < 40000; ++iter) {
    const double scale = std::ldexp(1.0, expo(rng));
    Vec3 o{unit(rng), unit(rng), unit(rng)};
    Vec3 u{unit(rng), unit(rng), unit(rng)}, v{unit(rng), unit(rng), unit(rng)}, w{unit(rng), unit(rng), unit(rng)};
    if (iter % 3 == 0) u = {1, 0.5, 0}, v = {0, 0.25, 1}, w = {0.5, 0, 0.125};  // dyadic: exact lattice
    const bool flat = iter % 2 == 0;  // all six points on one lattice plane
    std::vector<Vec3> pts;
    for (int i = 0; i < 6; ++i) {
      double k = flat ? 0 : small(rng);
      pts.push_back(scale * (o + static_cast<double>(small(rng)) * u + static_cast<double>(small(rng)) * v + k * w));
    }
    // Indices 0..5; u's shares the first `shared` of t's, in a random order.
    const int shared = iter % 4;
    Triangle ti{0, 1, 2}, ui{3, 4, 5};
    for (int i = 0; i < shared; ++i) ui[i] = ti[i];
    std::shuffle(ui.begin(), ui.end(), rng);
    if (iter % 5 == 0) pts[5] = pts[0];  // same position, different index
    detail::TrianglePoints t{pts[ti[0]], pts[ti[1]], pts[ti[2]]}, s{pts[ui[0]], pts[ui[1]], pts[ui[2]]};
    if (detail::is_collinear(t) || detail::is_collinear(s)) continue;
    const auto pt = detail::prepare(t, ti), ps = detail::prepare(s, ui);
    for (const Vec3& q : s) {
      const int want = orient3d(t[0], t[1], t[2], q);
      coplanar += want == 0;
      REQUIRE(detail::side(pt, q) == want);
    }
    const bool want = detail::triangles_intersect_improperly(t, ti, s, ui);
    hits += want;
    INFO("iteration " << iter);
    REQUIRE(detail::triangles_intersect_improperly(pt, ps) == want);
    REQUIRE(detail::triangles_intersect_improperly(ps, pt) == want);
  }
  CHECK(hits > 1000);
  CHECK(coplanar > 10000);
}
