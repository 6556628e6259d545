// Hand-built meshes shared by the mesh checker and mesh I/O tests.
#pragma once
#include <cmath>
#include <vector>

#include "runtime/mesh/mesh.hpp"

namespace sdl::test {

inline Mesh make_mesh(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles) {
  Mesh m;
  for (std::size_t i = 0; i < points.size(); ++i)
    m.add_vertex(points[i], {0, 0, static_cast<std::uint32_t>(i)});
  for (const auto& t : triangles) m.add_triangle(t, {});
  return m;
}

// Unit right tetrahedron at the origin, outward, scaled by s and moved by d.
inline Mesh tetrahedron(double s = 1, Vec3 d = {}) {
  return make_mesh({d, d + Vec3{s, 0, 0}, d + Vec3{0, s, 0}, d + Vec3{0, 0, s}},
                   {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
}

// Axis-aligned cube of side s with its low corner at d; vertex x + 2y + 4z.
inline Mesh cube(double s = 1, Vec3 d = {}) {
  std::vector<Vec3> p;
  for (int i = 0; i < 8; ++i) p.push_back(d + Vec3{s * (i & 1), s * ((i >> 1) & 1), s * ((i >> 2) & 1)});
  const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::vector<Triangle> t;
  for (auto& q : quads) {
    t.push_back({q[0], q[1], q[2]});
    t.push_back({q[0], q[2], q[3]});
  }
  return make_mesh(p, t);
}

// Torus around the z axis: n steps around, m across the tube; 2nm triangles.
inline Mesh torus(std::uint32_t n, std::uint32_t m, double big_r = 2, double small_r = 1, double s = 1) {
  const double pi = std::acos(-1.0);
  std::vector<Vec3> p;
  std::vector<Triangle> t;
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = 0; j < m; ++j) {
      double u = 2 * pi * i / n, v = 2 * pi * j / m;
      double w = big_r + small_r * std::cos(v);
      p.push_back(s * Vec3{w * std::cos(u), w * std::sin(u), small_r * std::sin(v)});
    }
  auto id = [&](std::uint32_t i, std::uint32_t j) { return (i % n) * m + (j % m); };
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = 0; j < m; ++j) {
      std::uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      t.push_back({a, b, c});
      t.push_back({a, c, d});
    }
  return make_mesh(p, t);
}

// An n-gon extruded through k sections 0.1 apart, capped by fans from corner 0:
// what a stack of identical contours gives, full of exactly coplanar points.
inline Mesh prism(std::uint32_t n, std::uint32_t k) {
  const double pi = std::acos(-1.0);
  Mesh m;
  for (std::uint32_t s = 0; s < k; ++s)
    for (std::uint32_t i = 0; i < n; ++i)
      m.add_vertex({std::cos(2 * pi * i / n), std::sin(2 * pi * i / n), 0.1 * s}, {s, 0, i});
  auto id = [&](std::uint32_t s, std::uint32_t i) { return s * n + i % n; };
  for (std::uint32_t s = 0; s + 1 < k; ++s)
    for (std::uint32_t i = 0; i < n; ++i) {
      m.add_triangle({id(s, i), id(s, i + 1), id(s + 1, i + 1)}, {TrianglePass::Tile, 0, s});
      m.add_triangle({id(s, i), id(s + 1, i + 1), id(s + 1, i)}, {TrianglePass::Tile, 0, s});
    }
  for (std::uint32_t i = 1; i + 1 < n; ++i) {
    m.add_triangle({id(0, 0), id(0, i + 1), id(0, i)}, {TrianglePass::Cap, 0, 0});
    m.add_triangle({id(k - 1, 0), id(k - 1, i), id(k - 1, i + 1)}, {TrianglePass::Cap, 0, k - 1});
  }
  return m;
}

}  // namespace sdl::test
