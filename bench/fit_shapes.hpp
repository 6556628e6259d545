// Solids with known surfaces, sampled by parallel sections as SDL, and how
// far a mesh is from them (bench/fit_driver and tests/compiler/fit_test):
// sphere, ellipsoid, torus (sections with a hole), cylinder, and a bent tube
// (a quarter torus about a horizontal axis, cut by its end planes).
// Contours are denser along themselves than the sections are apart, as in
// serial sections. Each shape knows the distance from any point to its true
// surface and its volume, whole and between the end sections (what the
// sections sample; a flat or creased cap cannot see beyond them).
#pragma once
#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "runtime/geometry/vec.hpp"
#include "runtime/mesh/mesh.hpp"

namespace sdl::bench {

struct AnalyticShape {
  std::string name;
  std::size_t sections = 0, points = 0;  // per contour
  std::string sdl;
  std::function<double(Vec3)> distance;  // to the true surface
  double volume = 0;                     // the whole solid
  double sampled_volume = 0;             // the solid between the first and last section planes
};

namespace detail {

constexpr double pi = std::numbers::pi;

struct Writer {
  std::string out;
  void section(std::size_t k, const std::vector<std::vector<Vec3>>& contours) {
    fmt::format_to(std::back_inserter(out), "{{ SECTION S{} {}\n", k, contours.size());
    for (std::size_t c = 0; c < contours.size(); ++c) {
      fmt::format_to(std::back_inserter(out), "  {{ CONTOUR c{} {}\n", c, contours[c].size());
      for (const Vec3& p : contours[c]) fmt::format_to(std::back_inserter(out), "    {{ {} {} {} }}\n", p.x, p.y, p.z);
      out += "  }\n";
    }
    out += "}\n";
  }
};

inline std::vector<Vec3> ellipse(std::size_t n, double a, double b, double z, double cx = 0) {
  std::vector<Vec3> r;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2 * pi * static_cast<double>(i) / static_cast<double>(n);
    r.push_back({cx + a * std::cos(t), b * std::sin(t), z});
  }
  return r;
}

// Slab midpoints: sections at -h + 2h (k + 1/2) / S.
inline double mid_slab(std::size_t k, std::size_t s, double h) {
  return -h + 2 * h * (static_cast<double>(k) + 0.5) / static_cast<double>(s);
}

// Distance to the ellipsoid x²/a² + y²/b² + z²/c² = 1: the root t of
// sum (e_i p_i / (t + e_i²))² = 1, by bisection (Eberly's formulation).
inline double ellipsoid_distance(Vec3 p, double a, double b, double c) {
  const double e[3] = {a, b, c}, q[3] = {std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)};
  auto f = [&](double t) {
    double s = 0;
    for (int i = 0; i < 3; ++i) s += (e[i] * q[i] / (t + e[i] * e[i])) * (e[i] * q[i] / (t + e[i] * e[i]));
    return s - 1;
  };
  const double emin = std::min({a, b, c});
  double lo = -emin * emin + 1e-12 * emin * emin, hi = std::max({a, b, c}) * norm(p) + 1;
  if (f(lo) < 0) lo = -emin * emin;  // a point on an axis plane: the root is at the bracket's end
  for (int it = 0; it < 200 && hi - lo > 1e-14 * (1 + std::fabs(hi)); ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? lo : hi) = mid;
  }
  const double t = 0.5 * (lo + hi);
  Vec3 x;
  double* xs[3] = {&x.x, &x.y, &x.z};
  for (int i = 0; i < 3; ++i) *xs[i] = std::min(e[i] * e[i] * q[i] / (t + e[i] * e[i]), e[i]);
  return norm(Vec3{q[0], q[1], q[2]} - x);
}

inline double simpson(const std::function<double(double)>& f, double a, double b, int n = 400) {
  double s = f(a) + f(b);
  const double h = (b - a) / n;
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * f(a + i * h);
  return s * h / 3;
}

}  // namespace detail

