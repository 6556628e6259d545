// Check's section planes stand in for the fits inference and normalize
// would make again (Unit::section_planes): they must be those fits, bit for
// bit, or be absent.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <string>

#include <fmt/format.h>

#include "runtime/geometry/polygon.hpp"
#include "tests/support_pipeline.hpp"
#include "tests/support_random_stacks.hpp"

using namespace sdl;

namespace {

// What normalize fits on its own: the section's IR points, contour after contour.
ir::Plane refit(const ir::Section& sec) {
  std::vector<Vec3> all;
  for (const auto& c : sec.contours) all.insert(all.end(), c.points.begin(), c.points.end());
  return fit_plane(all).plane;
}

bool same(const ir::Plane& a, const ir::Plane& b) {
  return a.origin == b.origin && a.normal == b.normal && a.u == b.u && a.v == b.v;
}

// Tilted sections of a few rings each, some points repeated (lowering and
// the effective points drop them alike), some closing points written twice.
std::string tilted_stack(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const double tx = 0.6 * (u(rng) - 0.5), ty = 0.6 * (u(rng) - 0.5), scale = std::pow(10.0, (seed % 7) - 3.0);
  std::string text;
  for (int k = 0; k < 4; ++k) {
    const int rings = 1 + static_cast<int>(seed % 3);
    text += fmt::format("{{ SECTION S{} {}\n", k, rings);
    for (int r = 0; r < rings; ++r) {
      const int n = 5 + static_cast<int>(u(rng) * 30);
      std::vector<Vec3> pts;
      for (int i = 0; i < n; ++i) {
        const double t = 6.283185307179586 * i / n, rad = 1 + 0.2 * u(rng);
        const double x = 5.0 * r + rad * std::cos(t), y = rad * std::sin(t);
        pts.push_back(scale * Vec3{x, y, tx * x + ty * y + 2.0 * k});
        if (u(rng) < 0.1) pts.push_back(pts.back());
      }
      if (u(rng) < 0.5) pts.push_back(pts.front());
      text += fmt::format("  {{ CONTOUR b{} {}\n", r, pts.size());
      for (const Vec3& p : pts) text += fmt::format("    {{ {} {} {} }}\n", p.x, p.y, p.z);
      text += "  }\n";
    }
    text += "}\n";
  }
  return text;
}

void check_planes(const std::string& text, const CompileOptions& options) {
  PipelineOptions pipeline;
  pipeline.stop_after = "lower-to-ir";
  const auto c = test::compile_in_process(text, options, pipeline);
  if (!c.ok) return;
  const auto& planes = c.unit.section_planes;
  const auto& sections = c.unit.stack.sections;
  REQUIRE(planes.size() == sections.size());
  for (std::size_t k = 0; k < sections.size(); ++k) {
    if (!planes[k]) continue;
    INFO("section " << k);
    CHECK(same(*planes[k], refit(sections[k])));
  }
}

}  // namespace

TEST_CASE("check's section planes are the fits of the points the later passes see", "[section-planes]") {
  for (std::uint32_t seed = 0; seed < 200; ++seed) {
    INFO("seed " << seed);
    check_planes(tilted_stack(seed), {});
    check_planes(test::random_stack(seed).sdl, {});
  }
}

TEST_CASE("after repair, the section planes are of the repaired points", "[section-planes]") {
  // A trace that doubles back loses its spike: the points move, the plane is refitted.
  const std::string text =
      "{ SECTION S0 1\n  { CONTOUR a 4 { 0 0 0 } { 10 0 0.5 } { 10 10 0.5 } { 0 10 0 } }\n}\n"
      "{ SECTION S1 1\n  { CONTOUR a 7 { 0 0 2 } { 5 0 2.25 } { 10 0 2.5 } { 10 10 2.5 } { 0 10 2 } { 0 5 2 } "
      "{ 5 0 2.25 } }\n}\n";
  CompileOptions repair;
  repair.repair = RepairMode::Auto;
  check_planes(text, repair);
  PipelineOptions pipeline;
  pipeline.stop_after = "lower-to-ir";
  const auto c = test::compile_in_process(text, repair, pipeline);
  REQUIRE(c.ok);
  REQUIRE(c.unit.section_planes.size() == 2);
  CHECK(c.unit.section_planes[1]);
}
