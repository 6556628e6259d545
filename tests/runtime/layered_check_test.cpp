#include "runtime/mesh/layered_check.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <map>
#include <fmt/format.h>
#include <random>
#include <string>
#include <vector>

#include "runtime/mesh/mesh_check.hpp"
#include "runtime/mesh/mesh_io.hpp"
#include "runtime/mesh/subdivision.hpp"
#include "runtime/tiling/tiling.hpp"
#include "runtime/geometry/tri_intersect.hpp"
#include "tests/runtime/mesh_test_shapes.hpp"
#include "tests/support.hpp"
#include "tests/support_branching.hpp"
#include "tests/support_pipeline.hpp"
#include "tests/support_random_stacks.hpp"

using namespace sdl;

namespace {

std::size_t crossings(const Mesh& m) {
  MeshCheckOptions o;
  o.require_closed = false;
  o.allow_unused_vertices = true;
  o.allow_added_vertices = true;
  o.threads = 1;
  return check_mesh(m, o).self_intersections;
}

// The soundness property on one mesh: a proof means the checker finds nothing.
// Returns whether it proved.
bool sound(const Mesh& m, unsigned threads = 1) {
  const bool proven = proven_free_of_self_intersections(m, threads);
  REQUIRE(proven == proven_free_of_self_intersections(m, threads == 1 ? 3 : 1));  // same for any thread count
  if (proven) {
    const std::size_t n = crossings(m);
    INFO(fmt::format("proven, but check_mesh finds {} pairs", n));
    REQUIRE(n == 0);
  }
  return proven;
}

// A tube: one ring per section, level s at z = z0 + s * dz; tiled with
// tile_contours (or a random walk when `rng` is given), optional fan caps.
struct TubeSpec {
  std::vector<std::vector<Vec2>> rings;
  double z0 = 0, dz = 1;
  bool caps = true;
  bool random_walk = false;
  TilingOptions tiling;
  const Vec2* centre = nullptr;  // caps fan from here (rings star-shaped around it), else from point 0
};

TubeSpec spec(std::vector<std::vector<Vec2>> rings, bool caps = true) {
  TubeSpec s;
  s.rings = std::move(rings);
  s.caps = caps;
  return s;
}

void add_tube(Mesh& mesh, const TubeSpec& spec, std::mt19937* rng = nullptr) {
  std::vector<std::vector<std::uint32_t>> ids;
  std::vector<std::vector<Vec3>> rings3;
  for (std::size_t s = 0; s < spec.rings.size(); ++s) {
    std::vector<std::uint32_t> r;
    std::vector<Vec3> r3;
    for (std::size_t i = 0; i < spec.rings[s].size(); ++i) {
      const Vec3 p{spec.rings[s][i].x, spec.rings[s][i].y, spec.z0 + spec.dz * static_cast<double>(s)};
      r.push_back(mesh.add_vertex(p, {static_cast<std::uint32_t>(s), 0, static_cast<std::uint32_t>(i)}));
      r3.push_back(p);
    }
    ids.push_back(r);
    rings3.push_back(r3);
  }
  for (std::size_t s = 0; s + 1 < ids.size(); ++s) {
    const auto &P = ids[s], &Q = ids[s + 1];
    const std::uint32_t m = static_cast<std::uint32_t>(P.size()), n = static_cast<std::uint32_t>(Q.size());
    auto global = [&](std::uint32_t l) { return l < m ? P[l] : Q[l - m]; };
    std::vector<Triangle> local;
    if (spec.random_walk && rng) {
      std::vector<int> steps(m, 1);
      steps.resize(m + n, 0);
      std::shuffle(steps.begin(), steps.end(), *rng);
      std::uint32_t i = (*rng)() % m, j = (*rng)() % n;
      for (int a : steps) {
        if (a) local.push_back({i, (i + 1) % m, m + j}), i = (i + 1) % m;
        else local.push_back({i, m + (j + 1) % n, m + j}), j = (j + 1) % n;
      }
    } else {
      local = tile_contours(rings3[s], rings3[s + 1], spec.tiling).triangles;
    }
    for (const Triangle& t : local) mesh.add_triangle({global(t[0]), global(t[1]), global(t[2])}, {});
  }
  if (spec.caps && spec.centre && !ids.empty()) {
    const auto &lo = ids.front(), &hi = ids.back();
    const Vec2 c = *spec.centre;
    const std::uint32_t cl = mesh.add_vertex({c.x, c.y, spec.z0}, {});
    const std::uint32_t ch = mesh.add_vertex({c.x, c.y, spec.z0 + spec.dz * static_cast<double>(ids.size() - 1)}, {});
    for (std::size_t i = 0; i < lo.size(); ++i) mesh.add_triangle({cl, lo[(i + 1) % lo.size()], lo[i]}, {});
    for (std::size_t i = 0; i < hi.size(); ++i) mesh.add_triangle({ch, hi[i], hi[(i + 1) % hi.size()]}, {});
  } else if (spec.caps && !ids.empty()) {
    const auto &lo = ids.front(), &hi = ids.back();
    for (std::uint32_t i = 1; i + 1 < lo.size(); ++i) mesh.add_triangle({lo[0], lo[i + 1], lo[i]}, {});
    for (std::uint32_t i = 1; i + 1 < hi.size(); ++i) mesh.add_triangle({hi[0], hi[i], hi[i + 1]}, {});
  }
}

std::vector<Vec2> circle(std::size_t n, double r, Vec2 c = {}, double phase = 0, bool clockwise = false) {
  const double pi = std::acos(-1.0);
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = phase + 2 * pi * static_cast<double>(i) / static_cast<double>(n);
    out.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
  }
  if (clockwise) std::reverse(out.begin(), out.end());
  return out;
}

