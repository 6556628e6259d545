// Branching end to end: a binary tree of vessels, built section by section
// (each vessel widens, splits into two joined by an ADJPREV bridge, and the
// two move apart), compiled in-process by sdl::run_driver to a checked PLY.
// Prints the stack's size, the seconds and the mesh size.
//   branching_driver [depth=8] [points=24] [repeats=3]
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "compiler/driver.hpp"

namespace {

struct Vessel {
  std::string name;
  double x;  // final centre at its level
};

void contour(std::string& out, const std::string& name, double cx, double rx, int n, double z,
             const std::string& adj = {}) {
  out += fmt::format("  {{ CONTOUR {} {}\n", name, n);
  for (int i = 0; i < n; ++i) {
    double a = 2 * std::numbers::pi * i / n;
    out += fmt::format("    {{ {:.6g} {:.6g} {:.6g} }}\n", cx + rx * std::cos(a), std::sin(a), z);
  }
  if (!adj.empty()) out += "    " + adj + "\n";
  out += "  }\n";
}

// depth levels of splits: 2^depth - 1 branch points.
std::string tree(int depth, int n, std::size_t& sections, std::size_t& contours) {
  const double width = 3.0 * std::pow(2.0, depth);
  std::vector<Vessel> level{{"v0", width / 2}};
  int next_id = 1;
  std::string out;
  double z = 0;
  sections = contours = 0;
  auto section = [&](auto&& body) {
    out += fmt::format("{{ SECTION S{} \n", sections++);
    body();
    out += "}\n";
  };
  section([&] {
    for (const auto& v : level) contour(out, v.name, v.x, 1, n, z), ++contours;
  });
  for (int d = 0; d < depth; ++d) {
    z += 1;
    section([&] {  // each vessel widens before it splits
      for (const auto& v : level) contour(out, v.name, v.x, 2.2, n, z), ++contours;
    });
    std::vector<Vessel> children;
    const double offset = width / std::pow(2.0, d + 2);
    for (const auto& v : level) {
      children.push_back({v.name, v.x - offset});
      children.push_back({fmt::format("v{}", next_id++), v.x + offset});
    }
    z += 1;
    section([&] {  // the split: the two children side by side, bridged
      for (std::size_t i = 0; i < children.size(); i += 2) {
        const double cx = (children[i].x + children[i + 1].x) / 2;
        // Point n/2 is the leftmost of a contour, point 0 the rightmost.
        contour(out, children[i].name, cx - 1.1, 1, n, z,
                fmt::format("{{ ADJPREV {{ {} 0 {} }} }}", children[i + 1].name, n / 2));
        contour(out, children[i + 1].name, cx + 1.1, 1, n, z);
        contours += 2;
      }
    });
    z += std::max(1.0, offset / 2);  // the children move apart, not too steeply
    section([&] {
      for (const auto& c : children) contour(out, c.name, c.x, 1, n, z), ++contours;
    });
    level = std::move(children);
  }
  z += 1;
  section([&] {
    for (const auto& v : level) contour(out, v.name, v.x, 1, n, z), ++contours;
  });
  return out;  // section counts are optional and left out
}

}  // namespace

int main(int argc, char** argv) {
  const int depth = argc > 1 ? std::atoi(argv[1]) : 8;
  const int points = argc > 2 ? std::atoi(argv[2]) : 24;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 3;
  std::size_t sections = 0, contours = 0;
  const std::string text = tree(depth, points, sections, contours);
  fmt::print("tree: depth {}, {} branch points, {} sections, {} contours, {} points, {:.1f} MB of SDL\n", depth,
             (1 << depth) - 1, sections, contours, contours * static_cast<std::size_t>(points),
             static_cast<double>(text.size()) / 1e6);
  for (const char* emit : {"ply", "none"}) {
    double best = 1e300;
    std::string stats;
    for (int r = 0; r < repeats; ++r) {
      std::istringstream in(text);
      std::ostringstream out, err;
      auto t0 = std::chrono::steady_clock::now();
      const bool ply = emit == std::string("ply");
      std::vector<std::string> args{"-", "--emit", emit, "--stats", "-Wno-isolated-contour"};
      if (ply) args.insert(args.end(), {"-o", "-"});  // the mesh to `out`, the report to `err`
      int code = sdl::run_driver(args, in, out, err);
      double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (code != 0) {
        fmt::print(stderr, "compile failed ({}):\n{}\n", code, err.str().substr(0, 2000));
        return 1;
      }
      best = std::min(best, s);
      stats = ply ? err.str() : out.str();
    }
    auto line = stats.substr(0, stats.find('\n'));
    auto topo = stats.find("topology:");
    fmt::print("emit={:<4} best of {}: {:.3f} s   {}   {}\n", emit, repeats, best, line,
               topo == std::string::npos ? "" : stats.substr(topo, stats.find('\n', topo) - topo));
  }
}
