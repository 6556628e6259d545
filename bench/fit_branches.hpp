// Branching solids with known surfaces for bench/fit_driver: unions of
// capsules (a Y, a trifurcation, pants) meeting at the origin, sliced by
// planes z = const. A section where every capsule's slice holds the axis
// point (0, 0, z) is one contour, star-shaped from it (the union's radius
// along each ray is the largest capsule's); elsewhere each capsule is its
// own contour. Correspondence and bridges are left to --infer=auto
// --auto-bridges. The distance to the true surface is |min of the capsules'
// signed distances| (exact outside the solid, a lower bound inside).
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

struct Capsule {
  Vec3 a, b;  // the segment
  double r = 1;
  double sdf(Vec3 p) const {
    const Vec3 ab = b - a;
    const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
    return norm(p - (a + t * ab)) - r;
  }
};

struct BranchShape {
  std::string name;
  std::vector<Capsule> capsules;
  std::vector<double> zs;  // section heights
  std::size_t points = 64;
  double lo = -2, hi = 2;  // the Hausdorff distance is taken where lo <= z <= hi (around the crotch)
  double sdf(Vec3 p) const {
    double d = INFINITY;
    for (const Capsule& c : capsules) d = std::min(d, c.sdf(p));
    return d;
  }
  std::string sdl() const;
};

namespace detail_branch {

// The farthest point inside `inside` along the ray from c in direction d (inside at c).
inline Vec3 ray_end(Vec3 c, Vec3 d, const std::function<bool(Vec3)>& inside, double reach) {
  double lo = 0, hi = reach;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (inside(c + mid * d) ? lo : hi) = mid;
  }
  return c + lo * d;
}

inline std::vector<Vec3> star_contour(Vec3 c, std::size_t n, const std::function<bool(Vec3)>& inside, double reach) {
  std::vector<Vec3> ring;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    ring.push_back(ray_end(c, {std::cos(t), std::sin(t), 0}, inside, reach));
  }
  return ring;
}

// The point of the capsule's axis at height z (its end when z is beyond it).
inline Vec3 axis_at(const Capsule& k, double z) {
  const double t = k.b.z == k.a.z ? 0 : std::clamp((z - k.a.z) / (k.b.z - k.a.z), 0.0, 1.0);
  Vec3 p = k.a + t * (k.b - k.a);
  p.z = z;
  return p;
}

}  // namespace detail_branch

inline std::string BranchShape::sdl() const {
  std::string out;
  double reach = 0;
  for (const Capsule& c : capsules) reach = std::max({reach, norm(c.a) + c.r, norm(c.b) + c.r});
  for (std::size_t k = 0; k < zs.size(); ++k) {
    const double z = zs[k];
    std::vector<const Capsule*> present;
    for (const Capsule& c : capsules)
      if (c.sdf(detail_branch::axis_at(c, z)) < -1e-3 * c.r) present.push_back(&c);
    const Vec3 centre{0, 0, z};
    const bool joined = std::all_of(present.begin(), present.end(), [&](const Capsule* c) { return c->sdf(centre) < 0; });
    std::vector<std::vector<Vec3>> contours;
    if (joined) {
      contours.push_back(detail_branch::star_contour(centre, points, [&](Vec3 p) { return sdf(p) <= 0; }, reach));
    } else {
      for (const Capsule* c : present)
        contours.push_back(detail_branch::star_contour(detail_branch::axis_at(*c, z), points,
                                                       [c](Vec3 p) { return c->sdf(p) <= 0; }, reach));
    }
    fmt::format_to(std::back_inserter(out), "{{ SECTION S{} {}\n", k, contours.size());
    for (std::size_t i = 0; i < contours.size(); ++i) {
      fmt::format_to(std::back_inserter(out), "  {{ CONTOUR b{} {}\n", i, contours[i].size());
      for (const Vec3& p : contours[i]) fmt::format_to(std::back_inserter(out), "    {{ {} {} {} }}\n", p.x, p.y, p.z);
      out += "  }\n";
    }
    out += "}\n";
  }
  return out;
}

