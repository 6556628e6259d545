// The benchmark tube (bench/tube_driver, bench/mesh_driver, and the tests
// that check what it compiles to): S sections of one P-point contour, a wavy
// outline whose radius, centre, lobes and phase drift smoothly along the
// stack, with a slight twist and uneven sampling; spacing small against
// size, as in serial sections.
#pragma once
#include <cmath>
#include <iterator>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "runtime/geometry/vec.hpp"

namespace sdl::bench {

// Section s of the tube's `sections`, its `points` points in order.
inline std::vector<Vec3> wavy_tube_ring(int s, int sections, int points) {
  constexpr double pi = std::numbers::pi;
  const double u = static_cast<double>(s) / sections;
  const double radius = 10 * (1 + 0.3 * std::sin(2 * pi * 3 * u) + 0.1 * std::sin(2 * pi * 11 * u));
  const double cx = 4 * std::sin(2 * pi * 2 * u), cy = 3 * std::cos(2 * pi * 1.5 * u);
  const double twist = 0.002 * s;
  const double lobes = 0.2 + 0.05 * std::sin(2 * pi * 5 * u);
  const double wob = 2 * pi * 7 * u;
  std::vector<Vec3> ring;
  ring.reserve(static_cast<std::size_t>(points));
  for (int i = 0; i < points; ++i) {
    const double a = 2 * pi * i / points;
    const double t = a + 0.1 * std::sin(3 * a + wob);  // uneven sampling
    const double r = radius * (1 + lobes * std::sin(5 * t + wob) + 0.04 * std::sin(13 * t - wob));
    ring.push_back({cx + r * std::cos(t + twist), cy + 0.85 * r * std::sin(t + twist), 0.05 * s});
  }
  return ring;
}

// The whole tube as SDL, coordinates to 7 significant digits.
inline std::string wavy_tube_sdl(int sections, int points) {
  std::string out;
  out.reserve(static_cast<std::size_t>(sections) * static_cast<std::size_t>(points) * 40);
  for (int s = 0; s < sections; ++s) {
    fmt::format_to(std::back_inserter(out), "{{ SECTION S{} 1\n  {{ CONTOUR tube {}\n", s, points);
    for (const Vec3& p : wavy_tube_ring(s, sections, points))
      fmt::format_to(std::back_inserter(out), "    {{ {:.7g} {:.7g} {:.7g} }}\n", p.x, p.y, p.z);
    out += "  }\n}\n";
  }
  return out;
}

}  // namespace sdl::bench
