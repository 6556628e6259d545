// Branching end to end over generated stacks (tests/support_branching.hpp):
// every scene compiles to one closed, manifold, outward mesh of data points
// with the genus of the shape, annotated SDL compiles to the same mesh, and
// the linking rule's errors say what to add.
#include <catch2/catch.hpp>

#include <functional>
#include <memory>
#include <numbers>
#include <sstream>

#include "compiler/pipeline.hpp"
#include "grammar/parser.hpp"
#include "tests/support.hpp"
#include "tests/support_pipeline.hpp"
#include "tests/support_branching.hpp"

using namespace sdl;
using namespace sdl::test;

namespace {

Compiled compile(const std::string& text, CompileOptions options = {}) {
  options.verify_each = true;
  return compile_in_process(text, options);
}

struct Scene {
  const char* name;
  std::function<GenStack(SceneDice&)> make;
  long genus;
};

const std::vector<Scene>& scenes() {
  static const std::vector<Scene> all = {
      {"Y (1 to 2, one bridge)", [](SceneDice& d) { return y_scene(d); }, 0},
      {"Y with automatic bridge points", [](SceneDice& d) { return y_scene(d, true); }, 0},
      {"2 to 1 over a canyon", canyon_merge_scene, 0},
      {"1 to 3, chain of bridges", one_to_three_scene, 0},
      {"X (composite to composite)", [](SceneDice& d) { return x_scene(d); }, 0},
      {"X with crossing names", [](SceneDice& d) { return x_scene(d, true); }, 0},
      {"long narrow canyon, automatic bridges", long_canyon_scene, 0},
      {"torus on its side", torus_scene, 1},
  };
  return all;
}

}  // namespace

TEST_CASE("generated branching stacks compile to closed manifold meshes of data points", "[branching][property]") {
  for (const auto& scene : scenes()) {
    for (std::uint32_t seed = 1; seed <= 8; ++seed) {
      SceneDice dice(seed);
      std::string text = to_sdl(scene.make(dice));
      INFO(scene.name << ", seed " << seed << "\n" << text);
      auto c = compile(text);
      INFO(c.diagnostics);
      REQUIRE(c.ok);
      const auto& r = c.unit.mesh_report;
      CHECK(r.ok());
      CHECK(r.boundary_edges == 0);
      CHECK(r.nonmanifold_edges == 0);
      CHECK(r.nonmanifold_vertices == 0);
      CHECK(r.self_intersections == 0);
      CHECK(r.added_vertices == 0);
      CHECK(r.unused_vertices == 0);
      CHECK(r.components == 1);
      CHECK(r.genus == scene.genus);
      CHECK(r.volume > 0);
    }
  }
}

TEST_CASE("annotated SDL writes the chosen bridges and compiles to the same mesh", "[branching][annotate]") {
  TempDir dir;
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    for (int kind = 0; kind < 2; ++kind) {
      SceneDice dice(seed);
      auto text = to_sdl(kind == 0 ? y_scene(dice, true) : long_canyon_scene(dice));
      INFO("seed " << seed << " kind " << kind);
      auto in = dir.write("in.sdl", text);
      auto annotated = run_sdlc({in, "--emit=sdl", "-o", "-"});
      REQUIRE(annotated.code == 0);
      // Every bridge now has its points, and a comment says why.
      CHECK(annotated.out.find("{ C1 }") == std::string::npos);
      CHECK(annotated.out.find(kind == 0 ? "% closest pair of points" : "% canyon:") != std::string::npos);
      auto out = dir.write("out.sdl", annotated.out);
      auto a = run_sdlc({in, "--emit=obj", "-o", "-"});
      auto b = run_sdlc({out, "--emit=obj", "-o", "-"});
      REQUIRE(a.code == 0);
      REQUIRE(b.code == 0);
      CHECK(a.out == b.out);
      // Annotating is idempotent: nothing is left to choose.
      auto again = run_sdlc({out, "--emit=sdl", "-o", "-"});
      CHECK(again.out == annotated.out);
    }
  }
}

TEST_CASE("a long narrow canyon gets two bridges, a short contact one", "[branching][canyon]") {
  SceneDice dice(3);
  auto c = compile(to_sdl(long_canyon_scene(dice)));
  REQUIRE(c.ok);
  CHECK(c.unit.stack.sections[1].bridges.size() == 2);
  CHECK(c.unit.stack.canyons.size() == 1);
  SceneDice dice2(3);
  auto y = compile(to_sdl(y_scene(dice2, true)));
  REQUIRE(y.ok);
  CHECK(y.unit.stack.sections[2].bridges.size() == 1);
  CHECK(y.unit.stack.canyons.empty());
}

namespace {

// Scene of an ambiguous link: S1 joins C0 and C1 toward S0, S0 does not.
std::string ambiguous_scene() {
  GenStack st;
  st.push_back({"S0", {{"C0", blob(-1.6, 0, 1, 1, 10, 0)}, {"C1", blob(1.6, 0, 1, 1, 10, 0)}}});
  GenSection s1{"S1", {{"C0", blob(-1.3, 0, 1, 1, 10, 1)}, {"C1", blob(1.3, 0, 1, 1, 10, 1)}}};
  s1.contours[0].adj.push_back(bridge(false, "C1", 0, 5));
  st.push_back(s1);
  st.push_back({"S2", {{"C0", blob(0, 0, 2.4, 1.1, 16, 2)}}});
  return to_sdl(st);
}

}  // namespace

