// Surface fitting (--fit, passes/surface/fit_surface.cpp) as a user sees it:
// through the driver, on solids whose true surface is known
// (bench/fit_shapes.hpp). The fitted mesh passes the checker, keeps every
// data point bit for bit when interpolating, is closer to the true surface
// and to its volume than the flat mesh, keeps its caps planar, and says how
// many points it added.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <regex>
#include <set>
#include <tuple>

#include "bench/fit_branches.hpp"
#include "bench/fit_shapes.hpp"
#include "runtime/mesh/mesh_check.hpp"
#include "runtime/mesh/mesh_io.hpp"
#include "tests/support.hpp"
#include "tests/support_realdata.hpp"

using namespace sdl;

namespace {

struct Fitted {
  RunResult run;
  Mesh mesh;
};

// `sdlc - -o - --emit=ply ARGS` on the shape's SDL; the PLY read back.
Fitted compile(const std::string& sdl, std::vector<std::string> args) {
  args.insert(args.begin(), {"-", "-o", "-", "--emit=ply"});
  Fitted f{run_sdlc(args, sdl), {}};
  REQUIRE(f.run.code == 0);
  std::string error;
  auto mesh = read_ply(f.run.out, error);
  REQUIRE(mesh);
  f.mesh = std::move(*mesh);
  return f;
}

bool checks(const Mesh& mesh) {
  MeshCheckOptions o;
  o.allow_added_vertices = true;  // a file carries no origins
  const MeshReport r = check_mesh(mesh, o);
  INFO(format_report(r));
  return r.ok();
}

std::vector<Vec3> data_points(const std::string& sdl) {
  std::vector<Vec3> pts;
  std::regex re(R"(\{ (\S+) (\S+) (\S+) \})");
  for (auto it = std::sregex_iterator(sdl.begin(), sdl.end(), re); it != std::sregex_iterator(); ++it)
    pts.push_back({std::stod((*it)[1].str()), std::stod((*it)[2].str()), std::stod((*it)[3].str())});
  return pts;
}

using Key = std::tuple<double, double, double>;
std::set<Key> positions(const Mesh& m) {
  std::set<Key> s;
  for (const Vec3& p : m.positions) s.insert({p.x, p.y, p.z});
  return s;
}

}  // namespace

TEST_CASE("--fit=none (the default) writes exactly the flat mesh", "[fit]") {
  const std::string sdl = bench::sphere_shape(8, 32).sdl;
  const auto plain = run_sdlc({"-", "-o", "-", "--emit=ply"}, sdl);
  const auto none = run_sdlc({"-", "-o", "-", "--emit=ply", "--fit=none", "--fit-levels=3"}, sdl);
  REQUIRE(plain.code == 0);
  CHECK(none.out == plain.out);
  CHECK(none.err == plain.err);
  const auto stats = run_sdlc({"-", "-o", "-", "--emit=ply", "--stats"}, sdl);
  CHECK_THAT(stats.err, !Catch::Contains("fit:"));
}

TEST_CASE("interpolating fitting keeps every data point bit for bit and passes the checker", "[fit]") {
  for (const auto& shape : bench::analytic_shapes()) {
    INFO(shape.name << " " << shape.sections << " sections");
    const auto flat = compile(shape.sdl, {});
    for (int levels : {1, 2}) {
      const auto fit = compile(shape.sdl, {"--fit=interpolating", fmt::format("--fit-levels={}", levels)});
      CHECK(checks(fit.mesh));
      CHECK(fit.mesh.triangles.size() == flat.mesh.triangles.size() << (2 * levels));
      const auto have = positions(fit.mesh);
      std::size_t missing = 0;
      for (const Vec3& p : data_points(shape.sdl)) missing += !have.count({p.x, p.y, p.z});
      CHECK(missing == 0);
      CHECK_THAT(fit.run.err, Catch::Contains("data points stay where they are [fit-added-points]"));
      const std::size_t added = fit.mesh.positions.size() - flat.mesh.positions.size();
      CHECK_THAT(fit.run.err, Catch::Contains(fmt::format("added {} points", added)));
    }
  }
}

