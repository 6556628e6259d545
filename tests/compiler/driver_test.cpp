// The driver as a user meets it: exit codes, where output goes, and that a
// failing run never leaves an output file behind.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "compiler/driver.hpp"
#include "runtime/mesh/mesh_check.hpp"
#include "tests/support.hpp"
#include "tests/support_pipeline.hpp"

using namespace sdl;
namespace fs = std::filesystem;

TEST_CASE("compiling the shipped tube writes a checked PLY", "[driver]") {
  TempDir dir;
  auto out = dir.path / "tube.ply";
  auto r = run_sdlc({test::example("tube.sdl"), "-o", out.string(), "--stats"});
  CHECK(r.code == 0);
  CHECK(r.err.empty());
  REQUIRE(fs::exists(out));
  CHECK(r.out.find("mesh check: ok") != std::string::npos);
  auto again = run_sdlc({"check-mesh", out.string()});
  CHECK(again.code == 0);
}

TEST_CASE("a file with errors exits 1 and writes nothing", "[driver]") {
  TempDir dir;
  auto in = dir.write("bad.sdl", "{ SECTION S0 1 { CONTOUR C0 3 { 0 0 0 } { 1 0 0 } } }\n");
  auto out = dir.path / "bad.ply";
  auto r = run_sdlc({in, "-o", out.string()});
  CHECK(r.code == 1);
  CHECK(r.err.find("error:") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(dir.path)) CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);
}

TEST_CASE("diagnostics are GNU-style with a code, a source line and a caret", "[driver]") {
  TempDir dir;
  auto in = dir.write("count.sdl", "{ SECTION S0 2\n  { CONTOUR C0 3 { 0 0 0 } { 1 0 0 } { 0 1 0 } }\n}\n");
  auto r = run_sdlc({"lint", in});
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::StartsWith(in + ":1:11: error: section S0 has 1 contour but declares 2 [count-mismatch]\n"
                                          "{ SECTION S0 2\n"
                                          "          ^~\n"));
  CHECK_THAT(r.err, Catch::Contains(in + ":1:14: note: count declared here\n"));
}

TEST_CASE("JSON diagnostics carry code, severity, location and notes", "[driver]") {
  TempDir dir;
  auto in = dir.write("count.sdl", "{ SECTION S0 2\n  { CONTOUR C0 3 { 0 0 0 } { 1 0 0 } { 0 1 0 } }\n}\n");
  auto r = run_sdlc({"lint", "--diagnostics-format=json", in});
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("\"code\":\"count-mismatch\""));
  CHECK_THAT(r.err, Catch::Contains("\"line\":1,\"column\":11"));
  CHECK_THAT(r.err, Catch::Contains("\"notes\":[{\"message\":\"count declared here\""));
}

TEST_CASE("-Wno-<code> silences a warning and -Werror promotes it", "[driver]") {
  TempDir dir;
  auto in = dir.write("closing.sdl",
                      "{ SECTION S0 1 { CONTOUR C0 4 { 0 0 0 } { 1 0 0 } { 0 1 0 } { 0 0 0 } } }\n");
  auto plain = run_sdlc({"lint", in});
  CHECK(plain.code == 0);
  CHECK_THAT(plain.err, Catch::Contains("warning:") && Catch::Contains("[closing-point]"));
  auto quiet = run_sdlc({"lint", "-Wno-closing-point", in});
  CHECK(quiet.code == 0);
  CHECK_THAT(quiet.err, !Catch::Contains("[closing-point]"));
  auto strict = run_sdlc({"lint", "-Werror", in});
  CHECK(strict.code == 1);
  CHECK_THAT(strict.err, Catch::Contains("error:") && Catch::Contains("[closing-point]"));
  auto wrong = run_sdlc({"lint", "-Wno-count-mismatch", in});
  CHECK(wrong.code == 2);
}

TEST_CASE("a missing input is an io-error, not a crash", "[driver]") {
  auto r = run_sdlc({"lint", "/nonexistent/x.sdl"});
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("cannot open '/nonexistent/x.sdl'") && Catch::Contains("[io-error]"));
}

TEST_CASE("standard input and output are '-'", "[driver]") {
  std::string text = test::read_file(test::example("tube.sdl"));
  auto r = run_sdlc({"-", "-o", "-", "--emit=obj"}, text);
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("\nf "));
  auto no_out = run_sdlc({"-"}, text);
  CHECK(no_out.code == 2);
}

