// Branching scenes as SDL text, for property tests and benchmarks: star-shaped
// blobs (so every contour is simple), laid out section by section with
// ADJNEXT / ADJPREV bridges. Randomness only through the caller's generator,
// so a seed names a scene.
#pragma once
#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "runtime/geometry/vec.hpp"

namespace sdl::test {

struct GenContour {
  std::string name;
  std::vector<Vec3> points;      // counter-clockwise seen from +z
  std::vector<std::string> adj;  // adjacency items, written after the points
  GenContour(std::string n, std::vector<Vec3> p, std::vector<std::string> a = {})
      : name(std::move(n)), points(std::move(p)), adj(std::move(a)) {}
};

struct GenSection {
  std::string name;
  std::vector<GenContour> contours;
};

using GenStack = std::vector<GenSection>;

inline std::string to_sdl(const GenStack& stack) {
  std::string out;
  for (const auto& s : stack) {
    out += fmt::format("{{ SECTION {} {}\n", s.name, s.contours.size());
    for (const auto& c : s.contours) {
      out += fmt::format("  {{ CONTOUR {} {}\n", c.name, c.points.size());
      for (auto p : c.points) out += fmt::format("    {{ {} {} {} }}\n", p.x, p.y, p.z);
      for (const auto& a : c.adj) out += "    " + a + "\n";
      out += "  }\n";
    }
    out += "}\n";
  }
  return out;
}

inline std::string bridge(bool next, const std::string& to, std::uint32_t from_point, std::uint32_t to_point) {
  return fmt::format("{{ {} {{ {} {} {} }} }}", next ? "ADJNEXT" : "ADJPREV", to, from_point, to_point);
}
inline std::string auto_bridge(bool next, const std::string& to) {
  return fmt::format("{{ {} {{ {} }} }}", next ? "ADJNEXT" : "ADJPREV", to);
}

// An ellipse with radial noise of relative size `wobble`, n points, the
// first at angle `phase`; star-shaped about its centre, hence simple.
inline std::vector<Vec3> blob(double cx, double cy, double rx, double ry, int n, double z, double phase = 0,
                              double wobble = 0, std::mt19937* rng = nullptr) {
  std::uniform_real_distribution<double> u(-wobble, wobble);
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i) {
    double a = phase + 2 * std::numbers::pi * i / n;
    double f = rng && wobble > 0 ? 1 + u(*rng) : 1.0;
    pts.push_back({cx + f * rx * std::cos(a), cy + f * ry * std::sin(a), z});
  }
  return pts;
}

// The point of c farthest in direction (dx, dy).
inline std::uint32_t extreme(const std::vector<Vec3>& c, double dx, double dy) {
  std::uint32_t best = 0;
  for (std::uint32_t i = 1; i < c.size(); ++i)
    if (c[i].x * dx + c[i].y * dy > c[best].x * dx + c[best].y * dy) best = i;
  return best;
}

