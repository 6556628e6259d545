// mend-bands: a band that no tiling builds without crossing becomes walls to
// mid-height and flat faces there, with its added points warned and
// counted; --no-added-points refuses it; bands that tile cleanly and the
// composite junctions that used to leave an edge in three or four
// triangles compile with no point added.
#include <catch2/catch.hpp>

#include "runtime/geometry/polygon.hpp"
#include "tests/support_random_stacks.hpp"

using namespace sdl;

namespace {

// tests/golden/mesh/fail_tiling_fold.sdl: a horseshoe over an equal one
// turned by 140 degrees; every metric and search folds the band.
const char* kFold = R"({ SECTION S0 1
  { CONTOUR horseshoe 10
    { 8.78 4.79 0 } { -2.47 9.69 0 } { -10 0 0 } { -2.47 -9.69 0 } { 8.78 -4.79 0 }
    { 5.27 -2.88 0 } { -1.48 -5.81 0 } { -6 0 0 } { -1.48 5.81 0 } { 5.27 2.88 0 } } }
{ SECTION S1 1
  { CONTOUR horseshoe 10
    { -9.71 2.39 2 } { -4.72 -8.82 2 } { 7.37 -6.75 2 } { 8.37 5.47 2 } { -3.23 9.46 2 }
    { -1.94 5.68 2 } { 5.02 3.28 2 } { 4.42 -4.05 2 } { -2.83 -5.29 2 } { -5.83 1.44 2 } } }
)";

double contour_area(const ast::Contour& c) {
  std::vector<Vec2> r;
  for (const auto& p : c.points) r.push_back({p.x, p.y});
  return std::fabs(signed_area(r));
}

CompileOptions inferred() {
  CompileOptions o;
  o.threads = 1;
  o.infer = InferMethod::Auto;
  o.repair = RepairMode::Auto;
  return o;
}

}  // namespace

TEST_CASE("a band every tiling folds is rebuilt with added points and passes the checker", "[mend-bands]") {
  auto r = test::compile_in_process(kFold);
  INFO(r.diagnostics);
  REQUIRE(r.ok);
  CHECK(r.diagnostics.find("[band-added-points]") != std::string::npos);
  // A copy of each of the 20 points at mid-height, and one point at each of
  // the 20 crossings of the two horseshoes there, as the warning says.
  CHECK(r.unit.stack.mesh.added_vertex_count() == 40);
  CHECK(r.diagnostics.find("adding 40 points (20 where the two sides cross)") != std::string::npos);
  CHECK(r.unit.mesh_report.ok());
  CHECK(r.unit.mesh_report.components == 1);
  // Half the spacing above each contour: the volume is the mean area times the spacing.
  const double a0 = contour_area(r.unit.ast.sections[0].contours[0]), a1 = contour_area(r.unit.ast.sections[1].contours[0]);
  CHECK(r.unit.mesh_report.volume == Approx(0.5 * (a0 + a1) * 2.0).epsilon(1e-9));
}

TEST_CASE("--no-added-points refuses that band with an error naming it", "[mend-bands]") {
  CompileOptions o;
  o.no_added_points = true;
  auto r = test::compile_in_process(kFold, o);
  CHECK_FALSE(r.ok);
  CHECK(r.diagnostics.find("no tiling makes a valid band of S0/horseshoe to S1/horseshoe") != std::string::npos);
  CHECK(r.diagnostics.find("[band-needs-points]") != std::string::npos);
}

TEST_CASE("bands that tile cleanly are left as tiled, with no point added", "[mend-bands]") {
  std::string sdl;
  for (int k = 0; k < 3; ++k)
    sdl += fmt::format("{{ SECTION S{0} 1 {{ CONTOUR a 4 {{ 0 0 {0} }} {{ 4 0 {0} }} {{ 4 3 {0} }} {{ 0 3 {0} }} }} }}\n", k);
  auto r = test::compile_in_process(sdl);
  REQUIRE(r.ok);
  CHECK(r.diagnostics.find("band-added-points") == std::string::npos);
  CHECK(r.unit.stack.mesh.added_vertex_count() == 0);
}

TEST_CASE("composite junctions that left an edge in three triangles compile with no point added", "[mend-bands]") {
  // Seed 23: a composite with one bridge over a 3-point contour, where the
  // optimal band fanned a whole contour between the bridge's two visits to
  // one point. Seeds 71 and 994: a single bridge chosen inside the other
  // direction's canyon, whose face met both bands on it.
  for (std::uint32_t seed : {23u, 71u, 994u}) {
    auto stack = test::random_stack(seed);
    auto r = test::compile_in_process(stack.sdl, inferred());
    INFO(stack.description << "\n" << r.diagnostics);
    CHECK(r.ok);
    CHECK(r.unit.mesh_report.nonmanifold_edges == 0);
    CHECK(r.diagnostics.find("band-added-points") == std::string::npos);
    CHECK(r.unit.stack.mesh.added_vertex_count() == 0);
  }
}

TEST_CASE("bands of two tubes that cross each other are rebuilt together", "[mend-bands]") {
  // Seed 151: three blobs whose bands cross between the sections.
  auto stack = test::random_stack(151);
  auto r = test::compile_in_process(stack.sdl, inferred());
  INFO(stack.description << "\n" << r.diagnostics);
  REQUIRE(r.ok);
  CHECK(r.diagnostics.find("[band-added-points]") != std::string::npos);
  CHECK(r.unit.mesh_report.ok());
  CHECK(r.unit.band_points == r.unit.stack.mesh.added_vertex_count());
}

TEST_CASE("a hole that moves from one contour to another is rebuilt with the bands around it", "[mend-bands]") {
  // By name: A and B go on, h is a hole of A below and of B above. No band
  // of the hole can stay inside its material; mend-bands builds the pair
  // from the regions the contours bound.
  auto square = [](const char* name, double x0, double y0, double s, double z, bool hole) {
    std::string pts;
    const double xs[4] = {x0, x0 + s, x0 + s, x0}, ys[4] = {y0, y0, y0 + s, y0 + s};
    for (int i = 0; i < 4; ++i) {
      const int j = hole ? 3 - i : i;
      pts += fmt::format(" {{ {} {} {} }}", xs[j], ys[j], z);
    }
    return fmt::format("  {{ CONTOUR {} 4{} }}\n", name, pts);
  };
  std::string sdl = "{ SECTION S0 3\n" + square("A", 0, 0, 4, 0, false) + square("h", 1, 1, 2, 0, true) +
                    square("B", 6, 0, 4, 0, false) + "}\n{ SECTION S1 3\n" + square("A", 0, 0, 4, 1, false) +
                    square("B", 6, 0, 4, 1, false) + square("h", 7, 1, 2, 1, true) + "}\n";
  auto r = test::compile_in_process(sdl);
  INFO(sdl << r.diagnostics);
  REQUIRE(r.ok);
  CHECK(r.diagnostics.find("[band-added-points]") != std::string::npos);
  CHECK(r.unit.mesh_report.ok());
  // Below mid-height A less h and B, above A and B less h: 2 x (16 - 4 + 16) / 2.
  CHECK(r.unit.mesh_report.volume == Approx(28.0));
}