// A random ring around c: sorted random angles, radii in [r/2, r], rounded
// to multiples of `grid` when grid > 0 (so coincidences and exact zeros happen).
// With `even`, angles are jittered from evenly spaced (gaps below pi: c is inside).
std::vector<Vec2> random_ring(std::mt19937& rng, Vec2 c, double r, double grid, bool clockwise, bool even = false) {
  std::uniform_int_distribution<int> count(even ? 4 : 3, 9);
  std::uniform_real_distribution<double> unit(0, 1);
  const double pi = std::acos(-1.0);
  std::vector<double> angles(static_cast<std::size_t>(count(rng)));
  for (std::size_t i = 0; i < angles.size(); ++i)
    angles[i] = even ? 2 * pi * (static_cast<double>(i) + 0.8 * unit(rng)) / static_cast<double>(angles.size())
                     : 2 * pi * unit(rng);
  std::sort(angles.begin(), angles.end());
  std::vector<Vec2> out;
  for (double a : angles) {
    const double rr = r * (0.5 + 0.5 * unit(rng));
    Vec2 p{c.x + rr * std::cos(a), c.y + rr * std::sin(a)};
    if (grid > 0) p = {grid * std::round(p.x / grid), grid * std::round(p.y / grid)};
    out.push_back(p);
  }
  if (clockwise) std::reverse(out.begin(), out.end());
  return out;
}

// The checker's report with the layered proof and with the pair search
// alone must agree (pairs, counts, everything printed). Returns what the
// proof left open: 0 when it proved the mesh, the open triangles otherwise.
std::size_t same_verdicts(const Mesh& m, unsigned threads = 1) {
  MeshCheckOptions with, without;
  with.allow_added_vertices = without.allow_added_vertices = true;
  with.allow_unused_vertices = without.allow_unused_vertices = true;
  with.threads = without.threads = threads;
  without.layered_proof = false;
  const MeshReport a = check_mesh(m, with), b = check_mesh(m, without);
  REQUIRE(a.self_intersections == b.self_intersections);
  REQUIRE(a.intersecting_pairs == b.intersecting_pairs);
  REQUIRE(format_report(a) == format_report(b));
  return a.self_intersections_proven_layered ? 0 : a.self_intersections_searched;
}

// Every improperly meeting pair has both triangles open (brute force over all
// pairs, for small meshes of any topology).
void open_covers_every_crossing(const Mesh& m, unsigned threads = 1) {
  const LayeredProof proof = layered_proof(m, threads);
  const LayeredProof again = layered_proof(m, threads == 1 ? 2 : 1);
  REQUIRE(proof.everything_open == again.everything_open);
  REQUIRE(proof.open == again.open);  // the same for any thread count
  if (proof.everything_open) return;
  REQUIRE(std::is_sorted(proof.open.begin(), proof.open.end()));
  std::vector<std::uint8_t> open(m.triangles.size(), 0);
  for (std::uint32_t t : proof.open) open[t] = 1;
  const auto& pos = m.positions;
  auto pts = [&](const Triangle& t) { return detail::TrianglePoints{pos[t[0]], pos[t[1]], pos[t[2]]}; };
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    if (open[i] || detail::is_collinear(pts(m.triangles[i]))) continue;
    for (std::size_t j = 0; j < m.triangles.size(); ++j) {
      if (j == i || detail::is_collinear(pts(m.triangles[j]))) continue;
      INFO("closed triangle " << i << " meets " << j << " improperly");
      REQUIRE_FALSE(detail::triangles_intersect_improperly(pts(m.triangles[i]), m.triangles[i],
                                                           pts(m.triangles[j]), m.triangles[j]));
    }
  }
}

Mesh compile_mesh(const std::string& text, bool& ok) {
  CompileOptions options;
  options.threads = 1;
  auto c = test::compile_in_process(text, options);
  ok = c.ok && !c.unit.stack.mesh.triangles.empty();
  return ok ? compact_mesh(c.unit.stack.mesh) : Mesh{};
}

Mesh compile_ply(const std::string& sdl_path, const TempDir& dir, bool& ok) {
  const std::string out = (dir.path / "out.ply").string();
  std::filesystem::remove(out);
  ok = false;
  const RunResult r = run_sdlc({sdl_path, "-o", out});
  if (r.code != 0 || !std::filesystem::exists(out)) return {};
  std::string error;
  auto mesh = read_ply(test::read_file(out), error);
  if (!mesh) return {};
  ok = true;
  return *mesh;
}

}  // namespace

TEST_CASE("layered proof: prisms and cylinders are proven", "[layered_check]") {
  for (std::uint32_t n : {3u, 4u, 7u, 32u})
    for (std::uint32_t k : {2u, 3u, 10u}) {
      INFO(n << " x " << k);
      CHECK(sound(test::prism(n, k)));
      CHECK(sound(test::prism(n, k), 2));
    }
  // Along x instead of z.
  Mesh m = test::prism(12, 5);
  for (Vec3& p : m.positions) p = {p.z, p.x, p.y};
  CHECK(sound(m));
}

TEST_CASE("layered proof: gives up on non-layered and crossing meshes", "[layered_check]") {
  CHECK_FALSE(sound(test::tetrahedron()));  // a level with one vertex
  CHECK_FALSE(sound(test::torus(12, 8)));    // triangles span non-adjacent levels on every axis
  CHECK(sound(test::cube()));                // two squares, their band and caps
  Mesh empty;
  CHECK_FALSE(sound(empty));
  Mesh bad = test::cube();
  bad.triangles[0][0] = 99;  // out of range: no crash, no proof
  CHECK_FALSE(proven_free_of_self_intersections(bad, 1));
}