// The README's table: on every solid the fitted surface is at least 40%
// closer to the true surface, end caps included, and its volume error 30%
// smaller: where the solid closes beyond its end sections (sphere,
// ellipsoid, torus) the caps rise to domes; where its ends are cuts
// (cylinder, bent tube) they stay planar and true.
TEST_CASE("interpolating fitting is closer to the true surface and volume than the flat mesh", "[fit]") {
  for (const auto& shape : bench::analytic_shapes()) {
    INFO(shape.name << " " << shape.sections << " sections");
    const auto flat = compile(shape.sdl, {});
    const auto fit = compile(shape.sdl, {"--fit=interpolating"});
    CHECK(bench::mean_distance(fit.mesh, shape.distance) <= 0.6 * bench::mean_distance(flat.mesh, shape.distance));
    const double e0 = std::fabs(bench::mesh_volume(flat.mesh) - shape.volume);
    const double e1 = std::fabs(bench::mesh_volume(fit.mesh) - shape.volume);
    CHECK(e1 <= 0.7 * e0);
  }
}

TEST_CASE("caps where the solid closes rise to domes; caps at cuts stay planar", "[fit]") {
  // Sections at slab midpoints 2 apart: the sphere's poles lie 1 beyond the
  // end sections at z = -9 and 9; its last bands narrow toward them.
  const auto sphere = bench::sphere_shape(10, 96);
  const auto domed = compile(sphere.sdl, {"--fit=interpolating"});
  CHECK(checks(domed.mesh));
  CHECK_THAT(domed.run.err, Catch::Contains("2 of the 2 end caps close beyond their section") &&
                                Catch::Contains("[fit-domed-caps]"));
  double lo = INFINITY, hi = -INFINITY;
  for (const Vec3& p : domed.mesh.positions) lo = std::min(lo, p.z), hi = std::max(hi, p.z);
  CHECK(hi > 9.9);
  CHECK(hi <= 10);  // half a spacing at most
  CHECK(lo < -9.9);
  CHECK(lo >= -10);
  const auto creased = compile(sphere.sdl, {"--fit=interpolating", "--fit-caps=crease"});
  CHECK_THAT(creased.run.err, !Catch::Contains("[fit-domed-caps]"));
  hi = -INFINITY;
  for (const Vec3& p : creased.mesh.positions) hi = std::max(hi, p.z);
  CHECK(hi == 9);
  // A cylinder's and a bent tube's bands do not narrow toward their ends.
  for (const auto& shape : {bench::cylinder_shape(6, 64), bench::bent_tube_shape(8, 96)})
    for (const char* mode : {"--fit=interpolating", "--fit=approximating"}) {
      INFO(shape.name << " " << mode);
      CHECK_THAT(compile(shape.sdl, {mode}).run.err, !Catch::Contains("[fit-domed-caps]"));
    }
}

TEST_CASE("approximating fitting moves the data points, says so, and passes the checker", "[fit]") {
  for (const auto& shape : bench::analytic_shapes()) {
    INFO(shape.name);
    const auto fit = compile(shape.sdl, {"--fit=approximating"});
    CHECK(checks(fit.mesh));
    CHECK_THAT(fit.run.err, Catch::Contains("Loop subdivision approximates them) [fit-added-points]"));
    // Loop shrinks a convex solid toward the inside of its control mesh
    // (with planar caps; domes add the ends back).
    if (shape.name != "bent tube" && shape.name != "torus")
      CHECK(bench::mesh_volume(compile(shape.sdl, {"--fit=approximating", "--fit-caps=crease"}).mesh) <
            bench::mesh_volume(compile(shape.sdl, {}).mesh));
  }
}

TEST_CASE("creased cap rims keep the caps in their planes", "[fit]") {
  const auto shape = bench::cylinder_shape(6, 64);
  for (const char* mode : {"--fit=interpolating", "--fit=approximating"}) {
    INFO(mode);
    const auto fit = compile(shape.sdl, {mode});
    double lo = INFINITY, hi = -INFINITY;
    for (const Vec3& p : fit.mesh.positions) lo = std::min(lo, p.z), hi = std::max(hi, p.z);
    CHECK(lo == 0);
    CHECK(hi == 20);
    // The bottom cap: every triangle in the plane z = 0, together a disc of radius 5.
    double cap = 0;
    for (const Triangle& t : fit.mesh.triangles) {
      const Vec3 a = fit.mesh.positions[t[0]], b = fit.mesh.positions[t[1]], c = fit.mesh.positions[t[2]];
      if (a.z == 0 && b.z == 0 && c.z == 0) cap += 0.5 * norm(cross(b - a, c - a));
    }
    CHECK(cap == Approx(std::numbers::pi * 25).epsilon(0.01));
  }
}

