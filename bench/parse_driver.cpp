// Parser throughput and memory. Generates a realistic stack (by default
// 2500 sections of two 200-point contours, coordinates with 7 significant
// digits, about 1,000,000 points and 35 MB) or reads the file given, parses
// it N times and prints MB/s and peak memory relative to the file size.
//
//   parse_driver [--runs N] [--sections N] [--points N] [FILE.sdl]
//
// Targets: >= 150 MB/s, peak RSS <= 3x the file size.
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "grammar/parser.hpp"
#include "passes/pass.hpp"

namespace {

double peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) * 1024.0;  // ru_maxrss is in KiB on Linux
}

// The machine is shared: CPU time of this thread is the steadier figure.
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

double current_rss_bytes() {
  std::ifstream statm("/proc/self/statm");
  double pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * 4096.0;
}

// Contours as a slicer would write them: wobbly closed curves, one point a
// line, a bridge now and then, a comment per section.
std::string generate(int sections, int points_per_contour) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> wobble(-0.05, 0.05);
  std::string out;
  out.reserve(static_cast<std::size_t>(sections) * 2 * static_cast<std::size_t>(points_per_contour) * 36);
  auto emit_contour = [&](const char* name, double cx, double cy, double z, double r, bool bridge) {
    fmt::format_to(std::back_inserter(out), "  {{ CONTOUR {} {}\n", name, points_per_contour);
    if (bridge) fmt::format_to(std::back_inserter(out), "    {{ ADJNEXT {{ left 0 {} }} }}\n", points_per_contour / 2);
    for (int i = 0; i < points_per_contour; ++i) {
      double a = 2 * M_PI * i / points_per_contour;
      double rr = r * (1 + wobble(rng));
      fmt::format_to(std::back_inserter(out), "    {{ {:.7g} {:.7g} {:.7g} }}\n", cx + rr * std::cos(a),
                     cy + rr * std::sin(a), z);
    }
    out += "  }\n";
  };
  for (int s = 0; s < sections; ++s) {
    double z = 12.5 + 0.8 * s;
    fmt::format_to(std::back_inserter(out), "{{ SECTION S{} 2  % slice at z = {:.4f}\n", s, z);
    emit_contour("left", -60.0 + std::sin(s * 0.01) * 5, 3.25, z, 41.5, false);
    emit_contour("right", 60.0, -3.25, z, 38.0, s % 50 == 0);
    out += "}\n";
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 5, sections = 2500, points = 200;
  std::string path;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
    else if (a == "--sections" && i + 1 < argc) sections = std::max(1, std::atoi(argv[++i]));
    else if (a == "--points" && i + 1 < argc) points = std::max(3, std::atoi(argv[++i]));
    else path = a;
  }

  std::string text;
  if (path.empty()) {
    text = generate(sections, points);
  } else {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "parse_driver: cannot read %s\n", path.c_str());
      return 1;
    }
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  const double size = static_cast<double>(text.size());
  sdl::SourceFile source(path.empty() ? "generated.sdl" : path, std::move(text));
  const double rss_before = current_rss_bytes();

  std::vector<double> seconds, cpu_seconds;
  std::size_t points_parsed = 0;
  double ast_peak = 0;
  sdl::ast::File file;
  for (int r = 0; r < runs; ++r) {
    sdl::DiagnosticEngine diags;
    file = {};
    auto t0 = std::chrono::steady_clock::now();
    double c0 = thread_cpu_seconds();
    file = sdl::parse_sdl(source, diags);
    double c1 = thread_cpu_seconds();
    auto t1 = std::chrono::steady_clock::now();
    seconds.push_back(std::chrono::duration<double>(t1 - t0).count());
    cpu_seconds.push_back(c1 - c0);
    ast_peak = std::max(ast_peak, current_rss_bytes() - rss_before);
    if (diags.has_errors()) {
      std::fprintf(stderr, "parse_driver: the input has %zu errors\n", diags.error_count());
      return 1;
    }
    points_parsed = 0;
    for (const auto& s : file.sections)
      for (const auto& c : s.contours) points_parsed += c.points.size();
  }
  // The checker over the same tree: counts, names, polygons, planarity,
  // self-intersections, nesting, section order.
  std::vector<double> check_seconds, check_cpu;
  std::size_t findings = 0;
  sdl::Unit unit;
  unit.source = &source;
  unit.ast = std::move(file);
  for (int r = 0; r < runs; ++r) {
    sdl::DiagnosticEngine diags;
    auto t0 = std::chrono::steady_clock::now();
    double c0 = thread_cpu_seconds();
    sdl::run_check(unit, sdl::CompileOptions{}, diags);
    check_cpu.push_back(thread_cpu_seconds() - c0);
    auto t1 = std::chrono::steady_clock::now();
    check_seconds.push_back(std::chrono::duration<double>(t1 - t0).count());
    findings = diags.diagnostics().size();
  }
  std::sort(check_seconds.begin(), check_seconds.end());
  std::sort(check_cpu.begin(), check_cpu.end());
  std::sort(seconds.begin(), seconds.end());
  std::sort(cpu_seconds.begin(), cpu_seconds.end());
  const double mb = size / 1e6;
  const double peak = peak_rss_bytes();
  fmt::print("file:        {:.1f} MB, {} points\n", mb, points_parsed);
  fmt::print("parse:       best {:.1f} MB/s, median {:.1f} MB/s wall clock ({} runs, best {:.3f} s)\n",
             mb / seconds.front(), mb / seconds[seconds.size() / 2], runs, seconds.front());
  fmt::print("parse CPU:   best {:.1f} MB/s, median {:.1f} MB/s of thread CPU time\n", mb / cpu_seconds.front(),
             mb / cpu_seconds[cpu_seconds.size() / 2]);
  fmt::print("check:       best {:.1f} MB/s, median {:.1f} MB/s wall clock (best {:.3f} s, {} diagnostics)\n",
             mb / check_seconds.front(), mb / check_seconds[check_seconds.size() / 2], check_seconds.front(),
             findings);
  fmt::print("check CPU:   best {:.1f} MB/s of thread CPU time\n", mb / check_cpu.front());
  fmt::print("peak RSS:    {:.1f} MB = {:.2f}x the file (whole process: text, tree, runtime)\n", peak / 1e6,
             peak / size);
  fmt::print("tree alone:  {:.1f} MB = {:.2f}x the file (RSS growth while the tree is alive)\n", ast_peak / 1e6,
             ast_peak / size);
  return 0;
}
