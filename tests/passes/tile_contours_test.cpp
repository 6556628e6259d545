// tile-contours on hand-built stacks of circles: counts, origins, vertex
// ids, outward orientation, composites skipped, same output on any thread count.
#include <catch2/catch.hpp>

#include <cmath>
#include <fmt/format.h>
#include <map>
#include <numbers>
#include <utility>

#include "passes/pass.hpp"

using namespace sdl;

namespace {

// Rotation taking +z to `up` (Rodrigues about z x up), applied to everything.
struct Rotation {
  Vec3 up{0, 0, 1};
  Vec3 operator()(Vec3 p) const {
    const Vec3 z{0, 0, 1};
    const Vec3 k = cross(z, up);
    const double s = norm(k), c = dot(z, up);
    if (s == 0) return p;
    const Vec3 kk = (1 / s) * k;
    return c * p + s * cross(kk, p) + (1 - c) * dot(kk, p) * kk;
  }
};

void add_circle(ir::Stack& stack, std::uint32_t section, int n, double radius, Vec3 centre, double z,
                std::uint32_t tube, const Rotation& rot) {
  ir::Contour c;
  c.name = fmt::format("c{}", stack.sections[section].contours.size());
  c.tube = tube;
  c.first_vertex = static_cast<std::uint32_t>(stack.mesh.positions.size());
  const auto contour = static_cast<std::uint32_t>(stack.sections[section].contours.size());
  for (int i = 0; i < n; ++i) {
    const double a = 0.3 * section + 2 * std::numbers::pi * i / n;
    const Vec3 p = rot({centre.x + radius * std::cos(a), centre.y + radius * std::sin(a), z});
    c.points.push_back(p);
    c.file_index.push_back(static_cast<std::uint32_t>(i));
    stack.mesh.add_vertex(p, {section, contour, static_cast<std::uint32_t>(i)});
  }
  stack.sections[section].contours.push_back(std::move(c));
}

// Three sections at z = 0, 1, 2 of one tube (8, 12 and 10 points), plus two
// small circles in sections 0 and 1 forming a composite link (2 to 1).
Unit make_unit(const Rotation& rot = {}) {
  Unit u;
  ir::Stack& s = u.stack;
  s.up = rot({0, 0, 1});
  s.mesh.tube_names = {"main", "side"};
  s.sections.resize(3);
  for (std::uint32_t k = 0; k < 3; ++k) {
    s.sections[k].name = fmt::format("s{}", k);
    s.sections[k].plane.origin = rot({0, 0, static_cast<double>(k)});
    s.sections[k].plane.normal = s.up;
  }
  add_circle(s, 0, 8, 1.0, {0, 0, 0}, 0, 0, rot);
  add_circle(s, 1, 12, 1.2, {0, 0, 0}, 1, 0, rot);
  add_circle(s, 2, 10, 0.9, {0, 0, 0}, 2, 0, rot);
  add_circle(s, 0, 5, 0.3, {3, 0, 0}, 0, 1, rot);
  add_circle(s, 0, 6, 0.3, {4, 0, 0}, 0, 1, rot);
  add_circle(s, 1, 7, 0.5, {3.5, 0, 0}, 1, 1, rot);
  s.links.push_back({0, {0}, {0}, 0, {}, {}});
  s.links.push_back({0, {1, 2}, {1}, 1, {}, {}});  // composite: skipped here
  s.links.push_back({1, {0}, {0}, 0, {}, {}});
  return u;
}

}  // namespace

