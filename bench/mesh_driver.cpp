// The back half of a compilation, alone: the mesh checker and the writers on
// the mesh of bench/tube_driver's long wavy tube (built once with sdlc), or
// of any SDL file with --sdl, each timed with process CPU and wall time, the
// checker per thread count; with how much the layered proof leaves open.
//
//   mesh_driver [--sections N] [--points N] [--runs N] [--sdl FILE] [--infer MODE]
//
// --infer passes --infer=MODE to sdlc (anonymous input: what --infer=auto
// makes of it, not the by-name links of its local contour names).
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

#include "bench/wavy_tube.hpp"
#include "compiler/pipeline.hpp"
#include "compiler/driver.hpp"
#include "compiler/files.hpp"
#include "runtime/mesh/layered_check.hpp"
#include "runtime/mesh/mesh_check.hpp"
#include "runtime/mesh/mesh_io.hpp"

namespace {

void time(const char* what, int runs, const std::function<void()>& f) {
  double wall = 1e300, cpu = 1e300;
  for (int i = 0; i < runs; ++i) {
    const double w0 = sdl::wall_clock(), c0 = sdl::process_cpu_clock();
    f();
    wall = std::min(wall, sdl::wall_clock() - w0);
    cpu = std::min(cpu, sdl::process_cpu_clock() - c0);
  }
  std::printf("  %-44s %7.3f s (%.3f)\n", what, wall, cpu);
}

}  // namespace

int main(int argc, char** argv) {
  int sections = 2000, points = 400, runs = 3;
  std::string sdl_file, infer;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--sections")) sections = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--points")) points = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--runs")) runs = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--sdl")) sdl_file = argv[i + 1];
    else if (!std::strcmp(argv[i], "--infer")) infer = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: mesh_driver [--sections N] [--points N] [--runs N] [--sdl FILE] [--infer MODE]\n");
      return 2;
    }
  }
  const auto dir = std::filesystem::temp_directory_path() / fmt::format("sdlc_mesh_driver_{}", ::getpid());
  std::filesystem::create_directories(dir);
  const std::string in = (dir / "in.sdl").string(), ply = (dir / "out.ply").string();
  if (sdl_file.empty()) std::ofstream(in, std::ios::binary) << sdl::bench::wavy_tube_sdl(sections, points);
  {
    std::istringstream cin;
    std::ostringstream cout, cerr;
    std::vector<std::string> args = sdl_file.empty() ? std::vector<std::string>{in, "-o", ply, "--search=fixed-start"}
                                                     : std::vector<std::string>{sdl_file, "-o", ply};
    if (!infer.empty()) args.push_back("--infer=" + infer);
    if (sdl::run_driver(args, cin, cout, cerr) != 0) {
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
  if (sdl_file.empty())
    std::printf("tube mesh: %d sections x %d points, ", sections, points);
  else
    std::printf("mesh of %s%s: ", sdl_file.c_str(), infer.empty() ? "" : (" --infer=" + infer).c_str());
  std::printf("%zu vertices, %zu triangles; best of %d runs; wall s (process CPU s)\n", mesh->positions.size(),
              mesh->triangles.size(), runs);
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
    sdl::LayeredProof proof;
    time(fmt::format("layered_proof, {} thread{}", threads, threads == 1 ? "" : "s").c_str(), runs,
         [&] { proof = sdl::layered_proof(*mesh, threads); });
    if (proof.everything_open)
      std::printf("    (not layered: everything left to the pair search)\n");
    else if (proof.open.empty())
      std::printf("    (proven; %zu levels swept, %zu bands by the exact test)\n", proof.levels_swept,
                  proof.bands_tested);
    else
      std::printf("    (%zu of %zu triangles left open to the pair search; %zu levels swept, %zu bands by the exact test)\n",
                  proof.open.size(), mesh->triangles.size(), proof.levels_swept, proof.bands_tested);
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
