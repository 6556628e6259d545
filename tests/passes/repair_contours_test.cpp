// repair-contours on what real tools write (tests/golden/repair has the
// messages): the repaired contours are simple, the areas are the ones the
// trace encloses, --repair=none keeps the checker's errors, and generated
// stacks compile or are refused with an input error.
#include <catch2/catch.hpp>

#include "runtime/geometry/polygon.hpp"
#include "tests/support_random_stacks.hpp"

using namespace sdl;

namespace {

const char* kKeyhole = R"({ SECTION S0 1
  { CONTOUR a 12
    { 0 0 0 } { 10 0 0 } { 10 10 0 } { 0 10 0 } { 0 5 0 } { 3 5 0 }
    { 3 7 0 } { 7 7 0 } { 7 3 0 } { 3 3 0 } { 3 5 0 } { 0 5 0 } } }
{ SECTION S1 1
  { CONTOUR a 12
    { 0 0 1 } { 10 0 1 } { 10 10 1 } { 0 10 1 } { 0 5 1 } { 3 5 1 }
    { 3 7 1 } { 7 7 1 } { 7 3 1 } { 3 3 1 } { 3 5 1 } { 0 5 1 } } }
)";

double abs_area(const ast::Contour& c) {
  std::vector<Vec2> r;
  for (const auto& p : c.points) r.push_back({p.x, p.y});
  return std::fabs(signed_area(r));
}

CompileOptions with_repair(RepairMode m, InferMethod infer = InferMethod::Name) {
  CompileOptions o;
  o.repair = m;
  o.infer = infer;
  o.threads = 1;
  return o;
}

}  // namespace

TEST_CASE("a keyhole becomes an outer contour and a hole, and the tube through them a checked mesh of genus 1",
          "[repair]") {
  auto r = test::compile_in_process(kKeyhole, with_repair(RepairMode::Auto));
  INFO(r.diagnostics);
  REQUIRE(r.ok);
  CHECK_THAT(r.diagnostics, Catch::Contains("[repaired-contour]"));
  const auto& s = r.unit.ast.sections[0];
  REQUIRE(s.contours.size() == 2);
  CHECK(abs_area(s.contours[0]) == 100);
  CHECK(abs_area(s.contours[1]) == 16);
  CHECK(r.unit.mesh_report.ok());
  CHECK(r.unit.mesh_report.genus == 1);
  CHECK(r.unit.stack.mesh.added_vertex_count() == 0);
}

TEST_CASE("--repair=none keeps the self-intersection error", "[repair]") {
  auto r = test::compile_in_process(kKeyhole, with_repair(RepairMode::None));
  CHECK_FALSE(r.ok);
  CHECK_THAT(r.diagnostics, Catch::Contains("[self-intersection]"));
  CHECK_THAT(r.diagnostics, !Catch::Contains("[repaired-contour]"));
}

TEST_CASE("traces with points 1e8 and 1e17 away are repaired without overflowing the overlay's integers", "[repair]") {
  // Found by the fuzzer: Boost.Geometry rounds points that spread 1e7 or
  // more to integers as they are, and its determinants of those overflowed
  // 64 bits (undefined behaviour; the sanitizer build stops on it).
  const char* trace = R"({ SECTION S0 1
  { CONTOUR C0 { 6.2285 5.7654 0 } { 284 5.7654 0 } { 2 5 7 } { 2.2284 402.63 4 } { 2.8787 3.585 3 }
    { 9.0123 5.65 3 } { 28.5 -.2516 3 } { 7.8 6.3 1 } { 7.8 111111111111111111 3 } { 9.0123 5.611111 3 }
    { 9.0124 4.35 3 } } })";
  // The second: a spread of 1.1e8, which Boost.Geometry takes as integers unscaled.
  const char* wide = R"({ SECTION S1 1
  { CONTOUR C0 { 2.2284 5.7654 0 } { 2 5 7 } { 2 5 7 } { 1.22840 42.63 4 } { 3.8787 3.585 3 } { 9.012 35.65 3 }
    { 2.5 -1.258 3 } { 7.8 6.3 1 } { 4.8 111111113.7 3 } { 8.5 3.8742 3 } { 1.22840 42.63 4 } { 3.8787 3.585 3 }
    { 9.012 70.65 3 } { 2.5 -.1258 3 } { 7.8 6.3 1 } { 7.811 1111113.7 3 } { 8.5 4.8742 3 } { 7.0124 4.35 3 } } })";
  for (const char* text : {trace, wide}) {
    auto r = test::compile_in_process(text, with_repair(RepairMode::Auto));
    INFO(r.diagnostics);
    CHECK_THAT(r.diagnostics, Catch::Contains("[repaired-contour]"));
    CHECK_THAT(r.diagnostics, !Catch::Contains("internal error"));
    // Then refused as input: one section, or (the wide one) its pieces cross.
    CHECK_FALSE(r.ok);
    CHECK((r.diagnostics.find("[nothing-to-mesh]") != std::string::npos ||
           r.diagnostics.find("[contours-overlap]") != std::string::npos));
  }
}

