// --ends=half-slab (passes/surface/cap_ends.cpp): every capped face moves out
// by half the spacing to the section its tube comes from, so the volume
// grows by exactly the end faces' areas times those half spacings; the moved
// caps' points are added vertices, counted in a warning.
#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <string>
#include <vector>

#include "runtime/mesh/mesh_check.hpp"
#include "tests/support.hpp"
#include "tests/support_pipeline.hpp"

using namespace sdl;

namespace {

// An axis-aligned rectangle as an SDL contour at height z (counter-clockwise
// when `ccw`, as written; normalize orients it anyway).
std::string rect(const std::string& name, double x0, double y0, double x1, double y1, double z) {
  return fmt::format("{{ CONTOUR {} 4 {{ {} {} {} }} {{ {} {} {} }} {{ {} {} {} }} {{ {} {} {} }} }}\n", name, x0, y0,
                     z, x1, y0, z, x1, y1, z, x0, y1, z);
}

std::string section(const std::string& name, const std::vector<std::string>& contours) {
  std::string s = fmt::format("{{ SECTION {} {}\n", name, contours.size());
  for (const auto& c : contours) s += c;
  return s + "}\n";
}

struct Result {
  test::Compiled c;
  MeshReport report;
};

Result compile(const std::string& text, EndsMode ends) {
  CompileOptions o;
  o.ends = ends;
  Result r{test::compile_in_process(text, o), {}};
  INFO(r.c.diagnostics);
  REQUIRE(r.c.ok);
  r.report = r.c.unit.mesh_report;
  REQUIRE(r.report.ok());
  return r;
}

}  // namespace

TEST_CASE("half-slab ends: a prism grows by its end areas times half the spacing at each end", "[cap_ends][half_slab]") {
  // Spacing 1 below the middle section, 3 above it: the bottom moves 0.5, the top 1.5.
  const std::string text = section("S0", {rect("a", 0, 0, 4, 3, 0)}) + section("S1", {rect("a", 0, 0, 4, 3, 1)}) +
                           section("S2", {rect("a", 0, 0, 4, 3, 4)});
  const Result contour = compile(text, EndsMode::Contour);
  const Result half = compile(text, EndsMode::HalfSlab);
  CHECK(contour.report.volume == Approx(48));
  CHECK(half.report.volume == Approx(48 + 12 * 0.5 + 12 * 1.5));
  CHECK(half.report.area == Approx(contour.report.area + 14 * 0.5 + 14 * 1.5));
  CHECK(half.report.genus == 0);
  CHECK(contour.report.added_vertices == 0);
  CHECK(half.report.added_vertices == 8);
  CHECK(half.c.diagnostics ==
        "sdlc: warning: --ends=half-slab: 2 end faces moved out by half the section spacing, adding 8 points "
        "[half-slab-ends]\n");
  // The copies remember the data point they were moved from.
  const Mesh& m = half.c.unit.stack.mesh;
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    if (!m.added[v]) continue;
    const auto& o = m.origins[v];
    const auto& from = half.c.unit.stack.sections[o.section].contours[o.contour];
    const Vec3 p = from.points[o.point];
    CHECK(m.positions[v].x == p.x);
    CHECK(m.positions[v].y == p.y);
    CHECK(m.positions[v].z == (o.section == 0 ? -0.5 : 5.5));
  }
}

TEST_CASE("half-slab ends: annular ends and a closed cavity move out too", "[cap_ends][half_slab]") {
  // An outer block over S0..S3 (spacing 1); a hole through it from S1 to S2
  // makes a cavity, whose lids move into the material, away from the hole.
  auto outer = [](double z) { return rect("outer", 0, 0, 6, 6, z); };
  auto hole = [](double z) { return rect("hole", 2, 2, 4, 4, z); };
  const std::string cavity = section("S0", {outer(0)}) + section("S1", {outer(1), hole(1)}) +
                             section("S2", {outer(2), hole(2)}) + section("S3", {outer(3)});
  const Result c0 = compile(cavity, EndsMode::Contour), c1 = compile(cavity, EndsMode::HalfSlab);
  CHECK(c0.report.volume == Approx(36 * 3 - 4 * 1));
  CHECK(c1.report.volume == Approx(36 * 4 - 4 * 2));
  CHECK(c1.report.added_vertices == 16);
  // A tube with a hole all through: its ends are annuli.
  const std::string annulus = section("S0", {outer(0), hole(0)}) + section("S1", {outer(1), hole(1)});
  const Result a0 = compile(annulus, EndsMode::Contour), a1 = compile(annulus, EndsMode::HalfSlab);
  CHECK(a0.report.volume == Approx(32));
  CHECK(a1.report.volume == Approx(32 * 2));
  CHECK(a1.report.added_vertices == 16);
  CHECK(a1.report.genus == 1);
}

TEST_CASE("half-slab ends on the shipped examples and the cell: checked meshes, a warning, the convention in --stats",
          "[cap_ends][half_slab][driver]") {
  for (const std::string& path : {test::example("tube.sdl"), test::example("bifurcation.sdl"),
                                 test::example("figure1.sdl"),
                                 std::string(SDLC_SOURCE_DIR) + "/tests/golden/holes/cell.sdl"}) {
    INFO(path);
    auto r = run_sdlc({path, "--ends=half-slab", "-Wno-nested-contour", "--emit=none", "--stats"});
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("mesh check: ok") && Catch::EndsWith("ends: half-slab\n"));
    CHECK_THAT(r.err, Catch::Contains("[half-slab-ends]"));
    auto plain = run_sdlc({path, "-Wno-nested-contour", "--emit=none", "--stats"});
    CHECK_THAT(plain.out, Catch::EndsWith("ends: contour\n"));
  }
  CHECK(run_sdlc({test::example("tube.sdl"), "--ends=slab"}).code == 2);
}