TEST_CASE("an unknown output extension is reported", "[driver]") {
  auto r = run_sdlc({test::example("tube.sdl"), "-o", "tube.stp"});
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("[unknown-format]"));
}

TEST_CASE("--stop-after and --dump-after show the IR between passes", "[driver]") {
  auto r = run_sdlc({test::example("tube.sdl"), "--emit=ir", "--stop-after=link-contours", "--verify-each"});
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::StartsWith("; IR after link-contours\n"));
  CHECK_THAT(r.out, Catch::Contains("link S0 [vessel] -> S1 [vessel] tube=vessel"));
  CHECK_THAT(r.out, Catch::Contains("triangles=0"));
  auto bad = run_sdlc({test::example("tube.sdl"), "--stop-after=nope"});
  CHECK(bad.code == 2);
}

TEST_CASE("--time-passes times reading, every pass that ran and writing, on standard error", "[driver]") {
  TempDir dir;
  auto r = run_sdlc({test::example("tube.sdl"), "-o", (dir.path / "t.ply").string(), "--time-passes"});
  CHECK(r.code == 0);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Catch::StartsWith("sdlc: time per phase"));
  for (const char* phase : {"read + parse", "check", "tile-contours", "verify-mesh", "write", "total"})
    CHECK_THAT(r.err, Catch::Contains(std::string("\n  ") + phase + " "));
  auto early = run_sdlc({test::example("tube.sdl"), "--stop-after=normalize", "--emit=none", "--time-passes"});
  CHECK(early.code == 0);
  CHECK_THAT(early.err, Catch::Contains("  normalize ") && !Catch::Contains("link-contours"));
}

TEST_CASE("fmt --check lists files that are not canonical", "[driver][fmt]") {
  TempDir dir;
  auto messy = dir.write("messy.sdl", "{SECTION S0 {CONTOUR C0 {0 0 0}{1 0 0}{0 1 0}}}\n");
  auto r = run_sdlc({"fmt", "--check", messy});
  CHECK(r.code == 1);
  CHECK(r.out == messy + "\n");
  auto fix = run_sdlc({"fmt", "-i", messy});
  CHECK(fix.code == 0);
  auto again = run_sdlc({"fmt", "--check", messy});
  CHECK(again.code == 0);
  CHECK(again.out.empty());
  CHECK_THAT(test::read_file(messy), Catch::StartsWith("{ SECTION S0 1\n  { CONTOUR C0 3\n    { 0 0 0 }\n"));
}

TEST_CASE("a warning of a pass after lowering still shows its source line, though the text was released",
          "[driver]") {
  TempDir dir;
  const std::string sdl =
      "{ SECTION S0 1\n  { CONTOUR C0 3 { 0 0 0 } { 1 0 0 } { 0 1 0 } }\n}\n"
      "{ SECTION S1 2\n  { CONTOUR C0 3 { 0 0 1 } { 1 0 1 } { 0 1 1 } }\n"
      "  { CONTOUR lone 3 { 5 5 1 } { 6 5 1 } { 5 6 1 } }\n}\n";
  auto in = dir.write("lone.sdl", sdl);
  auto r = run_sdlc({in, "-o", (dir.path / "t.ply").string()});
  CHECK(r.code == 0);
  CHECK_THAT(r.err, Catch::Contains(in + ":6:13: warning: ") &&
                        Catch::Contains("\n  { CONTOUR lone 3 { 5 5 1 } { 6 5 1 } { 5 6 1 } }\n            ^~~~\n"));
  // Standard input keeps its text: the same lines.
  auto piped = run_sdlc({"-", "-o", (dir.path / "u.ply").string()}, sdl);
  CHECK_THAT(piped.err, Catch::Contains("<stdin>:6:13: warning: ") && Catch::Contains("\n            ^~~~\n"));
}

