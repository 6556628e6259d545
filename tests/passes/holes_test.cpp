// Holes, islands and non-parallel sections, compiled by the real driver: the
// mesh the compiler writes passes the checker with the genus and number of
// components the shape has, and volumes match the geometry; the same stacks
// tilted or re-sliced on non-parallel planes keep their topology.
#include <catch2/catch.hpp>

#include <cmath>
#include <fmt/format.h>
#include <functional>
#include <numbers>

#include "runtime/mesh/mesh_check.hpp"
#include "runtime/mesh/mesh_io.hpp"
#include "runtime/geometry/triangulate.hpp"
#include "support.hpp"

using namespace sdl;

namespace {

struct Ring {
  std::string name;
  std::vector<Vec2> points;
  std::string extra;  // e.g. a bridge
};
using Place = std::function<Vec3(Vec2, std::size_t)>;  // in-plane point, section -> 3D

std::vector<Vec2> circle(std::size_t n, double r, Vec2 c = {}, double a = 0) {
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    out.push_back({c.x + (a > 0 ? a : r) * std::cos(t), c.y + r * std::sin(t)});
  }
  return out;
}

double area(const std::vector<Vec2>& r) {
  double a = 0;
  for (std::size_t i = 0; i < r.size(); ++i) a += r[i].x * r[(i + 1) % r.size()].y - r[(i + 1) % r.size()].x * r[i].y;
  return a / 2;
}

Vec3 flat(Vec2 p, std::size_t k) { return {p.x, p.y, static_cast<double>(k)}; }

// The whole stack turned 25 degrees about the x axis (parallel planes).
Vec3 tilted(Vec2 p, std::size_t k) {
  const double c = std::cos(0.436), s = std::sin(0.436), z = static_cast<double>(k);
  return {p.x, c * p.y - s * z, s * p.y + c * z};
}

// Oblique re-slicing: section k's plane turned by k / 30 rad about the line
// y = -30, z = 0, outside the contours (spacing 1 at y = 0).
Vec3 fanned(Vec2 p, std::size_t k) {
  const double t = static_cast<double>(k) / 30.0;
  return {p.x, (30 + p.y) * std::cos(t) - 30, (30 + p.y) * std::sin(t)};
}

std::string to_sdl(const std::vector<std::vector<Ring>>& sections, const Place& place) {
  std::string out;
  for (std::size_t k = 0; k < sections.size(); ++k) {
    out += fmt::format("{{ SECTION S{} {}\n", k, sections[k].size());
    for (const Ring& r : sections[k]) {
      out += fmt::format("  {{ CONTOUR {} {}\n", r.name, r.points.size());
      for (Vec2 p : r.points) {
        const Vec3 q = place(p, k);
        out += fmt::format("    {{ {} {} {} }}\n", q.x, q.y, q.z);
      }
      out += r.extra + "  }\n";
    }
    out += "}\n";
  }
  return out;
}

MeshReport compile(const std::string& sdl, std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"-", "-o", "-", "--emit=ply", "-Wno-nested-contour"};
  args.insert(args.end(), extra.begin(), extra.end());
  const RunResult r = run_sdlc(args, sdl);
  INFO(r.err);
  REQUIRE(r.code == 0);
  std::string error;
  auto mesh = read_ply(r.out, error);
  INFO(error);
  REQUIRE(mesh);
  MeshReport rep = check_mesh(*mesh);
  INFO(format_report(rep));
  CHECK(rep.ok());
  return rep;
}

std::vector<std::vector<Ring>> annuli(std::size_t sections, std::size_t n, double R, double r) {
  return std::vector<std::vector<Ring>>(sections, {{"wall", circle(n, R), ""}, {"bore", circle(n, r), ""}});
}

std::vector<std::vector<Ring>> cell() {
  std::vector<std::vector<Ring>> s(7);
  for (std::size_t k = 0; k < 7; ++k) {
    s[k].push_back({"membrane", circle(24, 4), ""});
    if (k >= 1 && k <= 5) s[k].push_back({"cytoplasm", circle(24, 3.6), ""});
    if (k >= 2 && k <= 4) {
      s[k].push_back({"nucleus", circle(12, 1, {-1.6, 0}), ""});
      s[k].push_back({"vacuole", circle(10, 0.8, {1.6, 0.4}), ""});
    }
  }
  return s;
}