TEST_CASE("layered proof: two cylinders", "[layered_check]") {
  Mesh apart;
  add_tube(apart, spec({circle(16, 1), circle(16, 1), circle(16, 1)}));
  add_tube(apart, spec({circle(16, 1, {3, 0}), circle(16, 1, {3, 0}), circle(16, 1, {3, 0})}));
  CHECK(sound(apart));
  Mesh crossing;
  add_tube(crossing, spec({circle(16, 1), circle(16, 1), circle(16, 1)}));
  add_tube(crossing, spec({circle(16, 1, {1.5, 0}), circle(16, 1, {1.5, 0}), circle(16, 1, {1.5, 0})}));
  CHECK(crossings(crossing) > 0);
  CHECK_FALSE(sound(crossing));
  // Bands crossing inside a slab only (rings apart on both planes).
  Mesh slanted;
  add_tube(slanted, spec({circle(8, 1, {0, 0}), circle(8, 1, {3, 0})}, false));
  add_tube(slanted, spec({circle(8, 1, {3, 0.2}), circle(8, 1, {0, 0.2})}, false));
  CHECK(crossings(slanted) > 0);
  CHECK_FALSE(sound(slanted));
}

TEST_CASE("layered proof: nested hole band", "[layered_check]") {
  Mesh m;
  TubeSpec outer = spec({circle(24, 2), circle(24, 2.2), circle(24, 2)});
  outer.caps = false;
  TubeSpec inner = spec({circle(12, 1, {}, 0, true), circle(12, 0.8, {}, 0.3, true), circle(12, 1, {}, 0, true)});
  inner.caps = false;
  add_tube(m, outer);
  add_tube(m, inner);
  CHECK(sound(m));
  Mesh touching;
  TubeSpec big_inner = spec({circle(12, 1, {}, 0, true), circle(12, 2.5, {}, 0.3, true), circle(12, 1, {}, 0, true)});
  big_inner.caps = false;
  add_tube(touching, outer);
  add_tube(touching, big_inner);
  CHECK(crossings(touching) > 0);
  CHECK_FALSE(sound(touching));
}

