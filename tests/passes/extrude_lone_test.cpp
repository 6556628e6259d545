// --lone=slab: a contour linked to nothing becomes a closed slab of the
// section thickness, its own points at the bottom and as many added points
// at the top; without it such a contour makes no surface, as before.
#include <catch2/catch.hpp>
#include <regex>

#include "tests/support.hpp"
#include "tests/support_pipeline.hpp"

using namespace sdl;

namespace {

double reported(const std::string& stats, const char* what) {
  std::smatch m;
  REQUIRE(std::regex_search(stats, m, std::regex(std::string(what) + " ([0-9.e+-]+)")));
  return std::stod(m[1].str());
}

const char* kSquare = "{ SECTION S0 1\n  { CONTOUR sq 4 { 0 0 0 } { 2 0 0 } { 2 2 0 } { 0 2 0 } }\n}\n";

}  // namespace

TEST_CASE("a one-section contour extrudes into a closed slab of the given thickness", "[lone]") {
  auto r = run_sdlc({"-", "--lone=slab", "--slab-thickness=0.5", "--emit=none", "--stats"}, kSquare);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("mesh check: ok") && Catch::Contains("genus 0"));
  CHECK_THAT(r.out, Catch::Contains("added vertices 4,"));
  CHECK(reported(r.out, "volume") == Approx(4 * 0.5).epsilon(1e-12));
  CHECK(reported(r.out, "area") == Approx(2 * 4 + 4 * 2 * 0.5).epsilon(1e-12));
  CHECK_THAT(r.err, Catch::Contains("[lone-slab]") && Catch::Contains("0.5 thick (--slab-thickness)"));
}

TEST_CASE("under --caps=none the slab is open like every tube end", "[lone]") {
  auto r = run_sdlc({"-", "--lone=slab", "--slab-thickness=0.5", "--caps=none", "--emit=none", "--stats"}, kSquare);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("boundary edges 8 in 2 loops") && Catch::Contains("mesh check: ok"));
}

TEST_CASE("without --lone=slab a one-section stack still has nothing to mesh", "[lone]") {
  auto r = run_sdlc({"-", "--emit=none"}, kSquare);
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("[isolated-contour]") && Catch::Contains("--lone=slab would extrude it"));
  CHECK_THAT(r.err, Catch::Contains("nothing to mesh") && Catch::Contains("[nothing-to-mesh]"));
}

TEST_CASE("one section and no thickness given: an error, and no output file", "[lone]") {
  TempDir dir;
  auto out = dir.path / "slab.ply";
  auto r = run_sdlc({"-", "--lone=slab", "-o", out.string()}, kSquare);
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("[slab-thickness]") && Catch::Contains("give --slab-thickness"));
  CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("a lone contour with a lone hole extrudes into a slab with a hole through it", "[lone]") {
  const char* text =
      "{ SECTION S0 2\n"
      "  { CONTOUR outer 4 { 0 0 0 } { 4 0 0 } { 4 4 0 } { 0 4 0 } }\n"
      "  { CONTOUR hole 4 { 1 1 0 } { 3 1 0 } { 3 3 0 } { 1 3 0 } }\n"
      "}\n";
  auto r = run_sdlc({"-", "--lone=slab", "--slab-thickness=1", "--emit=none", "--stats"}, text);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("mesh check: ok") && Catch::Contains("genus 1"));
  CHECK(reported(r.out, "volume") == Approx((16 - 4) * 1.0).epsilon(1e-12));
}

TEST_CASE("in a stack a lone contour's slab is half the spacing to its nearest section", "[lone]") {
  const char* text =
      "{ SECTION S0 1\n  { CONTOUR t 3 { 0 0 0 } { 1 0 0 } { 0 1 0 } }\n}\n"
      "{ SECTION S1 2\n  { CONTOUR t 3 { 0 0 2 } { 1 0 2 } { 0 1 2 } }\n"
      "  { CONTOUR blob 4 { 5 0 2 } { 6 0 2 } { 6 1 2 } { 5 1 2 } }\n}\n"
      "{ SECTION S2 1\n  { CONTOUR t 3 { 0 0 3 } { 1 0 3 } { 0 1 3 } }\n}\n";
  auto plain = run_sdlc({"-", "--emit=none", "--stats"}, text);
  REQUIRE(plain.code == 0);
  CHECK(reported(plain.out, "volume") == Approx(0.5 * 3).epsilon(1e-12));
  auto slab = run_sdlc({"-", "--lone=slab", "--emit=none", "--stats"}, text);
  INFO(slab.err);
  REQUIRE(slab.code == 0);
  CHECK_THAT(slab.out, Catch::Contains("mesh check: ok") && Catch::Contains("2 components"));
  CHECK_THAT(slab.err, Catch::Contains("0.5 thick (half the spacing to S2)"));
  CHECK(reported(slab.out, "volume") == Approx(0.5 * 3 + 1 * 0.5).epsilon(1e-12));
}

TEST_CASE("a lone contour inside a contour that makes a surface is left out, not cut through it", "[lone]") {
  const char* text =
      "{ SECTION S0 1\n  { CONTOUR t 4 { 0 0 0 } { 4 0 0 } { 4 4 0 } { 0 4 0 } }\n}\n"
      "{ SECTION S1 2\n  { CONTOUR t 4 { 0 0 1 } { 4 0 1 } { 4 4 1 } { 0 4 1 } }\n"
      "  { CONTOUR speck 3 { 1 1 1 } { 2 1 1 } { 1 2 1 } }\n}\n";
  auto r = run_sdlc({"-", "--lone=slab", "--slab-thickness=0.5", "--emit=none", "--stats"}, text);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("mesh check: ok") && Catch::Contains("added vertices 0,"));
  CHECK_THAT(r.err, !Catch::Contains("[lone-slab]"));
  CHECK_THAT(r.err, Catch::Contains("S1/speck") && Catch::Contains("lies inside S1/t") &&
                        Catch::Contains("[isolated-contour]"));
}

TEST_CASE("--lone=auto makes a slab of an imported one-section object under --infer, and nothing else", "[extrude-lone]") {
  // Test1DenShaft in class_series.jser: one trace in one section of a 0.05 um series.
  const std::string sdl = "{ SECTION s0070 1 { CONTOUR shaft 4 { 0 0 3.5 } { 1 0 3.5 } { 1 1 3.5 } { 0 1 3.5 } } }\n";
  CompileOptions o;
  o.threads = 1;
  o.lone = LoneMode::Auto;
  o.import_thickness = 0.05;
  o.infer = InferMethod::Auto;
  auto r = test::compile_in_process(sdl, o);
  INFO(r.diagnostics);
  REQUIRE(r.ok);
  CHECK(r.diagnostics.find("[auto-slab]") != std::string::npos);
  CHECK(r.unit.stack.mesh.added_vertex_count() == 4);
  CHECK(r.unit.mesh_report.volume == Approx(0.05));
  // By name, or without a section thickness, it stays what it was: nothing to mesh.
  o.infer = InferMethod::Name;
  CHECK_FALSE(test::compile_in_process(sdl, o).ok);
  o.infer = InferMethod::Auto;
  o.import_thickness = 0;
  CHECK_FALSE(test::compile_in_process(sdl, o).ok);
}
