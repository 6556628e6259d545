// The back half of a compilation, alone: the mesh checker and the writers on
// the mesh of bench/tube_driver's long wavy tube (built once with sdlc), each
// timed with process CPU and wall time, the checker per thread count.
//
//   mesh_driver [--sections N] [--points N] [--runs N]
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "compiler/driver.hpp"
#include "compiler/files.hpp"
#include "runtime/layered_check.hpp"
#include "runtime/mesh_check.hpp"
#include "runtime/mesh_io.hpp"

namespace {

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

// The same stack as bench/tube_driver.cpp.
std::string generate(int sections, int points) {
  std::string out;
  constexpr double pi = std::numbers::pi;
  for (int s = 0; s < sections; ++s) {
    const double u = static_cast<double>(s) / sections;
    const double z = 0.05 * s;
    const double radius = 10 * (1 + 0.3 * std::sin(2 * pi * 3 * u) + 0.1 * std::sin(2 * pi * 11 * u));
    const double cx = 4 * std::sin(2 * pi * 2 * u), cy = 3 * std::cos(2 * pi * 1.5 * u);
    const double twist = 0.002 * s;
    const double lobes = 0.2 + 0.05 * std::sin(2 * pi * 5 * u);
    const double wob = 2 * pi * 7 * u;
    fmt::format_to(std::back_inserter(out), "{{ SECTION S{} 1\n  {{ CONTOUR tube {}\n", s, points);
    for (int i = 0; i < points; ++i) {
      const double a = 2 * pi * i / points;
      const double t = a + 0.1 * std::sin(3 * a + wob);
      const double r = radius * (1 + lobes * std::sin(5 * t + wob) + 0.04 * std::sin(13 * t - wob));
      fmt::format_to(std::back_inserter(out), "    {{ {:.7g} {:.7g} {:.7g} }}\n", cx + r * std::cos(t + twist),
                     cy + 0.85 * r * std::sin(t + twist), z);
    }
    out += "  }\n}\n";
  }
  return out;
}

void time(const char* what, int runs, const std::function<void()>& f) {
  double wall = 1e300, cpu = 1e300;
  for (int i = 0; i < runs; ++i) {
    const double w0 = wall_seconds(), c0 = process_cpu_seconds();
    f();
    wall = std::min(wall, wall_seconds() - w0);
    cpu = std::min(cpu, process_cpu_seconds() - c0);
  }
  std::printf("  %-44s %7.3f s (%.3f)\n", what, wall, cpu);
}

}  // namespace

int main(int argc, char** argv) {
  int sections = 2000, points = 400, runs = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--sections")) sections = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--points")) points = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--runs")) runs = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: mesh_driver [--sections N] [--points N] [--runs N]\n");
      return 2;
    }
  }
  const auto dir = std::filesystem::temp_directory_path() / fmt::format("sdlc_mesh_driver_{}", ::getpid());
  std::filesystem::create_directories(dir);
  const std::string in = (dir / "in.sdl").string(), ply = (dir / "out.ply").string();
  std::ofstream(in, std::ios::binary) << generate(sections, points);
  {
    std::istringstream cin;
    std::ostringstream cout, cerr;
    if (sdl::run_driver({in, "-o", ply, "--search=fixed-start"}, cin, cout, cerr) != 0) {
      std::fprintf(stderr, "sdlc failed:\n%s", cerr.str().c_str());
      return 1;
    }
  }
  std::ifstream f(ply, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(f), {}};
  std::string error;
  const auto mesh = sdl::read_ply(bytes, error);
  if (!mesh) {
    std::fprintf(stderr, "reading %s: %s\n", ply.c_str(), error.c_str());
    return 1;
  }
  std::printf("tube mesh: %d sections x %d points, %zu vertices, %zu triangles; best of %d runs; wall s (process "
              "CPU s)\n",
              sections, points, mesh->positions.size(), mesh->triangles.size(), runs);
  for (unsigned threads : {1u, 2u}) {
    for (bool si : {false, true}) {
      sdl::MeshCheckOptions o;
      o.check_self_intersections = si;
      o.threads = threads;
      std::size_t hits = 0;
      time(fmt::format("check_mesh, {} thread{}, self-intersections {}", threads, threads == 1 ? "" : "s",
                       si ? "on" : "off")
               .c_str(),
           runs, [&] { hits += sdl::check_mesh(*mesh, o).self_intersections; });
      if (hits) std::printf("    (%zu self-intersections)\n", hits / static_cast<std::size_t>(runs));
    }
  }
  for (unsigned threads : {1u, 2u}) {
    bool proven = false;
    time(fmt::format("proven_free_of_self_intersections, {} thread{}", threads, threads == 1 ? "" : "s").c_str(), runs,
         [&] { proven = sdl::proven_free_of_self_intersections(*mesh, threads); });
    std::printf("    (%s)\n", proven ? "proven" : "not proven");
  }
  std::size_t sink = 0;
  time("compact_mesh", runs, [&] { sink += sdl::compact_mesh(*mesh).triangles.size(); });
  std::string out;
  time("write_ply binary", runs, [&] { out = sdl::write_ply(*mesh); });
  std::printf("    (%.1f MB)\n", static_cast<double>(out.size()) / 1e6);
  std::ostringstream sink_stream;
  time("write_output (binary PLY to a file)", runs, [&] {
    std::string e;
    if (!sdl::write_output((dir / "w.ply").string(), out, sink_stream, e)) std::fprintf(stderr, "%s\n", e.c_str());
  });
  sdl::PlyOptions ascii;
  ascii.encoding = sdl::PlyEncoding::Ascii;
  time("write_ply ascii", runs, [&] { out = sdl::write_ply(*mesh, ascii); });
  std::printf("    (%.1f MB)\n", static_cast<double>(out.size()) / 1e6);
  time("write_obj", runs, [&] { out = sdl::write_obj(*mesh); });
  std::printf("    (%.1f MB)\n", static_cast<double>(out.size()) / 1e6);
  std::filesystem::remove_all(dir);
  return sink == 0;
}
