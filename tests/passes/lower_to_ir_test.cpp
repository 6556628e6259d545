// lower-to-ir writes the IR over the syntax tree's points when the tree is
// dropped after it (passes/input/lower_to_ir.cpp, lower_in_place): the IR
// must be the one lowering by copy gives, bit for bit, whatever was dropped.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <string>

#include <fmt/format.h>

#include "tests/support_random_stacks.hpp"

using namespace sdl;

namespace {

// Front end and lowering, the tree dropped after lowering or kept.
test::Compiled lower(const std::string& text, bool drop_tree, const CompileOptions& options = {}) {
  PipelineOptions pipeline;
  pipeline.stop_after = "lower-to-ir";
  pipeline.release_front_end = drop_tree;
  return test::compile_in_process(text, options, pipeline);
}

void same_ir(const ir::Stack& a, const ir::Stack& b) {
  REQUIRE(a.sections.size() == b.sections.size());
  for (std::size_t k = 0; k < a.sections.size(); ++k) {
    const auto &sa = a.sections[k], &sb = b.sections[k];
    INFO("section " << k);
    REQUIRE(sa.contours.size() == sb.contours.size());
    for (std::size_t i = 0; i < sa.contours.size(); ++i) {
      const auto &ca = sa.contours[i], &cb = sb.contours[i];
      INFO("contour " << i);
      CHECK(std::vector<Vec3>(ca.points.begin(), ca.points.end()) ==
            std::vector<Vec3>(cb.points.begin(), cb.points.end()));
      CHECK(std::vector<std::uint32_t>(ca.file_index.begin(), ca.file_index.end()) ==
            std::vector<std::uint32_t>(cb.file_index.begin(), cb.file_index.end()));
      CHECK(std::vector<std::uint32_t>(ca.point_offsets.begin(), ca.point_offsets.end()) ==
            std::vector<std::uint32_t>(cb.point_offsets.begin(), cb.point_offsets.end()));
      CHECK(ca.points.get_allocator().pool() == a.contour_pool.get());
    }
    REQUIRE(sa.bridges.size() == sb.bridges.size());
    for (std::size_t j = 0; j < sa.bridges.size(); ++j) {
      const auto &ba = sa.bridges[j], &bb = sb.bridges[j];
      CHECK(ba.a == bb.a);
      CHECK(ba.b == bb.b);
      CHECK(ba.has_points == bb.has_points);
      CHECK(ba.a_point == bb.a_point);
      CHECK(ba.b_point == bb.b_point);
    }
  }
}

// Rings of 3 to 40 points with runs of repeats (at the start, the end and
// between), closing points written once or several times, and a bridge
// whose ends are repeated points.
std::string repeats_stack(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::string text;
  for (int k = 0; k < 3; ++k) {
    text += fmt::format("{{ SECTION S{} 2\n", k);
    for (int r = 0; r < 2; ++r) {
      const int n = 3 + static_cast<int>(u(rng) * 38);
      std::vector<Vec3> pts;
      for (int i = 0; i < n; ++i) {
        const double t = 6.283185307179586 * i / n;
        const Vec3 p{4.0 * r + std::cos(t), std::sin(t), 1.5 * k};
        const int copies = u(rng) < 0.2 ? 1 + static_cast<int>(u(rng) * 4) : 1;
        for (int c = 0; c < copies; ++c) pts.push_back(p);
      }
      const int closing = static_cast<int>(u(rng) * 3);
      for (int c = 0; c < closing; ++c) pts.push_back(pts.front());
      text += fmt::format("  {{ CONTOUR b{} {}\n", r, pts.size());
      for (std::size_t i = 0; i < pts.size(); ++i) {
        text += fmt::format("    {{ {} {} {} }}\n", pts[i].x, pts[i].y, pts[i].z);
        if (r == 0 && i + 1 == pts.size() / 2)
          text += fmt::format("    {{ ADJNEXT {{ b1 {} 0 }} }}\n", pts.size() - 1);
      }
      text += "  }\n";
    }
    text += "}\n";
  }
  return text;
}

}  // namespace

TEST_CASE("lowering over the dropped tree's points gives the IR lowering by copy gives", "[lower-to-ir]") {
  int compiled = 0;
  for (std::uint32_t seed = 0; seed < 150; ++seed) {
    INFO("seed " << seed);
    for (const std::string& text : {repeats_stack(seed), test::random_stack(seed).sdl}) {
      const test::Compiled copied = lower(text, false), in_place = lower(text, true);
      REQUIRE(copied.ok == in_place.ok);
      if (!copied.ok) continue;
      ++compiled;
      CHECK(copied.unit.stack.contour_pool != copied.tree_pool);
      CHECK(in_place.unit.stack.contour_pool == in_place.tree_pool);  // the tree's storage is the IR's
      same_ir(copied.unit.stack, in_place.unit.stack);
    }
  }
  CHECK(compiled > 250);
}

TEST_CASE("a repaired contour, whose points left the tree's pool, is lowered by copy beside the others",
          "[lower-to-ir]") {
  // The second section's trace doubles back; repair moves its points to the heap.
  const std::string text =
      "{ SECTION S0 1\n  { CONTOUR a 5 { 0 0 0 } { 10 0 0 } { 10 0 0 } { 10 10 0 } { 0 10 0 } }\n}\n"
      "{ SECTION S1 1\n  { CONTOUR a 7 { 0 0 2 } { 5 0 2 } { 10 0 2 } { 10 10 2 } { 0 10 2 } { 0 5 2 } "
      "{ 5 0 2 } }\n}\n";
  CompileOptions repair;
  repair.repair = RepairMode::Auto;
  const test::Compiled copied = lower(text, false, repair), in_place = lower(text, true, repair);
  REQUIRE(copied.ok);
  REQUIRE(in_place.ok);
  CHECK(copied.unit.ast.sections[1].contours[0].points.get_allocator().pool() != copied.tree_pool.get());
  same_ir(copied.unit.stack, in_place.unit.stack);
  CHECK(in_place.unit.stack.sections[0].contours[0].points.size() == 4);
}