// Airways (holes) that appear and vanish in an elliptical outline.
std::vector<std::vector<Ring>> lung() {
  struct Airway {
    const char* name;
    Vec2 c;
    double r;
    std::size_t first, last;
  };
  const Airway airways[] = {{"a", {-1.5, 0}, 0.5, 1, 3}, {"b", {1.2, 1}, 0.6, 2, 6},
                            {"c", {1, -1.4}, 0.4, 4, 5}, {"d", {-0.6, 1.8}, 0.3, 5, 6}};
  std::vector<std::vector<Ring>> s(8);
  for (std::size_t k = 0; k < 8; ++k) {
    s[k].push_back({"lung", circle(32, 3.2, {}, 4), ""});
    for (const auto& a : airways)
      if (k >= a.first && k <= a.last) s[k].push_back({a.name, circle(10, a.r + 0.05 * double(k - a.first), a.c), ""});
  }
  return s;
}

}  // namespace

TEST_CASE("a finely sampled hollow cylinder has the volume of outer minus inner, genus 1", "[holes]") {
  const double R = 2, r = 1, height = 4;
  const auto rep = compile(to_sdl(annuli(5, 256, R, r), flat));
  CHECK(rep.components == 1);
  CHECK(rep.genus == 1);
  const double exact = std::numbers::pi * (R * R - r * r) * height;
  CHECK(std::abs(rep.volume - exact) < 0.005 * exact);
  // Identical rings stack into prisms: the polygon areas give it to rounding.
  const double polygons = (area(circle(256, R)) - area(circle(256, r))) * height;
  CHECK(rep.volume == Approx(polygons).epsilon(1e-9));
}

TEST_CASE("hollow cylinders at extreme scales and on tilted or fanned planes stay genus 1", "[holes]") {
  for (double scale : {1e-6, 1e6}) {
    auto s = annuli(4, 24, 2, 1);
    const auto rep = compile(to_sdl(s, [&](Vec2 p, std::size_t k) { return scale * flat(p, k); }));
    CHECK(rep.genus == 1);
    CHECK(rep.volume > 0);
  }
  for (const Place& place : {Place(tilted), Place(fanned)}) {
    const auto rep = compile(to_sdl(annuli(5, 24, 2, 1), place));
    CHECK(rep.components == 1);
    CHECK(rep.genus == 1);
  }
  // A rigid turn keeps the volume.
  CHECK(compile(to_sdl(annuli(5, 24, 2, 1), tilted)).volume ==
        Approx(compile(to_sdl(annuli(5, 24, 2, 1), flat)).volume).epsilon(1e-9));
}

TEST_CASE("an open cup: a floor disc, then annuli; the cavity is capped above the floor and open at the rim",
          "[holes]") {
  auto s = annuli(4, 48, 2, 1.2);
  s[0].pop_back();  // the floor: no bore
  const auto rep = compile(to_sdl(s, flat));
  CHECK(rep.components == 1);
  CHECK(rep.genus == 0);
  CHECK(rep.boundary_edges == 0);
  CHECK(rep.volume == Approx(area(circle(48, 2)) * 3 - area(circle(48, 1.2)) * 2).epsilon(1e-9));
}

TEST_CASE("a flat torus (annuli of a sliced torus) has genus 1", "[holes]") {
  std::vector<std::vector<Ring>> s;
  for (double z : {-0.8, -0.4, 0.0, 0.4, 0.8}) {
    const double h = std::sqrt(1 - z * z);
    s.push_back({{"ring", circle(32, 3 + h), ""}, {"middle", circle(24, 3 - h), ""}});
  }
  for (const Place& place : {Place(flat), Place(tilted), Place(fanned)}) {
    const auto rep = compile(to_sdl(s, place));
    CHECK(rep.components == 1);
    CHECK(rep.genus == 1);
  }
}

TEST_CASE("islands in a hole are solids of their own", "[holes]") {
  for (const Place& place : {Place(flat), Place(tilted), Place(fanned)}) {
    const auto rep = compile(to_sdl(cell(), place));
    // The membrane's outside and inside walls, and the two organelles.
    CHECK(rep.components == 4);
    CHECK(rep.genus == 0);
    std::size_t negative = 0;
    for (const auto& c : rep.component_stats) negative += c.volume < 0;
    CHECK(negative == 1);  // only the cavity wall faces inward
  }
  const auto rep = compile(to_sdl(cell(), flat));
  const double organelles = (area(circle(12, 1)) + area(circle(10, 0.8))) * 2;
  const double shell = area(circle(24, 4)) * 6 - area(circle(24, 3.6)) * 4;
  CHECK(rep.volume == Approx(shell + organelles).epsilon(1e-9));
}

TEST_CASE("airways that appear and vanish are closed cavities, on any slicing", "[holes]") {
  for (const Place& place : {Place(flat), Place(tilted), Place(fanned)}) {
    const auto rep = compile(to_sdl(lung(), place));
    CHECK(rep.components == 5);
    CHECK(rep.genus == 0);
  }
}