// Random sizes within sane ranges: scale, point counts, spacing.
struct SceneDice {
  std::mt19937 rng;
  explicit SceneDice(std::uint32_t seed) : rng(seed) {}
  double real(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
  int count(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
  double phase() { return real(0, 2 * std::numbers::pi); }
};

// Y: one trunk splits into two branches. The upper section of the split
// holds both branches joined by one ADJPREV bridge (paper, Figure 3), with
// explicit points or, when `automatic`, chosen by the compiler.
inline GenStack y_scene(SceneDice& d, bool automatic = false) {
  double R = d.real(1.5, 4), h = d.real(0.3, 0.8) * R, gap = d.real(0.1, 0.6) * R;
  double r = d.real(0.4, 0.55) * R, w = d.real(0, 0.08);
  GenStack st;
  for (int k = 0; k < 2; ++k)
    st.push_back({fmt::format("S{}", k), {{"C0", blob(0, 0, R, 0.7 * R, d.count(6, 40), k * h, d.phase(), w, &d.rng)}}});
  for (int k = 2; k < 4; ++k) {
    double spread = gap / 2 + r + (k - 2) * 0.3 * R;
    GenSection s{fmt::format("S{}", k), {}};
    s.contours.push_back({"C0", blob(-spread, 0, r, 0.6 * R, d.count(6, 30), k * h, d.phase(), w, &d.rng), {}});
    s.contours.push_back({"C1", blob(spread, 0, r, 0.6 * R, d.count(6, 30), k * h, d.phase(), w, &d.rng), {}});
    if (k == 2) {
      auto& a = s.contours[0];
      auto& b = s.contours[1];
      a.adj.push_back(automatic ? auto_bridge(false, "C1")
                                : bridge(false, "C1", extreme(a.points, 1, 0), extreme(b.points, -1, 0)));
    }
    st.push_back(std::move(s));
  }
  return st;
}

// Two tubes merge into one (paper, Figures 1 and 4): in the lower section of
// the merge they are joined by two ADJNEXT bridges enclosing a canyon.
inline GenStack canyon_merge_scene(SceneDice& d) {
  double R = d.real(1.5, 4), h = d.real(0.3, 0.8) * R, gap = d.real(0.1, 0.5) * R, w = d.real(0, 0.05);
  double r = 0.5 * R;
  GenStack st;
  for (int k = 0; k < 2; ++k) {
    GenSection s{fmt::format("S{}", k), {}};
    s.contours.push_back({"C0", blob(-gap / 2 - r, 0, r, 0.6 * R, d.count(8, 36), k * h, d.phase(), w, &d.rng), {}});
    s.contours.push_back({"C1", blob(gap / 2 + r, 0, r, 0.6 * R, d.count(8, 36), k * h, d.phase(), w, &d.rng), {}});
    if (k == 1) {
      auto& a = s.contours[0];
      auto& b = s.contours[1];
      auto a0 = extreme(a.points, 1, 0.6), a1 = extreme(a.points, 1, -0.6);
      auto b0 = extreme(b.points, -1, 0.6), b1 = extreme(b.points, -1, -0.6);
      if (a0 != a1 && b0 != b1)
        a.adj.push_back(fmt::format("{{ ADJNEXT {{ C1 {} {} }} {{ C1 {} {} }} }}", a0, b0, a1, b1));
      else
        a.adj.push_back(bridge(true, "C1", extreme(a.points, 1, 0), extreme(b.points, -1, 0)));
    }
    st.push_back(std::move(s));
  }
  for (int k = 2; k < 4; ++k)
    st.push_back(
        {fmt::format("S{}", k), {{"C0", blob(0, 0, R * 1.05, 0.7 * R, d.count(8, 40), k * h, d.phase(), w, &d.rng)}}});
  return st;
}

// 1 -> 3: three branches in a row joined by a chain of two ADJPREV bridges.
inline GenStack one_to_three_scene(SceneDice& d) {
  double R = d.real(2, 4), h = d.real(0.3, 0.8) * R, gap = d.real(0.1, 0.3) * R, w = d.real(0, 0.05);
  double r = (2 * R - 2 * gap) / 6;
  GenStack st;
  for (int k = 0; k < 2; ++k)
    st.push_back({fmt::format("S{}", k), {{"C1", blob(0, 0, R, 0.5 * R, d.count(8, 40), k * h, d.phase(), w, &d.rng)}}});
  for (int k = 2; k < 4; ++k) {
    GenSection s{fmt::format("S{}", k), {}};
    for (int i = 0; i < 3; ++i)
      s.contours.push_back({fmt::format("C{}", i),
                            blob((i - 1) * (2 * r + gap), 0, r, 0.45 * R, d.count(6, 24), k * h, d.phase(), w, &d.rng),
                            {}});
    if (k == 2)
      for (int i = 0; i < 2; ++i) {
        auto& a = s.contours[i];
        auto& b = s.contours[i + 1];
        a.adj.push_back(bridge(false, b.name, extreme(a.points, 1, 0), extreme(b.points, -1, 0)));
      }
    st.push_back(std::move(s));
  }
  return st;
}

// X: two tubes merge and split again with no section at the junction: the
// section below holds both joined by ADJNEXT, the one above both joined by
// ADJPREV, and the two composites are tiled to each other. With `crossed`,
// the names swap sides between those two sections.
inline GenStack x_scene(SceneDice& d, bool crossed = false) {
  double R = d.real(1.5, 3), h = d.real(0.3, 0.8) * R, w = d.real(0, 0.05), r = 0.5 * R;
  GenStack st;
  for (int k = 0; k < 4; ++k) {
    double gap = (k == 0 || k == 3 ? 0.8 : 0.2) * R;
    bool swap = crossed && k >= 2;
    GenSection s{fmt::format("S{}", k), {}};
    s.contours.push_back({swap ? "C1" : "C0",
                          blob(-gap / 2 - r, 0, r, 0.6 * R, d.count(6, 30), k * h, d.phase(), w, &d.rng), {}});
    s.contours.push_back({swap ? "C0" : "C1",
                          blob(gap / 2 + r, 0, r, 0.6 * R, d.count(6, 30), k * h, d.phase(), w, &d.rng), {}});
    if (k == 1 || k == 2) {
      auto& a = s.contours[0];
      auto& b = s.contours[1];
      a.adj.push_back(bridge(k == 1, b.name, extreme(a.points, 1, 0), extreme(b.points, -1, 0)));
    }
    st.push_back(std::move(s));
  }
  return st;
}

// Two tubes whose facing sides run straight and close: a long narrow canyon
// that `{ ADJNEXT { C1 } }` must find and bridge across its two openings.
inline GenStack long_canyon_scene(SceneDice& d) {
  double H = d.real(2, 5), W = d.real(1, 2), gap = d.real(0.05, 0.15) * W, h = d.real(0.5, 1.0) * W;
  int side = d.count(6, 16);
  int arc = d.count(5, 12);
  // A half ellipse of width W whose straight side, at x = edge, faces the gap.
  auto slab = [&](double edge, double z, bool straight_on_right) {
    std::vector<Vec3> p;
    double sgn = straight_on_right ? 1 : -1;
    for (int i = 0; i < side; ++i) p.push_back({edge, sgn * (-H + 2 * H * i / side), z});
    for (int i = 0; i < arc; ++i) {
      double a = sgn * std::numbers::pi / 2 + std::numbers::pi * i / arc;
      p.push_back({edge + W * std::cos(a), H * std::sin(a), z});
    }
    return p;
  };
  GenStack st;
  for (int k = 0; k < 2; ++k) {
    GenSection s{fmt::format("S{}", k), {}};
    s.contours.push_back({"C0", slab(-gap / 2, k * h, true), {}});
    s.contours.push_back({"C1", slab(gap / 2, k * h, false), {}});
    if (k == 1) s.contours[0].adj.push_back(auto_bridge(true, "C1"));
    st.push_back(std::move(s));
  }
  for (int k = 2; k < 4; ++k)
    st.push_back({fmt::format("S{}", k),
                  {{"C0", blob(0, 0, W + gap, H * 1.02, d.count(12, 40), k * h, d.phase(), 0.0, nullptr)}}});
  return st;
}

// A torus lying on its side (axis along y, radii R > r), cut by planes of
// constant z: one contour near each end, two in the middle. Where one
// becomes two, the two are joined toward the one by a bridge at their inner
// points: ADJPREV at the bottom, ADJNEXT at the top. Genus 1.
inline GenStack torus_scene(SceneDice& d) {
  double R = d.real(2.5, 4), r = d.real(0.6, 0.9) * (R / 2.5);
  int n = d.count(10, 32), slices = d.count(6, 10);
  double zmax = (R + r) * 0.92;
  GenStack st;
  std::vector<double> zs;
  for (int k = 0; k < slices; ++k) zs.push_back(-zmax + 2 * zmax * k / (slices - 1));
  // Make sure at least one slice is a single blob at each end.
  if (std::fabs(zs[1]) < R - r) zs[1] = -(R - r) - 0.5 * (zmax - (R - r));
  if (std::fabs(zs[slices - 2]) < R - r) zs[slices - 2] = (R - r) + 0.5 * (zmax - (R - r));
  std::vector<bool> two(slices);
  for (int k = 0; k < slices; ++k) two[k] = std::fabs(zs[k]) < R - r;
  for (int k = 0; k < slices; ++k) {
    double c = zs[k];
    GenSection s{fmt::format("S{}", k), {}};
    if (two[k]) {
      std::vector<Vec3> right, left;
      for (int i = 0; i < n; ++i) {
        double phi = 2 * std::numbers::pi * i / n;
        double rho = R + r * std::cos(phi), y = r * std::sin(phi), x = std::sqrt(rho * rho - c * c);
        right.push_back({x, y, c});
        left.push_back({-x, -y, c});  // the mirror through the axis keeps it counter-clockwise
      }
      s.contours.push_back({"L", left, {}});
      s.contours.push_back({"R", right, {}});
      bool below_one = k > 0 && !two[k - 1], above_one = k + 1 < slices && !two[k + 1];
      std::uint32_t inner = static_cast<std::uint32_t>(n / 2);  // phi = pi: the innermost point
      if (below_one) s.contours[0].adj.push_back(bridge(false, "R", inner, inner));
      if (above_one) s.contours[0].adj.push_back(bridge(true, "R", inner, inner));
    } else {
      double phi0 = std::acos((std::fabs(c) - R) / r);
      std::vector<Vec3> p;
      for (int i = 0; i < n; ++i) {  // right half, y rising
        double phi = -phi0 + 2 * phi0 * i / n;
        double rho = R + r * std::cos(phi);
        p.push_back({std::sqrt(std::max(0.0, rho * rho - c * c)), r * std::sin(phi), c});
      }
      for (int i = 0; i < n; ++i) {  // left half, y falling
        double phi = phi0 - 2 * phi0 * i / n;
        double rho = R + r * std::cos(phi);
        p.push_back({-std::sqrt(std::max(0.0, rho * rho - c * c)), r * std::sin(phi), c});
      }
      s.contours.push_back({"L", p, {}});
    }
    st.push_back(std::move(s));
  }
  return st;
}

}  // namespace sdl::test