// Branches of radius 1 leaving the origin at `angle` from the vertical,
// `count` of them evenly around it, a trunk below; sections `spacing` apart
// from z0, placed so that none falls where the branches just part.
inline BranchShape branching(std::string name, int count, double angle, bool upside_down, double spacing = 0.6) {
  BranchShape s;
  s.name = std::move(name);
  const double len = 8, flip = upside_down ? -1 : 1;  // ends far from the crotch window
  s.capsules.push_back({{0, 0, 0}, {0, 0, -flip * len}, 1});
  for (int i = 0; i < count; ++i) {
    const double az = 2 * std::numbers::pi * i / count;
    const Vec3 u{std::sin(angle) * std::cos(az), std::sin(angle) * std::sin(az), flip * std::cos(angle)};
    s.capsules.push_back({{0, 0, 0}, len * u, 1});
  }
  const double crotch = flip / std::sin(angle);  // where the branches' slices part
  s.lo = crotch - 1.5, s.hi = crotch + 1.5;
  const double top = len * std::cos(angle) - 0.5;
  for (double z = -len + 0.5; z <= top + 1e-9; z += spacing) s.zs.push_back(upside_down ? -z : z);
  if (upside_down) std::reverse(s.zs.begin(), s.zs.end());
  return s;
}

inline std::vector<BranchShape> branch_shapes() {
  return {branching("Y", 2, 0.6, false), branching("trifurcation", 3, 0.6, false),
          branching("pants", 2, 0.4, true)};
}

namespace detail_branch {

inline double point_triangle(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
  // Ericson's closest point on a triangle.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return norm(ap);
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return norm(bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return norm(p - (a + (d1 / (d1 - d3)) * ab));
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return norm(cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return norm(p - (a + (d2 / (d2 - d6)) * ac));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return norm(p - (b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b)));
  const double den = 1 / (va + vb + vc);
  return norm(p - (a + (vb * den) * ab + (vc * den) * ac));
}

}  // namespace detail_branch

// Where the Hausdorff distance is attained: the point, and whether it is on
// the mesh (else on the true surface).
struct Worst {
  double distance = 0;
  Vec3 at;
  bool on_mesh = false;
};

// Two-sided Hausdorff distance between the mesh and the true surface where
// lo <= z <= hi: mesh points (15 per triangle) to the surface, and
// true surface points (on each capsule, outside the others) to the mesh.
inline double junction_hausdorff(const Mesh& mesh, const BranchShape& s, Worst* worst = nullptr) {
  double h = 0;
  auto note = [&](double d, Vec3 p, bool on_mesh) {
    if (d <= h) return;
    h = d;
    if (worst) *worst = {d, p, on_mesh};
  };
  std::vector<std::size_t> near;
  const double margin = 1.5;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Vec3 a = mesh.positions[mesh.triangles[t][0]], b = mesh.positions[mesh.triangles[t][1]],
               c = mesh.positions[mesh.triangles[t][2]];
    const Vec3 g = (1.0 / 3) * (a + b + c);
    if (g.z < s.lo - margin || g.z > s.hi + margin) continue;
    near.push_back(t);
    for (int i = 0; i <= 4; ++i)  // a barycentric grid of 15 points
      for (int j = 0; i + j <= 4; ++j) {
        const Vec3 p = 0.25 * (static_cast<double>(i) * a + static_cast<double>(j) * b + static_cast<double>(4 - i - j) * c);
        if (p.z >= s.lo && p.z <= s.hi) note(std::fabs(s.sdf(p)), p, true);
      }
  }
  for (const Capsule& k : s.capsules) {
    const Vec3 axis = normalized(k.b - k.a);
    const Vec3 e1 = normalized(std::fabs(axis.z) < 0.9 ? cross(axis, Vec3{0, 0, 1}) : cross(axis, Vec3{1, 0, 0}));
    const Vec3 e2 = cross(axis, e1);
    const double len = norm(k.b - k.a);
    for (int i = 0; i <= 80; ++i)
      for (int j = 0; j < 48; ++j) {
        const double t = len * i / 80, phi = 2 * std::numbers::pi * j / 48;
        const Vec3 p = k.a + t * axis + k.r * (std::cos(phi) * e1 + std::sin(phi) * e2);
        if (p.z < s.lo || p.z > s.hi || s.sdf(p) < -1e-9) continue;
        double d = INFINITY;
        for (auto tri : near)
          d = std::min(d, detail_branch::point_triangle(p, mesh.positions[mesh.triangles[tri][0]],
                                                        mesh.positions[mesh.triangles[tri][1]],
                                                        mesh.positions[mesh.triangles[tri][2]]));
        note(d, p, false);
      }
  }
  return h;
}

}  // namespace sdl::bench