TEST_CASE("with --infer, holes link only to holes", "[holes]") {
  // Names differ in every section; overlap or the spanning tree must find the bore.
  auto s = annuli(5, 24, 2, 1);
  for (std::size_t k = 0; k < s.size(); ++k) {
    s[k][0].name = fmt::format("w{}", k);
    s[k][1].name = fmt::format("b{}", k);
  }
  for (const char* method : {"--infer=overlap", "--infer=mst", "--infer=auto"}) {
    INFO(method);
    const auto rep = compile(to_sdl(s, flat), {method});
    CHECK(rep.genus == 1);
  }
}

TEST_CASE("a hole that splits in two is tiled as a composite of holes", "[holes]") {
  std::vector<std::vector<Ring>> s(4);
  for (std::size_t k = 0; k < 4; ++k) {
    s[k].push_back({"block", circle(28, 4, {}, 5), ""});
    if (k <= 1) {
      s[k].push_back({"duct", circle(16, 1.2, {}, 2.4), ""});
    } else {
      s[k].push_back({"duct", circle(10, 0.8, {-1.6, 0}), k == 2 ? "    { ADJPREV { branch } }\n" : ""});
      s[k].push_back({"branch", circle(10, 0.8, {1.6, 0}), ""});
    }
  }
  CHECK(compile(to_sdl(s, flat)).genus == 2);
  CHECK(compile(to_sdl(s, fanned)).genus == 2);
  // Without the bridge the branch is a hole of its own, open at the top only.
  s[2][1].extra.clear();
  CHECK(compile(to_sdl(s, flat)).genus == 1);
}

TEST_CASE("a hole that would open to the outside is not implemented, and says so", "[holes]") {
  auto s = annuli(3, 24, 2, 1);
  s[2] = {{"wall", circle(24, 2), ""}, {"bore", circle(16, 1, {5, 0}), ""}};
  const RunResult r = run_sdlc({"-", "--emit=none", "-Wno-nested-contour"}, to_sdl(s, flat));
  CHECK(r.code == 1);
  CHECK(r.err.find("S1/bore is a hole but S2/bore is not") != std::string::npos);
  CHECK(r.err.find("[not-implemented]") != std::string::npos);
}

TEST_CASE("the nested-contour warning says what becomes of a hole and of an island", "[holes]") {
  const RunResult r = run_sdlc({"lint", "-"}, to_sdl(cell(), flat));
  CHECK(r.code == 0);
  CHECK(r.err.find("contour S1/cytoplasm is a hole of S1/membrane: tiled with the holes of neighbouring sections "
                   "and capped where it ends") != std::string::npos);
  CHECK(r.err.find("contour S2/nucleus is an island in hole S2/cytoplasm: a separate solid") != std::string::npos);
  // One warning per nested contour, not one per enclosing contour.
  CHECK(r.err.find("S2/nucleus is a hole") == std::string::npos);
}