TEST_CASE("--stats gives area and volume before and after fitting", "[fit]") {
  TempDir dir;
  const std::string in = dir.write("sphere.sdl", bench::sphere_shape(10, 48).sdl), out = (dir.path / "s.ply").string();
  const auto flat = run_sdlc({in, "-o", out, "--stats"});
  const auto fit = run_sdlc({in, "-o", out, "--stats", "--fit=interpolating"});
  REQUIRE(fit.code == 0);
  std::smatch m;
  const std::string flat_out = flat.out, fit_out = fit.out;
  REQUIRE(std::regex_search(flat_out, m, std::regex("geometry: area (\\S+), volume (\\S+)")));
  const std::string area = m[1].str(), volume = m[2].str();
  REQUIRE(std::regex_search(fit_out, m, std::regex("fit: area (\\S+) -> (\\S+) \\(\\S+\\), volume (\\S+) -> (\\S+) \\(")));
  CHECK(m[1].str() == area);
  CHECK(m[3].str() == volume);
  CHECK(std::stod(m[4].str()) > std::stod(volume));  // the bulge between sections comes back
  CHECK_THAT(fit_out, Catch::Contains("geometry: area " + m[2].str() + ", volume " + m[4].str()));
  CHECK_THAT(fit_out, Catch::Contains("mesh check: ok"));
}

TEST_CASE("fit-surface is a pass: listed, timed, verified, and a place to stop", "[fit]") {
  const std::string sdl = bench::sphere_shape(6, 24).sdl;
  CHECK_THAT(run_sdlc({"--list-passes"}).out, Catch::Contains("fit-surface"));
  const auto timed = run_sdlc({"-", "-o", "-", "--emit=ply", "--fit=interpolating", "--time-passes", "--verify-each"}, sdl);
  CHECK(timed.code == 0);
  CHECK_THAT(timed.err, Catch::Contains("  fit-surface "));
  const auto flat = run_sdlc({"-", "--emit=ir", "--fit=interpolating", "--stop-after=verify-mesh"}, sdl);
  const auto fitted = run_sdlc({"-", "--emit=ir", "--fit=interpolating", "--stop-after=fit-surface"}, sdl);
  CHECK_THAT(flat.out, Catch::Contains("added=0"));
  CHECK_THAT(fitted.out, !Catch::Contains("added=0"));
  CHECK(run_sdlc({"-", "-o", "-", "--fit=cubic"}, sdl).code == 2);
  CHECK(run_sdlc({"-", "-o", "-", "--fit-levels=0"}, sdl).code == 2);
}

TEST_CASE("where the fitted surface would cross itself, points go back toward the flat mesh", "[fit]") {
  // A C-shaped tube whose slit is 0.3 wide while its size jumps by 60%
  // from section to section: the bulge between sections closes the slit.
  std::string sdl;
  for (int k = 0; k < 6; ++k) {
    const double s = k % 2 ? 1.6 : 1.0, gap = 0.08;
    std::vector<Vec3> ring;
    for (int i = 0; i < 40; ++i) {
      const double a = gap + (2 * std::numbers::pi - 2 * gap) * i / 39;
      ring.push_back({4 * s * std::cos(a), 4 * s * std::sin(a), 3.0 * k});
    }
    for (int i = 0; i < 40; ++i) {
      const double a = 2 * std::numbers::pi - gap - (2 * std::numbers::pi - 2 * gap) * i / 39;
      ring.push_back({3.6 * s * std::cos(a), 3.6 * s * std::sin(a), 3.0 * k});
    }
    sdl += fmt::format("{{ SECTION S{} 1 {{ CONTOUR c {}\n", k, ring.size());
    for (const Vec3& p : ring) sdl += fmt::format("  {{ {} {} {} }}\n", p.x, p.y, p.z);
    sdl += "} }\n";
  }
  for (const char* mode : {"--fit=interpolating", "--fit=approximating"}) {
    INFO(mode);
    const auto fit = compile(sdl, {mode});
    CHECK_THAT(fit.run.err, Catch::Contains("moved back toward the flat mesh") && Catch::Contains("[fit-reduced]"));
    CHECK(checks(fit.mesh));
  }
  // Butterfly stencils across the long thin triangles of smooth caps cross
  // thousands of times: every crossing is settled each round, locally.
  const auto smooth = compile(bench::sphere_shape(10, 96).sdl, {"--fit=interpolating", "--fit-caps=smooth"});
  CHECK_THAT(smooth.run.err, Catch::Contains("moved back toward the flat mesh") && Catch::Contains("[fit-reduced]"));
  CHECK_THAT(smooth.run.err, !Catch::Contains("the fit is undone"));
  CHECK(checks(smooth.mesh));
}

