// Contract of runtime/geometry/box_pairs.hpp: exactly the overlapping pairs
// a double loop finds, sorted, whatever the boxes' sizes: many small boxes,
// a few huge ones among them, points, touching edges, NaN corners.
#include "runtime/geometry/box_pairs.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

using namespace sdl;

namespace {

using Pairs = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

Pairs all_pairs(const std::vector<Box2>& a, const std::vector<Box2>& b) {
  Pairs out;
  for (std::uint32_t i = 0; i < a.size(); ++i)
    for (std::uint32_t j = 0; j < b.size(); ++j) {
      const bool nan = std::isnan(a[i].lo.x + a[i].lo.y + a[i].hi.x + a[i].hi.y) ||
                       std::isnan(b[j].lo.x + b[j].lo.y + b[j].hi.x + b[j].hi.y);
      if (!nan && a[i].overlaps(b[j])) out.emplace_back(i, j);
    }
  return out;
}

std::vector<Box2> random_boxes(std::mt19937& rng, std::size_t n, double world, double size, double huge_share) {
  std::uniform_real_distribution<double> at(0, world), u(0, 1);
  std::vector<Box2> out;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = u(rng) < huge_share ? world * u(rng) : size * u(rng) * u(rng);
    const double h = u(rng) < 0.1 ? 0 : w * (0.2 + u(rng));  // some flat boxes
    // Integer corners half the time, so boxes touch edge to edge.
    double x = at(rng), y = at(rng);
    if (u(rng) < 0.5) x = std::floor(x), y = std::floor(y);
    out.push_back({{x, y}, {x + std::floor(w) + (u(rng) < 0.5 ? 0 : w - std::floor(w)), y + h}});
  }
  return out;
}

}  // namespace

TEST_CASE("overlapping_boxes finds the pairs a double loop finds, sorted", "[box_pairs]") {
  std::mt19937 rng(7);
  for (int round = 0; round < 60; ++round) {
    const std::size_t na = 1 + rng() % 400, nb = 1 + rng() % 400;
    const double world = round % 3 == 0 ? 1e-6 : round % 3 == 1 ? 100 : 1e9;
    const double huge = round % 4 == 0 ? 0.05 : 0.0;
    auto a = random_boxes(rng, na, world, world / 20, huge);
    auto b = random_boxes(rng, nb, world, world / 20, huge);
    INFO("round " << round << ": " << na << " x " << nb);
    CHECK(overlapping_boxes(a, b) == all_pairs(a, b));
  }
}

TEST_CASE("overlapping_boxes on small sets (the sweep), into a reused vector, as a double loop", "[box_pairs]") {
  // Sets of a few dozen boxes, as a ring's edges are; some huge, some with
  // their corners swapped (Box2::overlaps decides those too).
  std::mt19937 rng(5);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (int round = 0; round < 300; ++round) {
    const std::size_t na = rng() % 64, nb = rng() % 64;
    const double world = round % 2 ? 1 : 1e7;
    auto a = random_boxes(rng, na, world, world / 8, round % 5 == 0 ? 0.1 : 0.0);
    auto b = random_boxes(rng, nb, world, world / 8, round % 7 == 0 ? 0.1 : 0.0);
    for (auto* set : {&a, &b})
      for (auto& x : *set)
        if (rng() % 10 == 0) std::swap(x.lo.x, x.hi.x);
    INFO("round " << round << ": " << na << " x " << nb);
    overlapping_boxes(a, b, out);
    CHECK(out == all_pairs(a, b));
    CHECK(overlapping_boxes(a, b) == out);
  }
}

TEST_CASE("overlapping_boxes within one set pairs every box with itself", "[box_pairs]") {
  std::mt19937 rng(11);
  auto a = random_boxes(rng, 300, 50, 3, 0.01);
  const auto got = overlapping_boxes(a, a);
  CHECK(got == all_pairs(a, a));
  for (std::uint32_t i = 0; i < a.size(); ++i)
    CHECK(std::binary_search(got.begin(), got.end(), std::pair(i, i)));
}

TEST_CASE("overlapping_boxes: points, one giant box, NaN corners", "[box_pairs]") {
  std::vector<Box2> points, giant{{{-1e6, -1e6}, {1e6, 1e6}}};
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) points.push_back({{double(i), double(j)}, {double(i), double(j)}});
  CHECK(overlapping_boxes(giant, points).size() == points.size());
  CHECK(overlapping_boxes(points, giant).size() == points.size());
  CHECK(overlapping_boxes(points, points).size() == points.size());  // each point only on itself
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Box2> with_nan = points;
  with_nan[5] = {{nan, 0}, {1, 1}};
  with_nan[77] = {{0, 0}, {1, nan}};
  CHECK(overlapping_boxes(with_nan, points) == all_pairs(with_nan, points));
  CHECK(overlapping_boxes(points, with_nan) == all_pairs(points, with_nan));
  CHECK(overlapping_boxes({}, points).empty());
  CHECK(overlapping_boxes(points, {}).empty());
}