TEST_CASE("an ambiguous link names the contours and the bridge to add", "[branching][link]") {
  TempDir dir;
  auto in = dir.write("amb.sdl", ambiguous_scene());
  auto r = run_sdlc({in, "--emit=none"});
  CHECK(r.code == 1);
  CHECK(r.err.find("[ambiguous-link]") != std::string::npos);
  CHECK(r.err.find("S1/C0 and S1/C1 (joined by ADJPREV) link to S0/C0 and S0/C1") != std::string::npos);
  CHECK(r.err.find("add { ADJNEXT { C1 } } to S0/C0") != std::string::npos);
  CHECK(r.err.find("isolated-contour") == std::string::npos);

  SECTION("--auto-bridges adds it, says so, and the annotated file needs no flag") {
    auto a = run_sdlc({in, "--auto-bridges", "--emit=obj", "-o", "-"});
    CHECK(a.code == 0);
    CHECK(a.err.find("[auto-bridge]") != std::string::npos);
    CHECK(a.err.find("added { ADJNEXT { C1 } } to S0/C0") != std::string::npos);
    auto annotated = run_sdlc({in, "--auto-bridges", "--emit=sdl", "-o", "-"});
    REQUIRE(annotated.code == 0);
    CHECK(annotated.out.find("% added by --auto-bridges") != std::string::npos);
    auto b = run_sdlc({dir.write("ann.sdl", annotated.out), "--emit=obj", "-o", "-"});
    CHECK(b.code == 0);
    CHECK(b.out == a.out);
  }
}

TEST_CASE("bridges that cross each other or run through a point are invalid", "[branching][bridges]") {
  GenStack st;
  st.push_back({"S0", {{"C0", blob(-1.6, 0, 1, 1, 8, 0)}, {"C1", blob(1.6, 0, 1, 1, 8, 0)}}});
  GenSection s1{"S1", {{"C0", blob(-1.6, 0, 1, 1, 8, 1)}, {"C1", blob(1.6, 0, 1, 1, 8, 1)}}};
  s1.contours[0].adj.push_back("{ ADJNEXT { C1 1 5 } { C1 7 3 } }");
  st.push_back(s1);
  st.push_back({"S2", {{"C0", blob(0, 0, 2.8, 1.2, 16, 2)}}});
  auto c = compile(to_sdl(st));
  CHECK_FALSE(c.ok);
  CHECK(c.diagnostics.find("two bridges of section S1 cross each other [invalid-bridge]") != std::string::npos);
}

namespace {

// Canyon triangles whose three corners lie on one wall (one contour).
std::size_t one_wall_triangles(const Unit& u) {
  const auto& m = u.stack.mesh;
  std::size_t n = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    if (m.triangle_origins[t].pass != TrianglePass::Canyon) continue;
    auto c = [&](int e) { return m.origins[m.triangles[t][e]].contour; };
    n += c(0) == c(1) && c(1) == c(2);
  }
  return n;
}

}  // namespace

// Two box contours bridged at their corners; C0's wall has a round bay, C1's
// is straight with few points, so Delaunay flips close the bay with chords
// (triangles on one wall).
std::string bay_scene() {
  auto bay = [](double z) {
    std::vector<Vec3> p{{-1, -2, z}, {-1, -1.2, z}};
    for (int deg = -60; deg <= 60; deg += 30) {
      double t = deg * std::numbers::pi / 180;
      p.push_back({-1 - 1.2 * std::cos(t), 1.2 * std::sin(t), z});
    }
    for (Vec3 q : {Vec3{-1, 1.2, z}, Vec3{-1, 2, z}, Vec3{-3, 2, z}, Vec3{-3, -2, z}}) p.push_back(q);
    return p;
  };
  auto box = [](double z) { return std::vector<Vec3>{{1, 2, z}, {1, 0, z}, {1, -2, z}, {3, -2, z}, {3, 2, z}}; };
  GenStack st;
  st.push_back({"S0", {{"C0", bay(0)}, {"C1", box(0)}}});
  st.push_back({"S1", {{"C0", bay(1), {"{ ADJNEXT { C1 0 2 } { C1 8 0 } }"}}, {"C1", box(1)}}});
  st.push_back({"S2", {{"C0", blob(0, 0, 3.4, 2.5, 20, 2)}}});
  return to_sdl(st);
}

TEST_CASE("the cross-canyon score trades one-wall triangles for ones across the canyon", "[branching][canyon]") {
  CompileOptions del, cross;
  cross.canyon_score = CanyonScore::CrossCanyon;
  auto a = compile(bay_scene(), del), b = compile(bay_scene(), cross);
  INFO(a.diagnostics << b.diagnostics);
  REQUIRE(a.ok);
  REQUIRE(b.ok);
  CHECK(a.unit.mesh_report.ok());
  CHECK(b.unit.mesh_report.ok());
  CHECK(one_wall_triangles(a.unit) > 0);
  CHECK(one_wall_triangles(b.unit) < one_wall_triangles(a.unit));
  // Only the canyon changes: as many triangles, the same surface around it.
  CHECK(a.unit.stack.mesh.triangles.size() == b.unit.stack.mesh.triangles.size());
  CHECK(a.unit.mesh_report.volume == Approx(b.unit.mesh_report.volume));
}

TEST_CASE("the Figure 7 canyon falls back to a polygon triangulation", "[branching][canyon]") {
  auto c = compile(read_file(std::string(SDLC_SOURCE_DIR) + "/tests/golden/branch/figure7.sdl"));
  REQUIRE(c.ok);
  CHECK(c.unit.mesh_report.ok());
  CHECK(c.diagnostics.find("[canyon-polygon]") != std::string::npos);
  REQUIRE(c.unit.stack.canyons.size() == 1);
  // A polygon of n points: n - 2 triangles, data points only.
  std::size_t canyon = 0;
  for (const auto& o : c.unit.stack.mesh.triangle_origins) canyon += o.pass == TrianglePass::Canyon;
  CHECK(canyon == c.unit.stack.canyons[0].ring.size() - 2);
}