TEST_CASE("layered proof: a vertex on another tube's edge, and coincident vertices", "[layered_check]") {
  // Squares; the second's corner lies on the first's edge x = 1.
  const std::vector<Vec2> a{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, b{{1, 0.5}, {2, 0}, {2, 1}};
  Mesh m;
  add_tube(m, spec({a, a}));
  add_tube(m, spec({b, b}));
  CHECK(crossings(m) > 0);
  CHECK_FALSE(sound(m));
  const std::vector<Vec2> c{{1, 1}, {2, 1}, {2, 2}, {1, 2}};  // shares corner (1, 1) by position
  Mesh n;
  add_tube(n, spec({a, a}));
  add_tube(n, spec({c, c}));
  CHECK(crossings(n) > 0);
  CHECK_FALSE(sound(n));
}

TEST_CASE("layered proof: soundness on random layered meshes", "[layered_check]") {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> unit(0, 1);
  std::size_t proven = 0, crossing = 0, wild_proven = 0, near_proven = 0, total = 4000;
  for (std::size_t iter = 0; iter < total; ++iter) {
    Mesh mesh;
    const int tubes = 1 + static_cast<int>(rng() % 3);
    if (iter % 4 == 2) {
      // Near: integer rectangles (some with edge midpoints) a unit apart,
      // touching or overlapping, so exact zeros decide.
      std::vector<Vec2> centres;
      centres.reserve(4);  // pointers into it stay valid
      for (int t = 0; t < tubes; ++t) {
        TubeSpec ts;
        const double x0 = static_cast<double>(rng() % 5), y0 = static_cast<double>(rng() % 3);
        const double w = 1 + static_cast<double>(rng() % 3), h = 1 + static_cast<double>(rng() % 3);
        const std::size_t sections = 2 + rng() % 2;
        const bool mids = rng() % 2;
        for (std::size_t s = 0; s < sections; ++s) {
          const double dx = rng() % 4 == 0 ? 1 : 0;
          std::vector<Vec2> ring{{x0 + dx, y0}, {x0 + dx + w, y0}, {x0 + dx + w, y0 + h}, {x0 + dx, y0 + h}};
          if (mids) ring.insert(ring.begin() + 1, {x0 + dx + w / 2, y0});
          ts.rings.push_back(ring);
        }
        ts.z0 = static_cast<double>(rng() % 2);
        centres.push_back({x0 + w / 2, y0 + h / 2});
        ts.caps = rng() % 2;
        ts.tiling.metric = static_cast<TilingMetric>(rng() % 3);
        ts.centre = &centres.back();
        add_tube(mesh, ts);
      }
      INFO("near iteration " << iter);
      const bool p = sound(mesh, 2);
      proven += p;
      near_proven += p;
      continue;
    }
    if (iter % 2) {
      // Tame: tubes apart, similar star-shaped rings, sometimes a hole inside.
      for (int t = 0; t < tubes; ++t) {
        TubeSpec ts;
        const Vec2 c{10.0 * t + unit(rng), unit(rng)};
        const double r = 2 + 2 * unit(rng);
        const std::size_t sections = 2 + rng() % 4;
        const std::vector<Vec2> base = random_ring(rng, c, r, 0, false, true);
        for (std::size_t s = 0; s < sections; ++s) {
          const double k = 0.8 + 0.4 * unit(rng);  // scaled about c: star-shaped around it still
          std::vector<Vec2> ring;
          for (Vec2 p : base) ring.push_back({c.x + k * (p.x - c.x), c.y + k * (p.y - c.y)});
          ts.rings.push_back(ring);
        }
        const bool hole = rng() % 3 == 0;
        ts.caps = !hole;
        ts.tiling.metric = static_cast<TilingMetric>(rng() % 3);
        ts.centre = &c;
        add_tube(mesh, ts);
        if (hole) {
          TubeSpec hs;
          const std::vector<Vec2> hole_base = random_ring(rng, c, 0.4 * r, 0, true, true);
          for (std::size_t s = 0; s < sections; ++s) hs.rings.push_back(hole_base);
          hs.caps = false;
          add_tube(mesh, hs);
        }
      }
      INFO("tame iteration " << iter);
      proven += sound(mesh, 1 + static_cast<unsigned>(iter % 4 / 2));
      continue;
    }

    const double grid = rng() % 2 ? 1.0 : 0.0;
    for (int t = 0; t < tubes; ++t) {
      TubeSpec spec;  // shadows the helper here
      const std::size_t sections = 2 + rng() % 3;
      const Vec2 c{std::round(6 * unit(rng) - 3), std::round(6 * unit(rng) - 3)};
      const bool hole = rng() % 4 == 0;
      const double r = 1 + 3 * unit(rng);
      for (std::size_t s = 0; s < sections; ++s) {
        // Very different contours now and then (folds), else similar ones.
        const Vec2 cs = rng() % 3 ? c : Vec2{c.x + std::round(4 * unit(rng) - 2), c.y};
        spec.rings.push_back(random_ring(rng, cs, rng() % 4 ? r : 3 * r, grid, hole));
      }
      spec.z0 = static_cast<double>(rng() % 2);
      spec.caps = !hole && rng() % 2;
      spec.random_walk = rng() % 3 == 0;
      spec.tiling.metric = static_cast<TilingMetric>(rng() % 3);
      spec.tiling.search = rng() % 2 ? TilingSearch::Exact : TilingSearch::FixedStart;
      spec.tiling.normalize = rng() % 2;
      add_tube(mesh, spec, &rng);
    }
    INFO("iteration " << iter);
    const bool p = sound(mesh, 1 + static_cast<unsigned>(iter % 2));
    proven += p;
    wild_proven += p;
    if (!p) crossing += crossings(mesh) > 0;
  }
  WARN(fmt::format("random layered meshes: {} of {} proven ({} of the wild quarter, {} of the near quarter), {} "
                   "of the wild ones not proven crossing",
                   proven, total, wild_proven, near_proven, crossing));
  CHECK(proven > total / 3);
  CHECK(wild_proven > 0);  // the proof is tried near its edge too
  CHECK(crossing > total / 8);
  CHECK(near_proven > total / 100);
}

TEST_CASE("layered proof: the wavy tube through sdlc", "[layered_check]") {
  const double pi = std::acos(-1.0);
  std::string sdl;
  const int sections = 60, points = 90;
  for (int s = 0; s < sections; ++s) {
    const double u = static_cast<double>(s) / sections;
    const double radius = 10 * (1 + 0.3 * std::sin(2 * pi * 3 * u));
    const double cx = 4 * std::sin(2 * pi * 2 * u), cy = 3 * std::cos(2 * pi * 1.5 * u);
    sdl += fmt::format("{{ SECTION S{} 1\n  {{ CONTOUR tube {}\n", s, points);
    for (int i = 0; i < points; ++i) {
      const double a = 2 * pi * i / points + 0.1 * std::sin(3.0 * i / points * 2 * pi + u);
      const double r = radius * (1 + 0.2 * std::sin(5 * a + 7 * u));
      sdl += fmt::format("    {{ {:.7g} {:.7g} {:.7g} }}\n", cx + r * std::cos(a), cy + 0.85 * r * std::sin(a), 0.5 * s);
    }
    sdl += "  }\n}\n";
  }
  TempDir dir;
  bool ok = false;
  const Mesh m = compile_ply(dir.write("tube.sdl", sdl), dir, ok);
  REQUIRE(ok);
  CHECK(sound(m, 2));
}

TEST_CASE("layered proof: golden and example meshes", "[layered_check]") {
  TempDir dir;
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(std::string(SDLC_SOURCE_DIR) + "/tests/golden"))
    if (e.path().extension() == ".sdl") files.push_back(e.path().string());
  for (const auto& e : std::filesystem::directory_iterator(std::string(SDLC_SOURCE_DIR) + "/examples"))
    if (e.path().extension() == ".sdl") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  std::size_t compiled = 0, proven = 0;
  std::string which;
  for (const auto& f : files) {
    bool ok = false;
    const Mesh m = compile_ply(f, dir, ok);
    if (!ok || m.triangles.empty()) continue;
    ++compiled;
    INFO(f);
    if (sound(m, 2)) ++proven, which += " " + std::filesystem::path(f).filename().string();
  }
  WARN(fmt::format("golden/example meshes: {} of {} proven:{}", proven, compiled, which));
  CHECK(proven > 0);
}

TEST_CASE("layered proof: caps of stacked tubes meet on a shared plane", "[layered_check]") {
  for (double dx : {0.5, 1.0, 5.0}) {
    Mesh m;
    TubeSpec lower = spec({circle(8, 1), circle(8, 1)});
    TubeSpec upper = spec({circle(8, 1, {dx, 0}), circle(8, 1, {dx, 0})});
    upper.z0 = 1;  // its bottom cap lies in the plane of the lower tube's top cap
    add_tube(m, lower);
    add_tube(m, upper);
    INFO("dx " << dx);
    const bool crossing = crossings(m) > 0;
    CHECK(crossing == (dx < 2));
    CHECK(sound(m) == !crossing);
  }
}

