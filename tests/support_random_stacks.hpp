// Random plausible stacks of contours, for robustness tests and
// bench/robust_driver: blobs that drift, split, merge, touch, nest and die,
// 3 to 200 points, smooth or jagged, at scales from 1e-6 to 1e6. Each case
// is SDL text (one contour name per blob lineage, so by-name and inferred
// correspondence both have something to work on) and the outcome of
// compiling it is classified the way a user would see it.
#pragma once
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "tests/support_pipeline.hpp"

namespace sdl::test {

struct RandomBlob {
  double x = 0, y = 0, r = 1;   // centre and mean radius
  double vx = 0, vy = 0;        // drift per section
  int points = 20;
  bool jagged = false;
  std::uint32_t seed = 0;       // shape of its radius function
  std::string name;
  bool hole = false;            // nested inside its parent: a hole
};

// A star-shaped ring around the blob's centre: simple by construction.
inline std::vector<Vec2> blob_ring(const RandomBlob& b, std::mt19937& rng) {
  std::mt19937 shape(b.seed);
  std::uniform_real_distribution<double> u(0, 1);
  double amp[3], phase[3];
  for (int k = 0; k < 3; ++k) amp[k] = 0.12 * u(shape) / (k + 1), phase[k] = 6.283185307179586 * u(shape);
  std::vector<Vec2> out;
  for (int i = 0; i < b.points; ++i) {
    double t = 6.283185307179586 * i / b.points;
    double rr = 1;
    for (int k = 0; k < 3; ++k) rr += amp[k] * std::sin((k + 2) * t + phase[k]);
    if (b.jagged) rr *= 0.85 + 0.3 * u(rng);
    out.push_back({b.x + b.r * rr * std::cos(t), b.y + b.r * rr * std::sin(t)});
  }
  if (b.hole) std::reverse(out.begin(), out.end());
  return out;
}

struct RandomStack {
  std::string sdl;
  std::string description;
};

// One stack from a seed: 3 to 12 sections, 1 to 4 starting blobs.
inline RandomStack random_stack(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  const double scale = std::pow(10.0, pick(-6, 6));
  const int nsec = pick(3, 12);
  const double dz = 0.5 + u(rng);
  int next_name = 0;
  std::vector<RandomBlob> blobs;
  auto make = [&](double x, double y, double r) {
    RandomBlob b;
    b.x = x, b.y = y, b.r = r;
    b.vx = 0.3 * (u(rng) - 0.5), b.vy = 0.3 * (u(rng) - 0.5);
    int kind = pick(0, 3);
    b.points = kind == 0 ? pick(3, 8) : kind == 1 ? pick(8, 40) : kind == 2 ? pick(40, 120) : pick(120, 200);
    b.jagged = u(rng) < 0.3;
    b.seed = static_cast<std::uint32_t>(rng());
    b.name = fmt::format("b{}", next_name++);
    return b;
  };
  const int start = pick(1, 4);
  for (int i = 0; i < start; ++i) blobs.push_back(make(4.0 * i, 3.0 * (u(rng) - 0.5), 1 + u(rng)));
  std::string events;
  std::string text;
  for (int k = 0; k < nsec; ++k) {
    // Events between sections: split, merge, die, nest a hole, touch.
    if (k > 0) {
      std::vector<RandomBlob> next;
      for (std::size_t i = 0; i < blobs.size(); ++i) {
        RandomBlob b = blobs[i];
        double e = u(rng);
        if (b.hole) {
          if (e < 0.2) continue;  // the hole closes
          next.push_back(b);
          continue;
        }
        if (e < 0.06 && blobs.size() > 1) {
          events += "die ";
          continue;
        }
        if (e < 0.16 && b.r > 0.6) {  // split into two, apart
          RandomBlob a = b, c = make(b.x + 0.6 * b.r, b.y, 0.45 * b.r);
          a.r *= 0.45, a.x -= 0.6 * b.r;
          c.name = b.name + "s";
          next.push_back(a), next.push_back(c);
          events += "split ";
          continue;
        }
        if (e < 0.22) {  // a hole opens in it
          RandomBlob h = make(b.x, b.y, 0.3 * b.r);
          h.hole = true, h.vx = b.vx, h.vy = b.vy;
          h.points = std::max(3, b.points / 2);
          h.name = b.name + "h";
          next.push_back(b), next.push_back(h);
          events += "nest ";
          continue;
        }
        b.x += b.vx, b.y += b.vy, b.r *= 0.85 + 0.3 * u(rng);
        next.push_back(b);
      }
      // Merge: two outer blobs close together become one.
      for (std::size_t i = 0; i + 1 < next.size(); ++i) {
        auto& a = next[i];
        auto& b = next[i + 1];
        if (a.hole || b.hole) continue;
        double d = std::hypot(a.x - b.x, a.y - b.y);
        if (d < 1.2 * (a.r + b.r) && u(rng) < 0.5) {
          a.x = 0.5 * (a.x + b.x), a.y = 0.5 * (a.y + b.y), a.r = 0.5 * d + 0.5 * std::max(a.r, b.r);
          next.erase(next.begin() + static_cast<std::ptrdiff_t>(i + 1));
          events += "merge ";
        }
      }
      if (u(rng) < 0.05 && next.size() >= 2 && !next[0].hole && !next[1].hole) {  // two blobs touch
        double d = std::hypot(next[0].x - next[1].x, next[0].y - next[1].y);
        if (d > 0) next[1].r = std::max(0.1, d - next[0].r);
        events += "touch ";
      }
      blobs = std::move(next);
    }
    // Holes follow their parent: keep them inside it or drop them.
    std::vector<std::vector<Vec2>> rings;
    std::vector<std::string> names;
    for (std::size_t i = 0; i < blobs.size(); ++i) {
      if (blobs[i].hole) {
        const RandomBlob* parent = i > 0 && !blobs[i - 1].hole ? &blobs[i - 1] : nullptr;
        if (!parent) continue;
        blobs[i].x = parent->x, blobs[i].y = parent->y, blobs[i].r = 0.3 * parent->r;
      }
      rings.push_back(blob_ring(blobs[i], rng));
      names.push_back(blobs[i].name);
    }
    std::map<std::string, int> used;
    text += fmt::format("{{ SECTION S{} {}\n", k, rings.size());
    for (std::size_t i = 0; i < rings.size(); ++i) {
      std::string name = names[i];
      if (used[name]++) name += fmt::format("_{}", used[name]);
      text += fmt::format("  {{ CONTOUR {} {}\n", name, rings[i].size());
      for (auto p : rings[i]) text += fmt::format("    {{ {} {} {} }}\n", p.x * scale, p.y * scale, k * dz * scale);
      text += "  }\n";
    }
    text += "}\n";
  }
  return {text, fmt::format("seed {} scale {:g}, {} sections; {}", seed, scale, nsec, events)};
}

// What compiling a case gives, as a user sees it (mesh_pipeline).
enum class Outcome { Compiled, InputError, MeshInvalid, InternalError };

struct Classified {
  Outcome outcome = Outcome::Compiled;
  std::string code;  // the first error's code, for input errors
  std::string diagnostics;
};

inline Classified classify(const std::string& sdl, const CompileOptions& options) {
  Classified c;
  try {
    auto r = compile_in_process(sdl, options, mesh_pipeline());
    c.diagnostics = r.diagnostics;
    if (r.ok) return c;
    auto at = r.diagnostics.find("error: ");
    auto open = r.diagnostics.find('[', at);
    auto close = r.diagnostics.find(']', open);
    c.code = open == std::string::npos ? "?" : r.diagnostics.substr(open + 1, close - open - 1);
    c.outcome = r.diagnostics.find("[mesh-invalid]") != std::string::npos ? Outcome::MeshInvalid : Outcome::InputError;
    if (c.outcome == Outcome::MeshInvalid) c.code = "mesh-invalid";
    if (r.diagnostics.find("internal error") != std::string::npos) c.outcome = Outcome::InternalError;
  } catch (const std::exception& e) {
    c.outcome = Outcome::InternalError;
    c.diagnostics = e.what();
  }
  return c;
}

}  // namespace sdl::test