TEST_CASE("a warning of check, the first pass, shows its source line: the text released before it is read back",
          "[driver]") {
  TempDir dir;
  const std::string sdl =
      "{ SECTION S0 1\n  { CONTOUR C0 4\n    { 0 0 0 }\n    { 1 0 0 }\n    { 1 0 0 }\n    { 0 1 0 }\n  }\n}\n"
      "{ SECTION S1 1\n  { CONTOUR C0 3 { 0 0 1 } { 1 0 1 } { 0 1 1 } }\n}\n";
  auto in = dir.write("repeat.sdl", sdl);
  auto r = run_sdlc({in, "-o", (dir.path / "t.ply").string()});
  CHECK(r.code == 0);
  CHECK_THAT(r.err, Catch::Contains(in + ":5:5: warning: ") && Catch::Contains("[repeated-point]") &&
                        Catch::Contains("\n    { 1 0 0 }\n    ^~~~~~~~~\n"));
  // Released before the passes, not only after lowering.
  PipelineOptions release;
  release.release_front_end = true;
  release.stop_after = "check";
  SourceFile source(in, sdl);
  source.read_from(*SourceFile::stamp(in));
  DiagnosticEngine diags;
  Unit unit;
  unit.source = &source;
  unit.ast = parse_sdl(source, diags);
  std::ostringstream dump;
  run_pipeline(unit, CompileOptions{}, release, diags, dump);
  CHECK(source.text_released());
}

// With nothing reading the syntax tree after lower-to-ir, the pipeline drops
// it there: the IR, the mesh and the diagnostics are what they are with the
// tree kept.
TEST_CASE("lowering that consumes the tree's points builds the same IR and mesh", "[driver]") {
  const std::string text = test::read_file(test::example("bifurcation.sdl"));
  PipelineOptions consume;
  consume.release_front_end = true;
  const auto kept = test::compile_in_process(text);
  const auto freed = test::compile_in_process(text, {}, consume);
  REQUIRE(kept.ok);
  REQUIRE(freed.ok);
  CHECK(freed.unit.ast.sections.empty());  // the pipeline dropped the tree after lowering
  bool any_points = false;
  for (const auto& sec : kept.unit.ast.sections)
    for (const auto& c : sec.contours) any_points = any_points || !c.points.empty();
  CHECK(any_points);
  const ir::Stack &a = kept.unit.stack, &b = freed.unit.stack;
  REQUIRE(a.sections.size() == b.sections.size());
  for (std::size_t k = 0; k < a.sections.size(); ++k) {
    REQUIRE(a.sections[k].contours.size() == b.sections[k].contours.size());
    for (std::size_t i = 0; i < a.sections[k].contours.size(); ++i) {
      CHECK(a.sections[k].contours[i].points == b.sections[k].contours[i].points);
      CHECK(a.sections[k].contours[i].file_index == b.sections[k].contours[i].file_index);
    }
  }
  CHECK(a.mesh.positions == b.mesh.positions);
  CHECK(a.mesh.triangles == b.mesh.triangles);
  CHECK(kept.diagnostics == freed.diagnostics);
}

// The driver frees the contours' points before verify-mesh (the mesh holds
// them); what the checker and the back ends read must not change with it.
TEST_CASE("releasing the contours' points before verify-mesh changes neither the mesh nor its report", "[driver]") {
  const std::string text = test::read_file(test::example("bifurcation.sdl"));
  PipelineOptions release;
  release.release_contour_points = true;
  const auto kept = test::compile_in_process(text);
  const auto freed = test::compile_in_process(text, {}, release);
  REQUIRE(kept.ok);
  REQUIRE(freed.ok);
  const ir::Stack &a = kept.unit.stack, &b = freed.unit.stack;
  CHECK_FALSE(a.contour_points_released);
  CHECK(b.contour_points_released);
  for (const auto& sec : b.sections)
    for (const auto& c : sec.contours) CHECK(c.points.empty());
  CHECK(a.mesh.positions == b.mesh.positions);
  CHECK(a.mesh.triangles == b.mesh.triangles);
  REQUIRE(a.mesh.triangle_origins.size() == b.mesh.triangle_origins.size());
  for (std::size_t t = 0; t < a.mesh.triangle_origins.size(); ++t) {
    const TriangleOrigin &x = a.mesh.triangle_origins[t], &y = b.mesh.triangle_origins[t];
    CHECK((x.pass == y.pass && x.tube == y.tube && x.section_pair == y.section_pair));
  }
  CHECK(format_report(kept.unit.mesh_report) == format_report(freed.unit.mesh_report));
  CHECK(kept.diagnostics == freed.diagnostics);
  CHECK(verify_ir(freed.unit).empty());
}
