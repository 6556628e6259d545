// Simple polygons for the geometry tests: every generator returns a simple
// ring, counter-clockwise unless reversed by the caller.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <numbers>
#include <random>
#include <vector>

#include "runtime/geometry/vec.hpp"

namespace sdl::test {

inline std::vector<Vec2> regular_polygon(std::size_t n, double r = 1) {
  std::vector<Vec2> ring;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    ring.push_back({r * std::cos(t), r * std::sin(t)});
  }
  return ring;
}

// Star-shaped about the origin: increasing angles, random radii in [0.2, 1].
inline std::vector<Vec2> random_star(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(0.0, 0.8), radius(0.2, 1.0);
  std::vector<Vec2> ring;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * (static_cast<double>(i) + jitter(rng)) /
                     static_cast<double>(n);
    const double r = radius(rng);
    ring.push_back({r * std::cos(t), r * std::sin(t)});
  }
  return ring;
}

// Teeth of width 1 and height `h` standing on a bar of height 1.
inline std::vector<Vec2> comb(int teeth, double h = 10) {
  std::vector<Vec2> ring{{0, 0}, {2.0 * teeth - 1, 0}};
  for (int i = teeth - 1; i >= 0; --i) {
    ring.push_back({2.0 * i + 1, h});
    ring.push_back({2.0 * i, h});
    if (i > 0) {
      ring.push_back({2.0 * i, 1});
      ring.push_back({2.0 * i - 1, 1});
    }
  }
  return ring;
}

// A thick Archimedean spiral arm: out along the outer side, back along the inner.
inline std::vector<Vec2> spiral(std::size_t steps, double turns = 3) {
  std::vector<Vec2> outer, inner;
  for (std::size_t i = 0; i <= steps; ++i) {
    const double t = 2 * std::numbers::pi * turns * static_cast<double>(i) / static_cast<double>(steps);
    const double r = 1 + t / (2 * std::numbers::pi);
    outer.push_back({(r + 0.5) * std::cos(t), (r + 0.5) * std::sin(t)});
    inner.push_back({r * std::cos(t), r * std::sin(t)});
  }
  std::reverse(inner.begin(), inner.end());
  outer.insert(outer.end(), inner.begin(), inner.end());
  return outer;
}

// A square with `k` extra points on every side (collinear runs).
inline std::vector<Vec2> square_with_runs(int k) {
  std::vector<Vec2> ring;
  const Vec2 c[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int s = 0; s < 4; ++s) {
    const Vec2 a = c[s], b = c[(s + 1) % 4];
    for (int i = 0; i <= k; ++i) {
      const double t = static_cast<double>(i) / (k + 1);
      ring.push_back(a + t * (b - a));
    }
  }
  return ring;
}

// Similarity transform: scale, rotate, then translate.
inline std::vector<Vec2> transformed(std::vector<Vec2> ring, double scale, double angle, Vec2 shift) {
  const double c = std::cos(angle), s = std::sin(angle);
  for (Vec2& p : ring) p = Vec2{scale * (c * p.x - s * p.y), scale * (s * p.x + c * p.y)} + shift;
  return ring;
}

inline std::vector<Vec2> reversed(std::vector<Vec2> ring) {
  std::reverse(ring.begin(), ring.end());
  return ring;
}

// Contour point lists of a DICOM RT Structure Set, found as the long runs of
// backslash-separated decimal strings that ContourData (3006,0050) holds.
// Enough for geometry tests; not a DICOM reader.
inline std::vector<std::vector<Vec3>> rtstruct_contours(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  auto numeric = [](char c) {
    return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E' ||
           c == '\\' || c == ' ';
  };
  std::vector<std::vector<Vec3>> out;
  for (std::size_t i = 0; i < bytes.size();) {
    std::size_t j = i;
    while (j < bytes.size() && numeric(bytes[j])) ++j;
    if (j - i >= 200) {
      std::string run = bytes.substr(i, j - i);
      std::replace(run.begin(), run.end(), '\\', ' ');
      std::istringstream in(run);
      std::vector<double> v;
      for (double x; in >> x;) v.push_back(x);
      std::vector<Vec3> c;
      for (std::size_t k = 0; k + 2 < v.size(); k += 3) c.push_back({v[k], v[k + 1], v[k + 2]});
      out.push_back(std::move(c));
    }
    i = j + 1;
  }
  return out;
}

}  // namespace sdl::test