inline AnalyticShape sphere_shape(std::size_t sections, std::size_t points, double r = 10) {
  AnalyticShape s{"sphere", sections, points, {}, {}, 4.0 / 3 * detail::pi * r * r * r, 0};
  detail::Writer w;
  for (std::size_t k = 0; k < sections; ++k) {
    const double z = detail::mid_slab(k, sections, r);
    const double f = std::sqrt(r * r - z * z);
    w.section(k, {detail::ellipse(points, f, f, z)});
  }
  s.sdl = std::move(w.out);
  const double z0 = detail::mid_slab(0, sections, r), z1 = -z0;
  s.sampled_volume = detail::pi * (r * r * (z1 - z0) - (z1 * z1 * z1 - z0 * z0 * z0) / 3);
  s.distance = [r](Vec3 p) { return std::fabs(norm(p) - r); };
  return s;
}

inline AnalyticShape ellipsoid_shape(std::size_t sections, std::size_t points, double a = 10, double b = 6,
                                     double c = 8) {
  AnalyticShape s{"ellipsoid", sections, points, {}, {}, 4.0 / 3 * detail::pi * a * b * c, 0};
  detail::Writer w;
  for (std::size_t k = 0; k < sections; ++k) {
    const double z = detail::mid_slab(k, sections, c);
    const double f = std::sqrt(1 - z * z / (c * c));
    w.section(k, {detail::ellipse(points, a * f, b * f, z)});
  }
  s.sdl = std::move(w.out);
  const double z0 = detail::mid_slab(0, sections, c), z1 = -z0;
  s.sampled_volume = detail::pi * a * b * ((z1 - z0) - (z1 * z1 * z1 - z0 * z0 * z0) / (3 * c * c));
  s.distance = [a, b, c](Vec3 p) { return detail::ellipsoid_distance(p, a, b, c); };
  return s;
}

// Axis vertical: each section an outer circle and a hole.
inline AnalyticShape torus_shape(std::size_t sections, std::size_t points, double big = 10, double r = 4) {
  AnalyticShape s{"torus", sections, points, {}, {}, 2 * detail::pi * detail::pi * big * r * r, 0};
  detail::Writer w;
  for (std::size_t k = 0; k < sections; ++k) {
    const double z = detail::mid_slab(k, sections, r);
    const double half = std::sqrt(r * r - z * z);
    const auto hole = static_cast<std::size_t>(std::max(8.0, std::round(points * (big - half) / (big + half))));
    w.section(k, {detail::ellipse(points, big + half, big + half, z), detail::ellipse(hole, big - half, big - half, z)});
  }
  s.sdl = std::move(w.out);
  auto prim = [r](double z) { return 0.5 * (z * std::sqrt(r * r - z * z) + r * r * std::asin(z / r)); };
  const double z1 = -detail::mid_slab(0, sections, r);
  s.sampled_volume = 4 * detail::pi * big * (prim(z1) - prim(-z1));
  s.distance = [big, r](Vec3 p) { return std::fabs(std::hypot(std::hypot(p.x, p.y) - big, p.z) - r); };
  return s;
}

// Sections from z = 0 to z = height, ends included: the caps are true surface.
inline AnalyticShape cylinder_shape(std::size_t sections, std::size_t points, double r = 5, double height = 20) {
  AnalyticShape s{"cylinder", sections, points, {}, {}, detail::pi * r * r * height, detail::pi * r * r * height};
  detail::Writer w;
  for (std::size_t k = 0; k < sections; ++k)
    w.section(k, {detail::ellipse(points, r, r, height * static_cast<double>(k) / static_cast<double>(sections - 1))});
  s.sdl = std::move(w.out);
  s.distance = [r, height](Vec3 p) {
    const double dx = std::hypot(p.x, p.y) - r, dz = std::max(-p.z, p.z - height);
    if (dx <= 0 && dz <= 0) return std::min(-dx, -dz);
    return std::hypot(std::max(dx, 0.0), std::max(dz, 0.0));
  };
  return s;
}