TEST_CASE("layered proof: mutated meshes and soups (sound, never crashes)", "[layered_check]") {
  std::mt19937 rng(777);
  std::uniform_real_distribution<double> unit(0, 1);
  std::size_t proven = 0, total = 3000;
  for (std::size_t iter = 0; iter < total; ++iter) {
    Mesh mesh;
    const Vec2 c0{0, 0}, c1{2.5, 0};
    TubeSpec a = spec({circle(6, 1), circle(6, 1.2, {}, 0.2), circle(6, 1)});
    a.centre = &c0;
    add_tube(mesh, a);
    if (rng() % 2) {
      TubeSpec b = spec({circle(5, 1, c1), circle(5, 1, c1, 0.3)});
      b.centre = &c1;
      add_tube(mesh, b);
    }
    const std::uint32_t nv = static_cast<std::uint32_t>(mesh.positions.size());
    const int mutations = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < mutations; ++k) {
      auto& tris = mesh.triangles;
      const std::size_t t = rng() % tris.size();
      switch (rng() % 9) {
        case 0: std::swap(tris[t][1], tris[t][2]); break;                     // flip one
        case 1: mesh.add_triangle(tris[t], {}); break;                        // duplicate
        case 2: tris.erase(tris.begin() + static_cast<long>(t)); break;       // hole
        case 3: tris[t][rng() % 3] = static_cast<std::uint32_t>(rng() % nv); break;  // rewire
        case 4: mesh.positions[rng() % nv] = mesh.positions[rng() % nv]; break;      // coincide
        case 5: mesh.positions[rng() % nv].z += unit(rng) < 0.5 ? 0.5 : 1; break;    // off level
        case 6: mesh.positions[rng() % nv].x += 0.3 * (unit(rng) - 0.5); break;      // in plane
        case 7: mesh.add_triangle({static_cast<std::uint32_t>(rng() % nv), static_cast<std::uint32_t>(rng() % nv),
                                   static_cast<std::uint32_t>(rng() % nv)},
                                  {});
          break;
        default: break;  // unchanged
      }
      if (tris.empty()) mesh.add_triangle({0, 1, 2}, {});
    }
    if (iter % 50 == 0) mesh.positions[mesh.triangles[0][0]].y = NAN;  // never proven, never a crash
    if (iter % 61 == 0) mesh.triangles.push_back({nv + 5, 0, 1});  // out of range
    INFO("iteration " << iter);
    const bool p = proven_free_of_self_intersections(mesh, 1 + static_cast<unsigned>(iter % 2));
    if (iter % 50 == 0 || iter % 61 == 0) {
      CHECK_FALSE(p);
      continue;
    }
    proven += p;
    if (p) REQUIRE(crossings(mesh) == 0);
  }
  WARN(fmt::format("mutated meshes: {} of {} proven", proven, total));
  CHECK(proven > 0);
}

namespace {
using SceneMaker = test::GenStack (*)(test::SceneDice&);
test::GenStack y_plain(test::SceneDice& d) { return test::y_scene(d); }
test::GenStack y_auto(test::SceneDice& d) { return test::y_scene(d, true); }
test::GenStack x_plain(test::SceneDice& d) { return test::x_scene(d); }
test::GenStack x_crossed(test::SceneDice& d) { return test::x_scene(d, true); }
const std::pair<const char*, SceneMaker> kScenes[] = {
    {"Y", y_plain},
    {"Y, automatic bridge", y_auto},
    {"2 to 1 over a canyon", test::canyon_merge_scene},
    {"1 to 3", test::one_to_three_scene},
    {"X", x_plain},
    {"X, crossed names", x_crossed},
    {"long canyon", test::long_canyon_scene},
    {"torus", test::torus_scene},
};

// A vertex moved within its plane (x or y only), by up to `amount` of the
// mesh's size: it stays layered, and often makes triangles cross.
void nudge_in_plane(Mesh& m, std::mt19937& rng, double amount) {
  std::uniform_real_distribution<double> unit(-1, 1);
  double lo = INFINITY, hi = -INFINITY;
  for (const Vec3& p : m.positions) lo = std::min(lo, p.x), hi = std::max(hi, p.x);
  const std::size_t v = rng() % m.positions.size();
  (rng() % 2 ? m.positions[v].x : m.positions[v].y) += amount * (hi - lo) * unit(rng);
}
}  // namespace

