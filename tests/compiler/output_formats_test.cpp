// Every shipped example compiles to STL (binary and ASCII) and VTP, and
// each reads back to the mesh its PLY holds: the same vertex and triangle
// counts, the same volume, and in VTP the same tube per triangle.
#include <catch2/catch.hpp>
#include <filesystem>

#include "runtime/mesh/mesh_check.hpp"
#include "runtime/mesh/mesh_io.hpp"
#include "runtime/mesh/mesh_stl.hpp"
#include "tests/support.hpp"
#include "tests/support_vtp.hpp"

using namespace sdl;

namespace {

Mesh compile_and_read(const std::string& example, const std::vector<std::string>& extra, const std::string& out) {
  std::vector<std::string> args = {example, "-o", out};
  args.insert(args.end(), extra.begin(), extra.end());
  auto r = run_sdlc(args);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const std::string bytes = test::read_file(out);
  std::string error;
  const auto ext = std::filesystem::path(out).extension();
  auto m = ext == ".ply" ? read_ply(bytes, error) : ext == ".stl" ? read_stl(bytes, error) : test::read_vtp(bytes, error);
  INFO(error);
  REQUIRE(m);
  return *m;
}

}  // namespace

TEST_CASE("the shipped examples read back from STL and VTP as from PLY", "[driver][stl][vtp]") {
  TempDir dir;
  int examples = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(SDLC_SOURCE_DIR) + "/examples")) {
    if (entry.path().extension() != ".sdl" || entry.path().filename() == "mistakes.sdl") continue;  // errors on purpose
    ++examples;
    const std::string ex = entry.path().string();
    INFO(ex);
    const Mesh ply = compile_and_read(ex, {}, (dir.path / "m.ply").string());
    const MeshReport want = check_mesh(ply);
    REQUIRE(want.ok());
    for (const auto& [name, extra] : std::vector<std::pair<std::string, std::vector<std::string>>>{
             {"m.stl", {}}, {"a.stl", {"--stl-encoding=ascii"}}, {"m.vtp", {}}}) {
      INFO(name);
      const Mesh back = compile_and_read(ex, extra, (dir.path / name).string());
      const MeshReport got = check_mesh(back);
      CHECK(got.ok());
      CHECK(back.positions.size() == ply.positions.size());
      CHECK(back.triangles.size() == ply.triangles.size());
      CHECK(got.genus == want.genus);
      // Binary STL rounds corners to float32; ASCII STL and VTP keep them.
      CHECK(got.volume == Approx(want.volume).epsilon(name == "m.stl" ? 1e-6 : 1e-12));
      if (name == "m.vtp") {
        CHECK(back.positions == ply.positions);
        CHECK(back.triangles == ply.triangles);
        CHECK(back.tube_names == ply.tube_names);
        for (std::size_t t = 0; t < ply.triangles.size(); ++t)
          CHECK(back.triangle_origins[t].tube == ply.triangle_origins[t].tube);
      }
    }
  }
  CHECK(examples >= 3);
}

TEST_CASE("--emit=stl and --emit=vtp write to standard output; check-mesh reads STL", "[driver][stl][vtp]") {
  const std::string ex = test::example("bifurcation.sdl");
  auto stl = run_sdlc({ex, "--emit=stl", "--stl-encoding=ascii", "-o", "-"});
  REQUIRE(stl.code == 0);
  CHECK(stl.out.rfind("solid sdlc\n", 0) == 0);
  auto check = run_sdlc({"check-mesh", "--format=stl", "-"}, stl.out);
  CHECK(check.code == 0);
  CHECK_THAT(check.out, Catch::Contains("mesh check: ok"));
  auto bin = run_sdlc({ex, "--emit=stl", "-o", "-"});
  REQUIRE(bin.code == 0);
  CHECK(run_sdlc({"check-mesh", "--format=stl", "-"}, bin.out).code == 0);
  auto vtp = run_sdlc({ex, "--emit=vtp", "-o", "-"});
  REQUIRE(vtp.code == 0);
  CHECK(vtp.out.find("<CellData Scalars=\"tube\">") != std::string::npos);
}

TEST_CASE("a malformed STL is an io-error of check-mesh", "[driver][stl]") {
  TempDir dir;
  auto path = dir.write("bad.stl", "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0\n");
  auto r = run_sdlc({"check-mesh", path});
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("bad.stl: error: line 4: the file ends where a number should be [io-error]"));
}