// The tube of radius r around a quarter circle of radius `bend` in the x-z
// plane (a torus about the axis x = bend, z = 0), cut by z = 0 and z = top:
// sections are the torus's horizontal slices, the ends flat true surface.
inline AnalyticShape bent_tube_shape(std::size_t sections, std::size_t points, double bend = 10, double r = 2,
                                     double top = 7) {
  AnalyticShape s{"bent tube", sections, points, {}, {}, 0, 0};
  auto signed_torus = [bend, r](Vec3 p) { return std::hypot(std::hypot(p.x - bend, p.z) - bend, p.y) - r; };
  detail::Writer w;
  for (std::size_t k = 0; k < sections; ++k) {
    const double z = top * static_cast<double>(k) / static_cast<double>(sections - 1);
    std::vector<Vec3> ring;
    for (std::size_t i = 0; i < points; ++i) {
      const double psi = 2 * detail::pi * static_cast<double>(i) / static_cast<double>(points);
      const double rho = bend + r * std::cos(psi);
      ring.push_back({bend - std::sqrt(rho * rho - z * z), -r * std::sin(psi), z});
    }
    w.section(k, {ring});
  }
  s.sdl = std::move(w.out);
  // Slice area: for each y, the x extent between the inner and outer wall.
  auto area = [bend, r](double z) {
    return detail::simpson(
        [&](double y) {
          const double h = std::sqrt(std::max(0.0, r * r - y * y));
          return std::sqrt((bend + h) * (bend + h) - z * z) - std::sqrt((bend - h) * (bend - h) - z * z);
        },
        -r, r);
  };
  s.volume = s.sampled_volume = detail::simpson(area, 0, top, 200);
  s.distance = [signed_torus, top](Vec3 p) {
    double d = std::fabs(signed_torus(p));
    for (double plane : {0.0, top})
      if (signed_torus({p.x, p.y, plane}) <= 0) d = std::min(d, std::fabs(p.z - plane));
    return d;
  };
  return s;
}

// Area-weighted mean distance from a mesh to a surface: each triangle by the
// 3-point rule (barycentric (2/3, 1/6, 1/6) and its turns).
// With `sides_only`, triangles in the lowest or highest plane (the end caps,
// identical flat and fitted when their rims are creases) are left out.
inline double mean_distance(const Mesh& mesh, const std::function<double(Vec3)>& distance, bool sides_only = false) {
  double lo = INFINITY, hi = -INFINITY;
  for (const Vec3& p : mesh.positions) lo = std::min(lo, p.z), hi = std::max(hi, p.z);
  double sum = 0, area = 0;
  for (const Triangle& t : mesh.triangles) {
    const Vec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    if (sides_only && a.z == b.z && b.z == c.z && (a.z == lo || a.z == hi)) continue;
    const double w = 0.5 * norm(cross(b - a, c - a));
    const double d = distance((1.0 / 6) * (4 * a + b + c)) + distance((1.0 / 6) * (a + 4 * b + c)) +
                     distance((1.0 / 6) * (a + b + 4 * c));
    sum += w * d / 3;
    area += w;
  }
  return area > 0 ? sum / area : 0;
}

inline double mesh_volume(const Mesh& mesh) {
  double v = 0;
  for (const Triangle& t : mesh.triangles)
    v += dot(mesh.positions[t[0]], cross(mesh.positions[t[1]], mesh.positions[t[2]]));
  return v / 6;
}

inline std::vector<AnalyticShape> analytic_shapes() {
  return {sphere_shape(10, 96), sphere_shape(16, 96), ellipsoid_shape(12, 96), torus_shape(10, 128),
          cylinder_shape(6, 64), bent_tube_shape(8, 96)};
}

}  // namespace sdl::bench