TEST_CASE("layered proof: branching meshes get the pair search's verdicts", "[layered_check][branching]") {
  // Composite bands (bridges), canyon floors and caps: the proof settles what
  // it can and leaves the rest open; the checker's report is the pair
  // search's, on the meshes as built and on mutated ones that cross.
  std::mt19937 rng(2024);
  std::size_t meshes = 0, proven = 0, partly = 0, crossing = 0, open_sum = 0, tri_sum = 0;
  std::size_t built_meshes = 0, built_proven = 0, bands_tested = 0;
  for (const auto& [name, make] : kScenes)
    for (std::uint32_t seed = 1; seed <= 40; ++seed) {
      test::SceneDice dice(seed);
      const std::string text = test::to_sdl(make(dice));
      bool ok = false;
      const Mesh built = compile_mesh(text, ok);
      if (!ok) continue;
      INFO(name << ", seed " << seed);
      if (crossings(built) == 0) {
        // As built (composite rings and canyons, no crossing): proven whole.
        const LayeredProof p = layered_proof(built, 1);
        ++built_meshes;
        built_proven += !p.everything_open && p.open.empty();
        bands_tested += p.bands_tested;
      }
      for (int variant = 0; variant < 6; ++variant) {
        Mesh m = built;
        for (int k = 0; k < variant; ++k) nudge_in_plane(m, rng, variant < 3 ? 0.02 : 0.3);
        INFO("variant " << variant);
        const std::size_t open = same_verdicts(m, 1 + variant % 2);
        ++meshes;
        proven += open == 0;
        partly += open > 0 && open < m.triangles.size();
        open_sum += open;
        tri_sum += m.triangles.size();
        crossing += crossings(m) > 0;
        if (m.triangles.size() < 300 && variant % 2 == 0) open_covers_every_crossing(m, 1 + variant % 2);
      }
    }
  WARN(fmt::format("branching meshes: {} checked, {} proven, {} partly proven ({} of {} triangles left open "
                   "in all), {} self-intersecting",
                   meshes, proven, partly, open_sum, tri_sum, crossing));
  WARN(fmt::format("as built: {} of {} proven, {} composite bands by the exact test", built_proven, built_meshes,
                   bands_tested));
  CHECK(meshes > 1500);
  CHECK(crossing > meshes / 10);
  CHECK(open_sum < tri_sum / 4);  // the proof does most of the work
  CHECK(built_meshes > 250);
  CHECK(built_proven >= built_meshes * 19 / 20);
  CHECK(bands_tested > built_meshes / 2);
}

namespace {
// In-plane edges of the mesh both of whose triangles lie on the same side of
// the plane: the bridges of composite rings.
std::vector<std::array<std::uint32_t, 2>> bridges(const Mesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<double>> sides;
  for (const Triangle& t : m.triangles)
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = t[e], b = t[(e + 1) % 3], o = t[(e + 2) % 3];
      if (m.positions[a].z != m.positions[b].z || m.positions[o].z == m.positions[a].z) continue;
      sides[{std::min(a, b), std::max(a, b)}].push_back(m.positions[o].z - m.positions[a].z);
    }
  std::vector<std::array<std::uint32_t, 2>> out;
  for (const auto& [e, s] : sides)
    if (s.size() == 2 && (s[0] > 0) == (s[1] > 0)) out.push_back({e.first, e.second});
  return out;
}
}  // namespace

TEST_CASE("layered proof: a crossing composite band is still caught", "[layered_check][branching]") {
  // A bridge point pushed along its bridge, past the other end: the
  // composite band crosses itself or its neighbours; the proof must leave
  // the crossing open, the checker's report stay the pair search's.
  std::size_t moved = 0, crossing = 0, caught_open = 0;
  for (const auto& [name, make] : kScenes)
    for (std::uint32_t seed = 1; seed <= 12; ++seed) {
      test::SceneDice dice(seed);
      bool ok = false;
      const Mesh built = compile_mesh(test::to_sdl(make(dice)), ok);
      if (!ok) continue;
      for (const auto& [a, b] : bridges(built)) {
        for (double past : {0.5, 1.5}) {
          Mesh m = built;
          Vec3& p = m.positions[a];
          const Vec3 q = m.positions[b];
          p = {q.x + past * (q.x - p.x), q.y + past * (q.y - p.y), p.z};
          INFO(name << ", seed " << seed << ", bridge " << a << "-" << b << " pushed " << past);
          ++moved;
          const bool crosses = crossings(m) > 0;
          crossing += crosses;
          const std::size_t open = same_verdicts(m);
          if (crosses) {
            CHECK(open > 0);
            caught_open += open > 0;
          }
          if (m.triangles.size() < 400) open_covers_every_crossing(m);
        }
      }
    }
  WARN(fmt::format("pushed bridges: {} meshes, {} crossing, all of them left open ({})", moved, crossing,
                   caught_open));
  CHECK(moved > 50);
  CHECK(crossing > moved / 4);
}

TEST_CASE("layered proof: sheared bands apart by their moving boxes", "[layered_check]") {
  // Tubes that move across each other's boxes between two planes: apart at
  // every height (proven, no pairwise test needed), apart only by the exact
  // test (moving boxes meet in the middle), and crossing.
  auto pair_of = [](Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1) {
    Mesh m;
    add_tube(m, spec({circle(12, 0.5, a0), circle(12, 0.5, a1)}));
    add_tube(m, spec({circle(12, 0.5, b0), circle(12, 0.5, b1)}));
    return m;
  };
  const Mesh side_by_side = pair_of({0, 0}, {10, 10}, {10, 0}, {20, 10});
  CHECK(crossings(side_by_side) == 0);
  CHECK(sound(side_by_side));
  CHECK(same_verdicts(side_by_side) == 0);
  // Closest at the middle, 1.13 apart diagonally (radii 0.5), where the
  // boxes overlap.
  const Mesh near_miss = pair_of({0, 0}, {20, 0}, {10.8, 9.2}, {10.8, -10.8});
  CHECK(crossings(near_miss) == 0);
  CHECK(sound(near_miss));
  const Mesh crossing = pair_of({0, 0}, {10, 10}, {10, 0}, {0, 10});
  CHECK(crossings(crossing) > 0);
  CHECK_FALSE(sound(crossing));
  CHECK(same_verdicts(crossing) > 0);
  open_covers_every_crossing(crossing);
}

