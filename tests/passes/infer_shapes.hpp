// Generated stacks with known correspondence for the inference tests and
// bench/infer_driver.cpp: tree-like vessels with two levels of branching, a
// forest of separate blobs, an oblique thin tube, a torus on its side, a Y
// and an X. Deterministic; contours of one section never touch.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <numbers>
#include <numeric>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "runtime/correspondence/correspondence.hpp"

namespace sdl::test {

using TrueLink = std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>;  // (k, lower, upper)

struct GenStack {
  std::string name;
  CorrStack stack;
  std::set<TrueLink> truth;
  int genus = 0;  // of the whole surface when every true link is tiled

  std::uint32_t add(std::uint32_t k, std::vector<Vec2> ring) {
    while (stack.rings.size() <= k) {
      stack.rings.emplace_back();
      stack.heights.push_back(static_cast<double>(stack.heights.size()));
    }
    stack.rings[k].push_back(std::move(ring));
    return static_cast<std::uint32_t>(stack.rings[k].size() - 1);
  }
  void link(std::uint32_t k, std::uint32_t lo, std::uint32_t hi) { truth.insert({k, lo, hi}); }
};

// A slightly wobbly ellipse, counter-clockwise.
inline std::vector<Vec2> blob(Vec2 c, double a, double b, double angle = 0, int n = 20, double phase = 0) {
  std::vector<Vec2> r;
  const double ca = std::cos(angle), sa = std::sin(angle);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n;
    const double w = 1 + 0.04 * std::cos(3 * t + phase);
    const double x = a * w * std::cos(t), y = b * w * std::sin(t);
    r.push_back({c.x + ca * x - sa * y, c.y + sa * x + ca * y});
  }
  return r;
}

// A tube from section k0 to k1 (inclusive) moving by v per section; returns
// the contour index per section and records its links.
inline std::vector<std::uint32_t> tube(GenStack& g, std::uint32_t k0, std::uint32_t k1, Vec2 c0, Vec2 v, double a,
                                       double b, int n = 20) {
  std::vector<std::uint32_t> idx;
  for (std::uint32_t k = k0; k <= k1; ++k) {
    const double s = static_cast<double>(k - k0);
    idx.push_back(g.add(k, blob(c0 + s * v, a, b, 0, n, 0.7 * k)));
    if (k > k0) g.link(k - 1, idx[idx.size() - 2], idx.back());
  }
  return idx;
}

inline GenStack tree_shape() {
  GenStack g;
  g.name = "tree";
  auto trunk = tube(g, 0, 3, {0, 0}, {0, 0}, 2, 1.9, 24);
  auto left = tube(g, 4, 7, {-1.7, 0}, {-0.5, 0}, 1.4, 1.3);
  auto right = tube(g, 4, 11, {1.7, 0}, {0.4, 0}, 1.4, 1.3);
  g.link(3, trunk.back(), left.front());
  g.link(3, trunk.back(), right.front());
  auto ll = tube(g, 8, 11, {-3.2, -1.2}, {-0.1, -0.4}, 0.95, 0.9, 16);
  auto lr = tube(g, 8, 11, {-3.2, 1.2}, {-0.1, 0.4}, 0.95, 0.9, 16);
  g.link(7, left.back(), ll.front());
  g.link(7, left.back(), lr.front());
  return g;
}

inline GenStack forest_shape() {
  GenStack g;
  g.name = "forest";
  for (int i = 0; i < 30; ++i) {
    const Vec2 c{10.0 * (i % 6), 10.0 * (i / 6)};
    const double r = 1 + 0.3 * (i % 3);
    const auto k0 = static_cast<std::uint32_t>(i % 5), k1 = k0 + 2 + static_cast<std::uint32_t>(i % 6);
    tube(g, k0, k1, c, {0.1 * (i % 3), -0.1 * (i % 2)}, r, 0.8 * r, 14 + i % 7);
  }
  return g;
}

inline GenStack oblique_shape() {
  GenStack g;
  g.name = "oblique";
  // Shifts of 1.25 diameters a section: consecutive contours do not overlap.
  tube(g, 0, 11, {0, 0}, {1.1, 0.6}, 0.5, 0.4, 12);
  return g;
}

inline GenStack torus_shape() {
  GenStack g;
  g.name = "torus";
  g.genus = 1;
  const auto bottom = g.add(0, blob({0, 0}, 2.6, 0.8, 0, 28));
  const double xs[] = {1.7, 1.85, 1.9, 1.85, 1.7};
  std::uint32_t l = 0, r = 0;
  for (std::uint32_t k = 1; k <= 5; ++k) {
    const auto nl = g.add(k, blob({-xs[k - 1], 0}, 0.8, 0.75, 0, 16, k));
    const auto nr = g.add(k, blob({xs[k - 1], 0}, 0.8, 0.75, 0, 16, -double(k)));
    if (k == 1) g.link(0, bottom, nl), g.link(0, bottom, nr);
    else g.link(k - 1, l, nl), g.link(k - 1, r, nr);
    l = nl, r = nr;
  }
  const auto top = g.add(6, blob({0, 0}, 2.6, 0.8, 0, 28, 1));
  g.link(5, l, top), g.link(5, r, top);
  return g;
}