TEST_CASE("a figure-eight with many points becomes its two lobes, with no point added", "[repair]") {
  // Two diamonds joined where the trace crosses itself between them.
  std::string sdl;
  for (int k = 0; k < 2; ++k)
    sdl += fmt::format("{{ SECTION S{0} 1 {{ CONTOUR a 10 {{ 0 0 {0} }} {{ 2 -1 {0} }} {{ 4 0 {0} }} {{ 5 1 {0} }} "
                       "{{ 6 2 {0} }} {{ 8 1 {0} }} {{ 6 0 {0} }} {{ 5 1.2 {0} }} {{ 4 2 {0} }} {{ 2 1 {0} }} }} }}\n",
                       k);
  auto r = test::compile_in_process(sdl, with_repair(RepairMode::Auto, InferMethod::Auto));
  INFO(r.diagnostics);
  REQUIRE(r.ok);
  CHECK(r.unit.ast.sections[0].contours.size() == 2);
  CHECK(r.unit.stack.mesh.added_vertex_count() == 0);
  CHECK(r.unit.mesh_report.ok());
}

TEST_CASE("generated stacks compile to checked meshes or are refused with an input error", "[repair][random]") {
  // Issue 12, item 2: no generated stack ends in mesh-invalid (composite
  // junctions are manifold by construction; mend-bands rebuilds the bands
  // no tiling gets right).
  std::size_t mesh_invalid = 0;
  for (std::uint32_t seed = 1; seed <= 200; ++seed) {
    auto stack = test::random_stack(seed);
    auto c = test::classify(stack.sdl, with_repair(RepairMode::Auto, InferMethod::Auto));
    INFO(stack.description << "\n" << c.diagnostics);
    CHECK(c.outcome != test::Outcome::InternalError);
    CHECK(c.outcome != test::Outcome::MeshInvalid);
    if (c.outcome == test::Outcome::InputError) CHECK_FALSE(c.code.empty());
    // Refusals are for input a user must fix, never a feature not built
    // (seeds 2 and 80: a hole whose contour merges into another's).
    CHECK(c.code != "not-implemented");
    mesh_invalid += c.outcome == test::Outcome::MeshInvalid;
  }
  CHECK(mesh_invalid == 0);
}

TEST_CASE("contours in one section only are refused as nothing to mesh, an input error, not a rejected mesh",
          "[repair][random]") {
  // As generated seed 1202: both blobs die after the first section.
  const std::string sdl =
      "{ SECTION S0 2\n"
      "  { CONTOUR b0 3 { 0 0 0 } { 1 0 0 } { 0 1 0 } }\n"
      "  { CONTOUR b1 3 { 3 0 0 } { 4 0 0 } { 3 1 0 } }\n"
      "}\n"
      "{ SECTION S1 0\n}\n"
      "{ SECTION S2 0\n}\n";
  for (auto infer : {InferMethod::Auto, InferMethod::Name}) {
    auto c = test::classify(sdl, with_repair(RepairMode::Auto, infer));
    INFO(c.diagnostics);
    CHECK(c.outcome == test::Outcome::InputError);
    CHECK(c.code == "nothing-to-mesh");
    CHECK_THAT(c.diagnostics, Catch::Contains("nothing to mesh") && !Catch::Contains("[mesh-invalid]"));
  }
}
