// Generators of SDL text for property tests: one tube of one contour per
// section (cylinders, sliced ellipsoids, twisted, bent and oblique tubes,
// contours of very different size or point count), at any scale and in
// either orientation. Points are written in shortest round-trip form, so the
// compiled mesh's vertices compare equal to Shape::sections.
#pragma once
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <string>
#include <vector>

#include "runtime/geometry/vec.hpp"

namespace sdl::test {

struct Shape {
  std::string name;
  std::vector<std::vector<Vec3>> sections;  // one contour each, counter-clockwise seen from +z

  std::size_t points() const {
    std::size_t n = 0;
    for (const auto& s : sections) n += s.size();
    return n;
  }
  // Tiling triangles (m + n per pair) plus the two flat caps (n - 2 each).
  std::size_t expected_triangles() const {
    std::size_t t = 0;
    for (std::size_t k = 0; k + 1 < sections.size(); ++k) t += sections[k].size() + sections[k + 1].size();
    return t + sections.front().size() - 2 + sections.back().size() - 2;
  }
};

// An ellipse of n points with semi-axes a, b turned by `turn`, centred at c (z = c.z).
inline std::vector<Vec3> ellipse(std::size_t n, double a, double b, Vec3 c, double turn = 0) {
  std::vector<Vec3> ring;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    const double x = a * std::cos(t), y = b * std::sin(t);
    ring.push_back({c.x + x * std::cos(turn) - y * std::sin(turn), c.y + x * std::sin(turn) + y * std::cos(turn), c.z});
  }
  return ring;
}

inline Shape cylinder(std::size_t n, std::size_t sections, double r, double height) {
  Shape s{fmt::format("cylinder {}x{}", n, sections), {}};
  for (std::size_t k = 0; k < sections; ++k)
    s.sections.push_back(ellipse(n, r, r, {0, 0, height * static_cast<double>(k) / static_cast<double>(sections - 1)}));
  return s;
}

// Sections of the ellipsoid x²/a² + y²/b² + z²/c² = 1 at the midpoints of
// `sections` equal slabs, so the first and last contours are small.
inline Shape sliced_ellipsoid(std::size_t n, std::size_t sections, double a, double b, double c) {
  Shape s{fmt::format("ellipsoid {}x{}", n, sections), {}};
  for (std::size_t k = 0; k < sections; ++k) {
    const double z = -c + 2 * c * (static_cast<double>(k) + 0.5) / static_cast<double>(sections);
    const double f = std::sqrt(1 - z * z / (c * c));
    s.sections.push_back(ellipse(n, a * f, b * f, {0, 0, z}));
  }
  return s;
}

inline Shape twisted(std::size_t n, std::size_t sections, double twist_per_section) {
  Shape s{"twisted ellipse", {}};
  for (std::size_t k = 0; k < sections; ++k)
    s.sections.push_back(ellipse(n, 3, 1, {0, 0, static_cast<double>(k)}, twist_per_section * static_cast<double>(k)));
  return s;
}

// Centres on a quarter circle of radius `bend` in the x-z plane; sections stay parallel.
inline Shape bent(std::size_t n, std::size_t sections, double bend) {
  Shape s{"bent tube", {}};
  for (std::size_t k = 0; k < sections; ++k) {
    const double t = 0.5 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(sections - 1);
    s.sections.push_back(ellipse(n, 1, 1, {bend * (1 - std::cos(t)), 0, bend * std::sin(t)}));
  }
  return s;
}

// Each section moved sideways by `shear` radii per unit of height.
inline Shape oblique(std::size_t n, std::size_t sections, double shear) {
  Shape s{"oblique tube", {}};
  for (std::size_t k = 0; k < sections; ++k) {
    const double z = 0.5 * static_cast<double>(k);
    s.sections.push_back(ellipse(n, 1, 0.7, {shear * z, 0.3 * shear * z, z}));
  }
  return s;
}

// Big, small (off-centre) and big again.
inline Shape small_over_large(std::size_t big_n, std::size_t small_n) {
  Shape s{"small over large", {}};
  s.sections.push_back(ellipse(big_n, 10, 10, {0, 0, 0}));
  s.sections.push_back(ellipse(small_n, 0.5, 0.5, {6, -3, 1}));
  s.sections.push_back(ellipse(big_n, 8, 9, {1, 0, 2}));
  return s;
}

// Point counts alternating between a and b.
inline Shape mixed_counts(std::size_t a, std::size_t b, std::size_t sections) {
  Shape s{fmt::format("{} vs {} points", a, b), {}};
  for (std::size_t k = 0; k < sections; ++k)
    s.sections.push_back(ellipse(k % 2 ? b : a, 2, 1.5, {0, 0, static_cast<double>(k)}, 0.1 * static_cast<double>(k)));
  return s;
}

inline Shape scaled(Shape s, double factor) {
  for (auto& ring : s.sections)
    for (Vec3& p : ring) p = factor * p;
  return s;
}

// Clockwise files: the same contours written in the opposite order.
inline Shape reversed(Shape s) {
  for (auto& ring : s.sections) std::reverse(ring.begin(), ring.end());
  return s;
}

// One SECTION per contour, all named `tube`.
inline std::string to_sdl(const Shape& s) {
  std::string out = fmt::format("% {}\n", s.name);
  for (std::size_t k = 0; k < s.sections.size(); ++k) {
    out += fmt::format("{{ SECTION S{} 1\n  {{ CONTOUR tube {}\n", k, s.sections[k].size());
    for (const Vec3& p : s.sections[k]) out += fmt::format("    {{ {} {} {} }}\n", p.x, p.y, p.z);
    out += "  }\n}\n";
  }
  return out;
}

}  // namespace sdl::test
