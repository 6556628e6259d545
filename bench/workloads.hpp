// The three workloads of issue 13, generated in-process as SDL text, each by
// name (names and bridges as a tracer would write them) or anonymous (every
// contour named by its index in the section, no bridges: what --infer sees
// in files from tools that keep no correspondence):
//   tube   one wavy tube, 2000 sections x 400 points (bench/wavy_tube.hpp);
//   tree   a vessel tree of 8 levels of binary branching (256 leaves), 20
//          sections a level, 511 vessels = 10,220 circles of 33 points;
//   bundle 100 parallel wavy tubes on a 10 x 10 grid, 200 sections x 100 points.
#pragma once
#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "bench/wavy_tube.hpp"

namespace sdl::bench {

struct Ring {
  std::string name;
  std::vector<Vec3> points;
  std::string bridge;  // an ADJPREV/ADJNEXT item, or empty
};

// Sections of named rings to SDL; `anonymous` renames and drops bridges.
inline std::string rings_sdl(const std::vector<std::vector<Ring>>& sections, bool anonymous) {
  std::string out;
  std::size_t points = 0;
  for (const auto& s : sections)
    for (const auto& r : s) points += r.points.size();
  out.reserve(points * 40);
  for (std::size_t s = 0; s < sections.size(); ++s) {
    fmt::format_to(std::back_inserter(out), "{{ SECTION S{} {}\n", s, sections[s].size());
    for (std::size_t c = 0; c < sections[s].size(); ++c) {
      const Ring& r = sections[s][c];
      const std::string name = anonymous ? fmt::format("c{}", c) : r.name;
      fmt::format_to(std::back_inserter(out), "  {{ CONTOUR {} {}\n", name, r.points.size());
      for (const Vec3& p : r.points)
        fmt::format_to(std::back_inserter(out), "    {{ {:.7g} {:.7g} {:.7g} }}\n", p.x, p.y, p.z);
      if (!anonymous && !r.bridge.empty()) fmt::format_to(std::back_inserter(out), "    {}\n", r.bridge);
      out += "  }\n";
    }
    out += "}\n";
  }
  return out;
}

inline std::vector<Vec3> ellipse_ring(double cx, double cy, double rx, double ry, int n, double z) {
  std::vector<Vec3> ring;
  ring.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    ring.push_back({cx + rx * std::cos(a), cy + ry * std::sin(a), z});
  }
  return ring;
}

// Each vessel spans `per_level` sections: it starts beside its sibling
// (joined to it by an ADJPREV bridge toward the parent, which widens into an
// ellipse over the pair in its last section), then moves out to its place.
inline std::string vessel_tree_sdl(bool anonymous, int depth = 8, int per_level = 20, int points = 33) {
  struct Vessel {
    std::string name;
    double from, to;  // centre x in the vessel's first and last section
  };
  const double width = 3.0 * std::pow(2.0, depth);
  std::vector<Vessel> level{{"v0", width / 2, width / 2}};
  std::vector<std::vector<Ring>> sections;
  int next_id = 1;
  double z = 0;
  for (int d = 0; d <= depth; ++d) {
    // Spacing so that a moving vessel rises at least half as fast as it moves.
    const double move = std::abs(level.front().to - level.front().from);
    const double dz = std::max(1.0, 2 * 1.6 * move / (per_level - 1));
    for (int k = 0; k < per_level; ++k, z += dz) {
      std::vector<Ring> rings;
      const double t = static_cast<double>(k) / (per_level - 1);
      for (std::size_t v = 0; v < level.size(); ++v) {
        const Vessel& ves = level[v];
        const double x = ves.from + (ves.to - ves.from) * std::min(1.0, 1.6 * t);
        const bool widen = d < depth && k == per_level - 1;
        Ring r{ves.name, ellipse_ring(x, 0, widen ? 2.2 : 1, 1, points, z), {}};
        // The first section of a sibling pair: the left one bridged to the right.
        if (d > 0 && k == 0 && v % 2 == 0)
          r.bridge = fmt::format("{{ ADJPREV {{ {} 0 {} }} }}", level[v + 1].name, points / 2);
        rings.push_back(std::move(r));
      }
      sections.push_back(std::move(rings));
    }
    if (d == depth) break;
    std::vector<Vessel> children;
    const double next = width / std::pow(2.0, d + 3);
    for (const auto& v : level) {
      children.push_back({v.name, v.to - 1.1, v.to - next * 2});
      children.push_back({fmt::format("v{}", next_id++), v.to + 1.1, v.to + next * 2});
    }
    level = std::move(children);
  }
  return rings_sdl(sections, anonymous);
}

// A grid of `side` x `side` wavy tubes, spaced wide enough never to touch.
inline std::string tube_bundle_sdl(bool anonymous, int side = 10, int sections = 200, int points = 100) {
  std::vector<std::vector<Ring>> out(static_cast<std::size_t>(sections));
  for (int s = 0; s < sections; ++s) {
    const auto base = wavy_tube_ring(s, sections, points);
    for (int i = 0; i < side * side; ++i) {
      Ring r{fmt::format("t{}", i), base, {}};
      const double ox = 50.0 * (i % side), oy = 50.0 * (i / side);
      for (Vec3& p : r.points) p.x += ox, p.y += oy;
      out[static_cast<std::size_t>(s)].push_back(std::move(r));
    }
  }
  return rings_sdl(out, anonymous);
}

inline std::string wavy_tube_workload_sdl(bool anonymous) {
  std::string text = wavy_tube_sdl(2000, 400);
  if (!anonymous) return text;
  // One contour a section: the only change is its name.
  std::string out;
  out.reserve(text.size());
  const std::string from = "CONTOUR tube ", to = "CONTOUR c0 ";
  std::size_t at = 0;
  for (std::size_t hit; (hit = text.find(from, at)) != std::string::npos; at = hit + from.size())
    out.append(text, at, hit - at) += to;
  out.append(text, at);
  return out;
}

}  // namespace sdl::bench