TEST_CASE("layered proof: random stacks get the pair search's verdicts", "[layered_check][branching]") {
  std::mt19937 rng(7);
  std::size_t meshes = 0, crossing = 0, open_sum = 0, tri_sum = 0;
  for (std::uint32_t seed = 1; seed <= 300; ++seed) {
    const test::RandomStack stack = test::random_stack(seed);
    bool ok = false;
    const Mesh built = compile_mesh(stack.sdl, ok);
    if (!ok) continue;
    INFO("seed " << seed << ": " << stack.description);
    for (int variant = 0; variant < 3; ++variant) {
      Mesh m = built;
      for (int k = 0; k < 2 * variant; ++k) nudge_in_plane(m, rng, 0.05);
      INFO("variant " << variant);
      const std::size_t open = same_verdicts(m, 1 + variant % 2);
      ++meshes;
      open_sum += open;
      tri_sum += m.triangles.size();
      crossing += crossings(m) > 0;
    }
  }
  WARN(fmt::format("random stacks: {} meshes, {} of {} triangles left open, {} self-intersecting", meshes, open_sum,
                   tri_sum, crossing));
  CHECK(meshes > 300);
  CHECK(crossing > 0);
}

TEST_CASE("layered proof: what it leaves open covers every crossing", "[layered_check]") {
  // The mutated tubes of the soundness test above, now with the open list:
  // no pair outside it meets improperly, whatever the topology.
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> unit(0, 1);
  std::size_t partial = 0;
  for (std::size_t iter = 0; iter < 2000; ++iter) {
    Mesh mesh;
    const Vec2 c0{0, 0}, c1{2.5, 0}, c2{1.2, 0};
    TubeSpec a = spec({circle(6, 1), circle(6, 1.2, {}, 0.2), circle(6, 1), circle(7, 1.1, {}, 0.5)});
    a.centre = &c0;
    add_tube(mesh, a);
    TubeSpec b = spec({circle(5, 1, rng() % 2 ? c1 : c2), circle(5, 1, c1, 0.3), circle(5, 1, c1, 0.1)});
    b.centre = &c1;
    add_tube(mesh, b);
    const std::uint32_t nv = static_cast<std::uint32_t>(mesh.positions.size());
    for (int k = 0, n = 1 + static_cast<int>(rng() % 3); k < n; ++k) {
      auto& tris = mesh.triangles;
      const std::size_t t = rng() % tris.size();
      switch (rng() % 6) {
        case 0: std::swap(tris[t][1], tris[t][2]); break;
        case 1: tris[t][rng() % 3] = static_cast<std::uint32_t>(rng() % nv); break;
        case 2: mesh.positions[rng() % nv] = mesh.positions[rng() % nv]; break;
        case 3: mesh.positions[rng() % nv].x += 0.6 * (unit(rng) - 0.5); break;
        case 4: mesh.positions[rng() % nv].y += 1.5 * (unit(rng) - 0.5); break;
        default: break;
      }
    }
    INFO("iteration " << iter);
    open_covers_every_crossing(mesh, 1 + static_cast<unsigned>(iter % 2));
    const LayeredProof p = layered_proof(mesh, 1);
    partial += !p.everything_open && !p.open.empty() && p.open.size() < mesh.triangles.size();
  }
  WARN(fmt::format("mutated tubes: {} of 2000 partly proven", partial));
  CHECK(partial > 100);
}

TEST_CASE("layered proof: caps are proven without a sweep only when nothing lies inside them", "[layered_check]") {
  // Two capped tubes side by side: proven. One inside the other, both
  // capped: the outer caps cover the inner ones (the pair search finds the
  // overlaps); the inner one shorter: its top cap lies inside the outer's
  // ring, where the outer has no cap, and only the bottom caps overlap.
  const Vec2 c0{0, 0}, c1{5, 0};
  for (int layout = 0; layout < 3; ++layout) {
    Mesh m;
    TubeSpec outer = spec({circle(16, 2), circle(16, 2.1, {}, 0.1), circle(16, 2)});
    outer.centre = &c0;
    add_tube(m, outer);
    const Vec2 at = layout == 0 ? c1 : c0;
    std::vector<std::vector<Vec2>> rings{circle(8, 0.5, at), circle(8, 0.6, at, 0.2)};
    if (layout != 2) rings.push_back(circle(8, 0.5, at));
    TubeSpec inner = spec(rings);
    inner.centre = layout == 0 ? &c1 : &c0;
    add_tube(m, inner);
    INFO("layout " << layout);
    const bool crossing = crossings(m) > 0;
    CHECK(crossing == (layout != 0));
    CHECK(sound(m) == !crossing);
    same_verdicts(m);
    open_covers_every_crossing(m);
  }
}