TEST_CASE("a polygon with holes is triangulated from its own points, keyhole bridges and all", "[holes]") {
  // A square with three square holes, one touching nothing but close to another.
  std::vector<Vec2> pts{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  std::vector<std::uint32_t> outer{0, 1, 2, 3};
  std::vector<std::vector<std::uint32_t>> holes;
  double hole_area = 0;
  for (Vec2 c : {Vec2{3, 3}, Vec2{7, 3}, Vec2{5, 7.5}}) {
    holes.emplace_back();
    for (Vec2 d : {Vec2{-1, -1}, Vec2{1, -1}, Vec2{1, 1}, Vec2{-1, 1}}) {
      holes.back().push_back(static_cast<std::uint32_t>(pts.size()));
      pts.push_back({c.x + d.x, c.y + d.y});
    }
    hole_area += 4;
  }
  auto tris = triangulate_polygon_with_holes(pts, outer, holes);
  REQUIRE(tris.size() == pts.size() + 2 * holes.size() - 2);
  double sum = 0;
  for (const auto& t : tris) {
    const double a = cross(pts[t[1]] - pts[t[0]], pts[t[2]] - pts[t[0]]) / 2;
    CHECK(a > 0);
    sum += a;
  }
  CHECK(sum == Approx(100 - hole_area));
  // Every outer and hole edge is in exactly one triangle; the flips keep that.
  improve_by_flips(pts, tris);
  CHECK(tris.size() == pts.size() + 2 * holes.size() - 2);
}

TEST_CASE("an island may rise out of its hole; a hole may not change the contour it lies in", "[holes]") {
  // A cup with a post standing on its floor and rising above the rim: where
  // the cavity begins the post's foot is the floor itself, so one solid.
  auto s = annuli(4, 24, 3, 2);
  s[0].pop_back();
  for (std::size_t k = 1; k < 4; ++k) s[k].push_back({"post", circle(12, 0.5), ""});
  s.push_back({{"post", circle(12, 0.5), ""}});
  const auto rep = compile(to_sdl(s, flat));
  CHECK(rep.components == 1);
  CHECK(rep.genus == 0);
  CHECK(rep.volume == Approx(area(circle(24, 3)) * 3 - area(circle(24, 2)) * 2 + area(circle(12, 0.5)) * 3)
                          .epsilon(1e-9));

  // The bore goes on from S1 to S2, but its wall ends and another begins.
  auto t = annuli(3, 24, 2, 1);
  t[2][0].name = "other";
  const RunResult r = run_sdlc({"-", "--emit=none", "-Wno-nested-contour"}, to_sdl(t, flat));
  CHECK(r.code == 1);
  CHECK(r.err.find("S1/bore and S2/bore are tiled to each other, but the contours around them are not") !=
        std::string::npos);
}

TEST_CASE("--infer keeps islands out of the material around their hole", "[holes]") {
  for (const char* method : {"--infer=overlap", "--infer=mst", "--infer=cylinders", "--infer=auto"}) {
    INFO(method);
    const auto rep = compile(to_sdl(cell(), flat), {method});
    CHECK(rep.components == 4);
    CHECK(rep.genus == 0);
  }
}

namespace {

// A block with a hole near its edge, beside a second block; in S2 the second
// block has grown over the first block's edge (overlapping it under 10%, so
// no method joins them) and the hole goes on inside it. Under inference the
// first block ends in S1 and the second goes on: the holes are not tiled to
// each other but end in their own sections.
std::vector<std::vector<Ring>> hole_outlives_its_block(const char* upper_hole) {
  auto rect = [](double x0, double y0, double x1, double y1) {
    return std::vector<Vec2>{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  };
  const std::vector<Vec2> grown{{-30, 0}, {-1, 0}, {-1, 3.5}, {3, 3.5}, {3, 6.5}, {-1, 6.5}, {-1, 10}, {-30, 10}};
  std::vector<std::vector<Ring>> s(4);
  for (std::size_t k = 0; k < 2; ++k)
    s[k] = {{"block", rect(0, 0, 10, 10), ""}, {"hole", rect(0.5, 4, 2.5, 6), ""}, {"other", rect(-30, 0, -1, 10), ""}};
  for (std::size_t k = 2; k < 4; ++k) s[k] = {{"grown", grown, ""}, {upper_hole, rect(0.5, 4, 2.5, 6), ""}};
  return s;
}

}  // namespace

TEST_CASE("under --infer a hole whose contour ends there is not tiled on into another contour", "[holes][infer]") {
  const std::string sdl = to_sdl(hole_outlives_its_block("hole2"), flat);
  for (const char* method : {"--infer=overlap", "--infer=mst", "--infer=auto"}) {
    INFO(method);
    const RunResult r = run_sdlc({"-", "--emit=none", method}, sdl);
    CHECK(r.code == 0);
    CHECK_THAT(r.err, Catch::Contains("left out the link from hole S1/hole to hole S2/hole2: the contours around "
                                      "them (S1/block and S2/grown) are not linked to each other") &&
                          Catch::Contains("[infer-hole-link]"));
    // The holes end where they are; no "missing trace" about them.
    CHECK_THAT(r.err, !Catch::Contains("[infer-gap]"));
    const auto rep = compile(sdl, {method});
    REQUIRE(rep.component_stats.size() == 2);
    // The block: a slab with the hole through it; the other block grows into
    // the grown one, whose hole is a blind hole from its top down to S2.
    CHECK(rep.component_stats[0].genus == 1);
    CHECK(rep.component_stats[0].volume == Approx(100 - 4));
    CHECK(rep.component_stats[1].genus == 0);
  }
  // sdlc infer writes the decision: the upper hole has a name of its own.
  const RunResult annotated = run_sdlc({"infer", "-"}, sdl);
  REQUIRE(annotated.code == 0);
  CHECK_THAT(annotated.out, Catch::Contains("not from hole S1/"));
  compile(annotated.out);
}

TEST_CASE("by name the hole that goes on into another contour is still refused", "[holes]") {
  // The author named the link; the compiler does not drop it.
  const RunResult r =
      run_sdlc({"-", "--emit=none", "-Wno-nested-contour"}, to_sdl(hole_outlives_its_block("hole"), flat));
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("S1/hole and S2/hole are tiled to each other, but the contours around them are "
                                    "not") &&
                        Catch::Contains("[not-implemented]"));
  CHECK_THAT(r.err, !Catch::Contains("[infer-hole-link]"));
}