inline GenStack y_shape() {
  GenStack g;
  g.name = "Y";
  auto trunk = tube(g, 0, 4, {0, 0}, {0, 0.1}, 1.5, 1.4);
  auto a = tube(g, 5, 10, {-1.5, 0.5}, {-0.5, 0}, 1, 0.95, 16);
  auto b = tube(g, 5, 10, {1.5, 0.5}, {0.5, 0}, 1, 0.95, 16);
  g.link(4, trunk.back(), a.front());
  g.link(4, trunk.back(), b.front());
  return g;
}

inline GenStack x_shape() {
  GenStack g;
  g.name = "X";
  auto a = tube(g, 0, 3, {-3.6, 0}, {0.6, 0}, 1, 0.95, 16);
  auto b = tube(g, 0, 3, {3.6, 0}, {-0.6, 0}, 1, 0.95, 16);
  auto mid = tube(g, 4, 5, {0, 0}, {0, 0}, 2.8, 1.1, 28);
  auto c = tube(g, 6, 9, {-1.8, 0}, {-0.6, 0}, 1, 0.95, 16);
  auto d = tube(g, 6, 9, {1.8, 0}, {0.6, 0}, 1, 0.95, 16);
  g.link(3, a.back(), mid.front()), g.link(3, b.back(), mid.front());
  g.link(5, mid.back(), c.front()), g.link(5, mid.back(), d.front());
  return g;
}

// A trunk whose two branches swing out 4 diameters a section for five
// sections (no method links those: mst's span is 2 diameters, and they do
// not overlap), then run straight up. What link_moving is for.
inline GenStack swing_shape() {
  GenStack g;
  g.name = "swing";
  auto trunk = tube(g, 0, 3, {0, 0}, {0, 0}, 2.6, 2.4, 24);
  for (double side : {-1.0, 1.0}) {
    auto out = tube(g, 4, 9, {side * 1.4, 0}, {side * 4.0, 0}, 1, 0.95, 16);
    auto up = tube(g, 10, 13, {side * 1.4 + side * 4.0 * 6, 0}, {0, 0}, 1, 0.95, 16);
    g.link(3, trunk.back(), out.front());
    g.link(9, out.back(), up.front());
  }
  return g;
}

inline std::vector<GenStack> all_shapes() {
  return {tree_shape(), forest_shape(), oblique_shape(), torus_shape(), y_shape(), x_shape()};
}

// The same stack with each section's contours in another order; perm[k][new] = old.
inline GenStack shuffled(const GenStack& g, std::uint32_t seed, std::vector<std::vector<std::uint32_t>>& perm) {
  GenStack s = g;
  perm.assign(g.stack.rings.size(), {});
  std::uint32_t x = seed * 2654435761u + 1;
  for (std::size_t k = 0; k < g.stack.rings.size(); ++k) {
    auto& p = perm[k];
    p.resize(g.stack.rings[k].size());
    std::iota(p.begin(), p.end(), 0u);
    for (std::size_t i = p.size(); i > 1; --i) {
      x = x * 1664525u + 1013904223u;
      std::swap(p[i - 1], p[(x >> 8) % i]);
    }
    for (std::size_t i = 0; i < p.size(); ++i) s.stack.rings[k][i] = g.stack.rings[k][p[i]];
  }
  return s;
}

// SDL text; names: "unique" (one name per contour), "same" (all share one).
inline std::string to_sdl(const GenStack& g, const std::string& names = "unique") {
  std::string out = fmt::format("% generated stack '{}'\n", g.name);
  for (std::size_t k = 0; k < g.stack.rings.size(); ++k) {
    out += fmt::format("{{ SECTION S{} {}\n", k, g.stack.rings[k].size());
    for (std::size_t i = 0; i < g.stack.rings[k].size(); ++i) {
      const auto& r = g.stack.rings[k][i];
      out += fmt::format("  {{ CONTOUR {} {}\n", names == "same" ? std::string("x") : fmt::format("s{}c{}", k, i),
                         r.size());
      for (auto p : r) out += fmt::format("    {{ {} {} {} }}\n", p.x, p.y, g.stack.heights[k]);
      out += "  }\n";
    }
    out += "}\n";
  }
  return out;
}

struct Score {
  std::size_t inferred = 0, truth = 0, correct = 0;
  double precision() const { return inferred ? double(correct) / double(inferred) : 1.0; }
  double recall() const { return truth ? double(correct) / double(truth) : 1.0; }
};
inline Score score(const GenStack& g, const CorrResult& r) {
  Score s;
  s.truth = g.truth.size();
  s.inferred = r.links.size();
  for (const auto& l : r.links) s.correct += g.truth.count({l.section, l.lower, l.upper});
  return s;
}

}  // namespace sdl::test