TEST_CASE("--normals: unit vertex normals in PLY and OBJ, Loop's from the limit surface", "[fit]") {
  const auto shape = bench::sphere_shape(12, 64);
  TempDir dir;
  const std::string in = dir.write("s.sdl", shape.sdl);
  for (const char* mode : {"--fit=approximating", "--fit=interpolating", "--fit=none"}) {
    INFO(mode);
    const auto ply = run_sdlc({in, "-o", (dir.path / "s.ply").string(), "--ply-encoding=ascii", "--normals", mode});
    REQUIRE(ply.code == 0);
    const std::string text = test::read_file((dir.path / "s.ply").string());
    CHECK_THAT(text, Catch::Contains("property double nx\nproperty double ny\nproperty double nz\n"));
    std::istringstream body(text.substr(text.find("end_header\n") + 11));
    std::string error;
    const auto mesh = read_ply(text, error);
    REQUIRE(mesh);
    // Away from the creased caps a sphere's normal is its radius.
    double worst = 1;
    for (std::size_t v = 0; v < mesh->positions.size(); ++v) {
      double x, y, z, nx, ny, nz;
      body >> x >> y >> z >> nx >> ny >> nz;
      REQUIRE(body);
      const Vec3 n{nx, ny, nz}, p{x, y, z};
      CHECK(norm(n) == Approx(1).epsilon(1e-9));
      if (std::fabs(p.z) < 7) worst = std::min(worst, dot(n, normalized(p)));
    }
    CHECK(worst > (mode == std::string("--fit=approximating") ? 0.99 : 0.98));
    const auto obj = run_sdlc({in, "-o", (dir.path / "s.obj").string(), "--normals", mode});
    REQUIRE(obj.code == 0);
    const std::string o = test::read_file((dir.path / "s.obj").string());
    CHECK_THAT(o, Catch::Contains("\nvn ") && Catch::Contains("//"));
  }
}

// The shipped real data compiles with both fitting modes into checked
// meshes (the small RT structures and the bunny; BODY's 1.5 M fitted
// triangles take seconds of checking and are left to bench runs).
TEST_CASE("real contours compile with --fit into checked meshes", "[fit][realdata]") {
  const auto rt_path = test::realdata("RS.1.2.246.352.71.4.2088656855.2404649.20110920153449.dcm");
  const auto bunny_path = test::realdata("bezier_bunny/bezier_bunny.ser");
  if (!rt_path || !bunny_path) return;
  const std::string rt = *rt_path, bunny = *bunny_path;
  TempDir dir;
  const std::string out = (dir.path / "mesh.ply").string();
  for (const char* mode : {"--fit=interpolating", "--fit=approximating"})
    for (const auto& [path, roi] : std::vector<std::pair<std::string, std::string>>{
             {rt, "PTV"}, {rt, "Rectum"}, {bunny, "BezierBunny"}}) {
      INFO(mode << " " << roi);
      const auto r = run_sdlc({path, "--roi", roi, "--infer=auto", mode, "--fit-levels=1", "-o", out, "--stats"});
      CHECK(r.code == 0);
      CHECK_THAT(r.out, Catch::Contains("mesh check: ok") && Catch::Contains("fit: area"));
      CHECK_THAT(r.err, Catch::Contains("[fit-added-points]"));
    }
}

// At a branching the saddle between the branches is free to leave the
// sections: near the crotch the interpolating surface is closer to the
// true union of capsules (two-sided Hausdorff distance) than the flat web.
TEST_CASE("at a branching the fitted saddle is closer to the true surface than the flat mesh", "[fit][branch]") {
  for (const auto& shape : bench::branch_shapes()) {
    INFO(shape.name);
    const std::string sdl = shape.sdl();
    const auto flat = compile(sdl, {"--infer=auto", "--auto-bridges"});
    const auto fit = compile(sdl, {"--infer=auto", "--auto-bridges", "--fit=interpolating"});
    CHECK(checks(fit.mesh));
    CHECK(bench::junction_hausdorff(fit.mesh, shape) < bench::junction_hausdorff(flat.mesh, shape));
  }
}