TEST_CASE("layered proof: subdivided caps, with points inside them, are proven without a sweep", "[layered_check]") {
  // One level of midpoint subdivision (what --fit makes of a capped stack):
  // new levels halfway, and cap points on no ring, at the midpoints of the
  // caps' inner edges. Proven whole; a cap point moved across its ring, or
  // onto it, folds the cap and is left to the pair search, which agrees.
  const Vec2 c0{0, 0}, c1{5, 0};
  for (int layout = 0; layout < 2; ++layout)
    for (bool centred : {false, true}) {
      Mesh flat;
      TubeSpec a = spec({circle(12, 2), circle(12, 2.2, {}, 0.1), circle(12, 2)});
      TubeSpec b = spec({circle(9, 1, c1), circle(9, 1.2, c1, 0.2), circle(9, 1, c1)});
      if (centred) a.centre = &c0, b.centre = &c1;
      add_tube(flat, a);
      if (layout == 1) add_tube(flat, b);
      SubdivisionOptions linear;
      linear.scheme = SubdivisionScheme::Linear;
      linear.threads = 1;
      Mesh m = subdivide(start_surface(flat, {}, {}), linear).mesh;
      INFO("layout " << layout << (centred ? ", centred caps" : ", fan caps"));
      // The points on the bottom plane that no band reaches: inside a cap.
      std::vector<std::uint8_t> in_band(m.positions.size(), 0);
      for (const Triangle& t : m.triangles)
        if (m.positions[t[0]].z != m.positions[t[1]].z || m.positions[t[1]].z != m.positions[t[2]].z)
          for (auto v : t) in_band[v] = 1;
      std::vector<std::uint32_t> inner;
      for (std::uint32_t v = 0; v < m.positions.size(); ++v)
        if (m.positions[v].z == 0 && !in_band[v]) inner.push_back(v);
      REQUIRE(!inner.empty());
      CHECK(sound(m));
      CHECK(same_verdicts(m) == 0);
      const LayeredProof proof = layered_proof(m, 1);
      CHECK(proof.open.empty());
      CHECK(proof.levels_swept == 0);
      for (double scale : {1.0, 3.0}) {  // onto the ring, and beyond it
        Mesh bent = m;
        const Vec3 p = bent.positions[inner.front()];
        const double r = std::hypot(p.x, p.y);
        const double to = scale * 2 / (r > 0 ? r : 1);
        bent.positions[inner.front()] = {p.x * to + (r > 0 ? 0 : 2 * scale), p.y * to, p.z};
        INFO("scale " << scale);
        sound(bent);
        CHECK(same_verdicts(bent) > 0);
        open_covers_every_crossing(bent);
      }
    }
}

namespace {
// Some vertices moved along the layer axis off their level (by a fraction of
// a section spacing or more), as fitted saddles between branches are: the
// mesh is then layered only in part.
void lift_off_levels(Mesh& m, std::mt19937& rng, int count, double amount) {
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int k = 0; k < count; ++k) m.positions[rng() % m.positions.size()].z += amount * unit(rng);
}
}  // namespace

TEST_CASE("layered proof: meshes layered in part get the pair search's verdicts", "[layered_check][branching]") {
  // The triangles at a point off every level are open, with the layered
  // ones whose boxes meet theirs; the rest is proven. The checker's report
  // stays the pair search's, and on small meshes no pair outside the open
  // set meets improperly (brute force).
  std::mt19937 rng(515);
  std::size_t meshes = 0, partly = 0, crossing = 0, open_one = 0, tri_one = 0;
  for (const auto& [name, make] : kScenes)
    for (std::uint32_t seed = 1; seed <= 15; ++seed) {
      test::SceneDice dice(seed);
      bool ok = false;
      const Mesh built = compile_mesh(test::to_sdl(make(dice)), ok);
      if (!ok) continue;
      INFO(name << ", seed " << seed);
      for (int variant = 0; variant < 6; ++variant) {
        Mesh m = built;
        lift_off_levels(m, rng, 1 + variant * 2, variant < 3 ? 0.3 : 2.0);
        INFO("variant " << variant);
        const std::size_t open = same_verdicts(m, 1 + variant % 2);
        const LayeredProof p = layered_proof(m, 1);
        ++meshes;
        partly += !p.everything_open && open < m.triangles.size();
        if (variant == 0) open_one += open, tri_one += m.triangles.size();
        crossing += crossings(m) > 0;
        if (m.triangles.size() < 400) open_covers_every_crossing(m, 1 + variant % 2);
      }
    }
  WARN(fmt::format("meshes layered in part: {} checked, {} partly proven, {} crossing; one point lifted: {} of {} "
                   "triangles open",
                   meshes, partly, crossing, open_one, tri_one));
  CHECK(meshes > 400);
  CHECK(partly > meshes * 9 / 10);
  CHECK(crossing > meshes / 10);
  CHECK(open_one < tri_one / 2);  // one point off its level: most of the mesh still proven
}

TEST_CASE("layered proof: fitted branching meshes are proven where they keep their layers", "[layered_check][branching]") {
  // --fit frees the bands where a tube branches (their saddles leave the
  // section planes) and keeps the others layered: those are proven, and the
  // report is the pair search's.
  std::size_t meshes = 0, partly = 0, open_sum = 0, tri_sum = 0;
  for (const auto& [name, make] : kScenes)
    for (std::uint32_t seed = 1; seed <= 6; ++seed) {
      test::SceneDice dice(seed);
      CompileOptions options;
      options.threads = 1;
      options.fit.mode = FitMode::Interpolating;  // Loop's (approximating) moves the data points: not layered
      options.fit.levels = 1 + seed % 2;
      auto c = test::compile_in_process(test::to_sdl(make(dice)), options);
      if (!c.ok || c.unit.stack.mesh.triangles.empty()) continue;
      INFO(name << ", seed " << seed);
      const Mesh m = compact_mesh(c.unit.stack.mesh);
      const std::size_t open = same_verdicts(m, 1 + seed % 2);
      ++meshes;
      partly += open < m.triangles.size();
      open_sum += open, tri_sum += m.triangles.size();
    }
  WARN(fmt::format("fitted branching meshes: {} of {} proven at least in part ({} of {} triangles open)", partly,
                   meshes, open_sum, tri_sum));
  CHECK(meshes > 30);
  // Small scenes branch in much of their height and their caps dome (free
  // too), so a third is what is left to prove here; the vessel tree's
  // fitted mesh (README) leaves a tenth open.
  CHECK(partly >= meshes / 4);
}
