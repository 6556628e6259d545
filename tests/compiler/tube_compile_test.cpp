// Compiling tubes through the driver in every output format: what sdlc
// writes is read back by the independent reader (tests/tools/meshread.py)
// and by sdlc's own readers with the vertex and face counts that sdlc's
// --stats report gives; positions survive exactly (float32: as floats).
// Also the check-tiling warning as a user sees it through the driver.
#include <catch2/catch.hpp>

#include <cstdio>
#include <fmt/format.h>
#include <regex>

#include "runtime/mesh/mesh_check.hpp"
#include "runtime/mesh/mesh_io.hpp"
#include "support.hpp"
#include "support_shapes.hpp"

using namespace sdl;

namespace {

struct Counts {
  long vertices = -1, faces = -1;
};

// `mesh: N vertices, M triangles` from --stats.
Counts sdlc_counts(const std::string& stats) {
  std::smatch m;
  const std::regex re("mesh: ([0-9]+) vertices, ([0-9]+) triangles");
  if (!std::regex_search(stats, m, re)) return {};
  return {std::stol(m[1]), std::stol(m[2])};
}

// `vertices N faces M` from meshread.py --check; faces -1 when it fails.
Counts meshread_counts(const std::string& file) {
  const std::string cmd = fmt::format("python3 '{}/tests/tools/meshread.py' --check '{}' 2>&1", SDLC_SOURCE_DIR, file);
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  INFO(cmd << "\n" << out);
  CHECK(status == 0);
  std::smatch m;
  if (!std::regex_search(out, m, std::regex("vertices ([0-9]+) faces ([0-9]+)"))) return {};
  return {std::stol(m[1]), std::stol(m[2])};
}

struct Format {
  const char* name;
  std::vector<std::string> args;
  std::string extension;
  bool is_float;
};

const std::vector<Format> kFormats = {
    {"obj", {"--emit=obj"}, "obj", false},
    {"ply ascii", {"--emit=ply", "--ply-encoding=ascii"}, "ply", false},
    {"ply binary double", {"--emit=ply", "--ply-encoding=binary"}, "ply", false},
    {"ply binary float", {"--emit=ply", "--ply-encoding=binary", "--ply-float"}, "ply", true},
};

}  // namespace

TEST_CASE("every output format reads back with the counts sdlc reports", "[tube][mesh-io]") {
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> inputs = {
      {"tube", test::example("tube.sdl")},
      {"figure1", test::example("figure1.sdl")},
      {"mixed", dir.write("mixed.sdl", test::to_sdl(test::mixed_counts(8, 200, 3)))},
      {"tiny", dir.write("tiny.sdl", test::to_sdl(test::scaled(test::twisted(12, 4, 0.3), 1e-6)))},
  };
  for (const auto& [name, input] : inputs)
    for (const Format& f : kFormats) {
      INFO(name << " as " << f.name);
      const std::string out = (dir.path / fmt::format("{}-{}.{}", name, f.name, f.extension)).string();
      std::vector<std::string> args{input, "-o", out, "--stats"};
      args.insert(args.end(), f.args.begin(), f.args.end());
      const RunResult r = run_sdlc(args);
      INFO(r.err);
      REQUIRE(r.code == 0);
      const Counts reported = sdlc_counts(r.out);
      REQUIRE(reported.vertices > 0);
      REQUIRE(reported.faces > 0);

      const Counts independent = meshread_counts(out);
      CHECK(independent.vertices == reported.vertices);
      CHECK(independent.faces == reported.faces);

      std::string error;
      const std::string bytes = test::read_file(out);
      const auto mesh = f.extension == "obj" ? read_obj(bytes, error) : read_ply(bytes, error);
      INFO(error);
      REQUIRE(mesh);
      CHECK(static_cast<long>(mesh->positions.size()) == reported.vertices);
      CHECK(static_cast<long>(mesh->triangles.size()) == reported.faces);
      CHECK(check_mesh(*mesh).ok());
      // The same positions in every format (float32 rounds them).
      const std::string reference = (dir.path / fmt::format("{}-ref.ply", name)).string();
      REQUIRE(run_sdlc({input, "-o", reference}).code == 0);
      const auto exact = read_ply(test::read_file(reference), error);
      REQUIRE(exact);
      REQUIRE(exact->positions.size() == mesh->positions.size());
      std::size_t differ = 0;
      for (std::size_t v = 0; v < mesh->positions.size(); ++v) {
        Vec3 p = exact->positions[v];
        if (f.is_float)
          p = {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
        if (!(p == mesh->positions[v])) ++differ;
      }
      CHECK(differ == 0);
      CHECK(mesh->triangles == exact->triangles);
    }
}

TEST_CASE("a folding tiling warns naming the pair and still gives a valid mesh", "[tube][check-tiling]") {
  // A horseshoe over a smaller one turned by 160 degrees (as in
  // tests/golden/mesh/tiling_fold.sdl): the area optimum crosses itself.
  const std::string sdl =
      "{ SECTION S0 1 { CONTOUR shoe 10 { 8.78 4.79 0 } { -2.47 9.69 0 } { -10 0 0 } { -2.47 -9.69 0 }\n"
      "  { 8.78 -4.79 0 } { 5.27 -2.88 0 } { -1.48 -5.81 0 } { -6 0 0 } { -1.48 5.81 0 } { 5.27 2.88 0 } } }\n"
      "{ SECTION S1 1 { CONTOUR shoe 10 { -5.92 -0.95 2 } { -0.55 -5.97 2 } { 5.65 -2.01 2 } { 3.35 4.98 2 }\n"
      "  { -4 4.47 2 } { -2.4 2.68 2 } { 2.01 2.99 2 } { 3.39 -1.21 2 } { -0.33 -3.58 2 } { -3.55 -0.57 2 } } }\n";
  for (const char* threads : {"1", "2"}) {
    const RunResult r = run_sdlc({"-", "-o", "-", "--emit=ply", "-j", threads}, sdl);
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(r.err.find("warning: the optimal tiling of S0/shoe and S1/shoe crosses itself") != std::string::npos);
    CHECK(r.err.find("[tiling-self-intersection]") != std::string::npos);
    CHECK(r.err.find("used --metric=volume --search=exact instead") != std::string::npos);
    std::string error;
    const auto mesh = read_ply(r.out, error);
    REQUIRE(mesh);
    const MeshReport report = check_mesh(*mesh);
    INFO(format_report(report));
    CHECK(report.ok());
    CHECK(mesh->triangles.size() == 20 + 2 * 8);
  }
  // -Werror makes it an error: no mesh is written.
  const RunResult strict = run_sdlc({"-", "-o", "-", "--emit=ply", "-Werror"}, sdl);
  CHECK(strict.code == 1);
  CHECK(strict.out.empty());
}
