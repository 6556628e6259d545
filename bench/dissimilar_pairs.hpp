// Section pairs whose shape changes a lot from one section to the next
// (issue 13), at the spacing of a CT body outline: 2.5 mm against a 150 mm
// radius. Shared by bench/tiling_bench.cpp and tests/runtime/tiling_test.cpp.
//   0  a circle against a five-lobed star (radius 1 + 0.3 sin 5t);
//   1  an ellipse (2:1) against itself turned by 90 degrees;
//   2  a circle that grows a bump (an arm or a breast joining the outline);
//   3  a circle of n / 2 points against a seven-lobed star of 4n / 3.
// Cases 0 and 1 lie far beyond what the tiler's gap bounds can prune; 2 and
// 3 near the line (runtime/tiling/tiling.cpp, kWeakGapBound).
#pragma once
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "runtime/geometry/vec.hpp"

namespace sdl::bench {

inline constexpr int kDissimilarPairs = 4;

inline std::pair<std::vector<Vec3>, std::vector<Vec3>> dissimilar_pair(int which, int n) {
  auto ring = [](int count, double z, auto radius, double sx, double sy, double turn) {
    std::vector<Vec3> out;
    out.reserve(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) {
      const double t = 2 * std::numbers::pi * i / count, r = radius(t);
      const double x = sx * r * std::cos(t), y = sy * r * std::sin(t);
      out.push_back({x * std::cos(turn) - y * std::sin(turn), x * std::sin(turn) + y * std::cos(turn), z});
    }
    return out;
  };
  const double R = 150, gap = 2.5;
  auto round = [](double) { return 1.0; };
  switch (which) {
    case 0: {
      auto star = [](double t) { return 1 + 0.3 * std::sin(5 * t); };
      return {ring(n, 0, round, R, R, 0), ring(n, gap, star, R, R, 0)};
    }
    case 1: return {ring(n, 0, round, R, R / 2, 0), ring(n, gap, round, R, R / 2, std::numbers::pi / 2)};
    case 2: {
      auto bump = [](double t) { return 1 + 0.5 * std::exp(-20 * (t - 1) * (t - 1)); };
      return {ring(n, 0, round, R, R, 0), ring(n, gap, bump, R, R, 0)};
    }
    default: {
      auto star = [](double t) { return 1 + 0.2 * std::sin(7 * t); };
      return {ring(n / 2, 0, round, R, R, 0), ring(4 * n / 3, gap, star, R, R, 0)};
    }
  }
}

}  // namespace sdl::bench