TEST_CASE("tile-contours tiles each simple link and skips composites", "[tile-contours]") {
  for (TilingSearch search : {TilingSearch::Exact, TilingSearch::FixedStart})
    for (Vec3 up : {Vec3{0, 0, 1}, normalized(Vec3{1, -2, 0.5})}) {
      const Rotation rot{up};
      Unit u = make_unit(rot);
      const std::size_t vertices = u.stack.mesh.positions.size();
      CompileOptions opt;
      opt.tiling.search = search;
      DiagnosticEngine diags;
      run_tile_contours(u, opt, diags);
      const Mesh& mesh = u.stack.mesh;

      CHECK(diags.diagnostics().empty());
      CHECK(mesh.positions.size() == vertices);
      REQUIRE(mesh.triangles.size() == (8 + 12) + (12 + 10));
      REQUIRE(mesh.triangle_origins.size() == mesh.triangles.size());
      for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const TriangleOrigin o = mesh.triangle_origins[t];
        const std::uint32_t pair = t < 20 ? 0 : 1;  // link order
        CHECK(o.pass == TrianglePass::Tile);
        CHECK(o.tube == 0);
        CHECK(o.section_pair == pair);
        // Vertices come from the pair's two main contours only.
        for (std::uint32_t v : mesh.triangles[t]) {
          const VertexOrigin vo = mesh.origins[v];
          CHECK(vo.contour == 0);
          CHECK((vo.section == pair || vo.section == pair + 1));
        }
        // Outward: the normal points away from the tube's axis.
        const Vec3 a = mesh.positions[mesh.triangles[t][0]], b = mesh.positions[mesh.triangles[t][1]],
                   c = mesh.positions[mesh.triangles[t][2]];
        const Vec3 mid = (1.0 / 3) * (a + b + c);
        const Vec3 radial = mid - dot(mid, up) * up;
        CHECK(dot(cross(b - a, c - a), radial) > 0);
      }
      // The two bands meet along the middle contour: each of its edges is
      // used once in each direction, every other directed edge at most once.
      std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
      for (const auto& t : mesh.triangles)
        for (int e = 0; e < 3; ++e) ++directed[{t[e], t[(e + 1) % 3]}];
      const std::uint32_t mid0 = u.stack.sections[1].contours[0].first_vertex;
      for (std::uint32_t i = 0; i < 12; ++i) {
        const std::uint32_t a = mid0 + i, b = mid0 + (i + 1) % 12;
        CHECK(directed[{a, b}] == 1);
        CHECK(directed[{b, a}] == 1);
      }
      for (auto [e, c] : directed) CHECK(c == 1);
    }
}

TEST_CASE("tile-contours output does not depend on the thread count", "[tile-contours]") {
  // Many section pairs so that the workers really interleave.
  auto build = [] {
    Unit u;
    ir::Stack& s = u.stack;
    s.mesh.tube_names = {"t"};
    const std::uint32_t sections = 40;
    s.sections.resize(sections);
    for (std::uint32_t k = 0; k < sections; ++k) {
      add_circle(s, k, 20 + static_cast<int>(k * 7 % 23), 1 + 0.1 * std::sin(k), {0.05 * k, 0, 0},
                 0.5 * k, 0, {});
      if (k > 0) s.links.push_back({k - 1, {0}, {0}, 0, {}, {}});
    }
    return u;
  };
  Unit reference = build();
  DiagnosticEngine diags;
  CompileOptions opt;
  opt.threads = 1;
  run_tile_contours(reference, opt, diags);
  REQUIRE(!reference.stack.mesh.triangles.empty());
  for (unsigned threads : {0u, 2u, 3u, 16u}) {
    Unit u = build();
    opt.threads = threads;
    run_tile_contours(u, opt, diags);
    CHECK(u.stack.mesh.triangles == reference.stack.mesh.triangles);
    REQUIRE(u.stack.mesh.triangle_origins.size() == reference.stack.mesh.triangle_origins.size());
    for (std::size_t t = 0; t < u.stack.mesh.triangle_origins.size(); ++t)
      CHECK(u.stack.mesh.triangle_origins[t].section_pair ==
            reference.stack.mesh.triangle_origins[t].section_pair);
  }
}

TEST_CASE("tile-contours appends to existing triangles and handles an empty stack", "[tile-contours]") {
  Unit empty;
  DiagnosticEngine diags;
  run_tile_contours(empty, {}, diags);
  CHECK(empty.stack.mesh.triangles.empty());

  Unit u = make_unit();
  u.stack.mesh.add_triangle({0, 1, 2}, {TrianglePass::Cap, 0, 0});
  run_tile_contours(u, {}, diags);
  REQUIRE(u.stack.mesh.triangles.size() == 1 + 42);
  CHECK(u.stack.mesh.triangle_origins[0].pass == TrianglePass::Cap);
  CHECK(u.stack.mesh.triangle_origins[1].pass == TrianglePass::Tile);
}
