// End-to-end time of one long tube: generates an SDL stack of S sections of
// one P-point contour (a wavy outline whose radius, centre, lobes and phase
// drift smoothly along the stack, with a slight twist and uneven sampling),
// writes it to a temporary file and times sdl::run_driver in-process
// (parse -> check -> passes -> mesh checker -> PLY write), once per search,
// best of --runs, with the phases of that run from --time-passes. The mesh
// checker and the writers alone on this tube: bench/mesh_driver.
//
//   tube_driver [--sections N] [--points N] [--runs N] [--threads N] [--write FILE] [--fit MODE] [--fit-levels N]
//
// Target (2 cores): 2000 x 400 in <= 1 s with exact, <= 0.5 s with fixed-start.
// With --fit: fixed-start only, without and with --fit=MODE (the fitted PLY
// written too), and the difference: the target for one level is <= 1.5 s.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "bench/wavy_tube.hpp"
#include "compiler/pipeline.hpp"
#include "compiler/driver.hpp"

namespace {

struct Timing {
  double wall = 0, cpu = 0;
  std::string phases;  // --time-passes table of the fastest run
};

Timing run(std::vector<std::string> args, int runs) {
  Timing best{1e300, 1e300, {}};
  args.push_back("--time-passes");
  for (int i = 0; i < runs; ++i) {
    std::istringstream in;
    std::ostringstream out, err;
    const double w0 = sdl::wall_clock(), c0 = sdl::process_cpu_clock();
    const int rc = sdl::run_driver(args, in, out, err);
    const double w = sdl::wall_clock() - w0, c = sdl::process_cpu_clock() - c0;
    if (rc != 0) {
      std::fprintf(stderr, "driver exit %d:\n%s%s", rc, out.str().c_str(), err.str().c_str());
      std::exit(1);
    }
    if (w < best.wall) best.wall = w, best.phases = err.str();
    best.cpu = std::min(best.cpu, c);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  int sections = 2000, points = 400, runs = 3;
  std::string threads, write_to, fit;
  int fit_levels = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--sections")) sections = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--points")) points = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--runs")) runs = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--threads")) threads = argv[i + 1];
    else if (!std::strcmp(argv[i], "--write")) write_to = argv[i + 1];
    else if (!std::strcmp(argv[i], "--fit")) fit = argv[i + 1];
    else if (!std::strcmp(argv[i], "--fit-levels")) fit_levels = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: tube_driver [--sections N] [--points N] [--runs N] [--threads N] [--write FILE] "
                           "[--fit MODE] [--fit-levels N]\n");
      return 2;
    }
  }
  if (!write_to.empty()) {  // the input alone, for profiling sdlc on it
    std::ofstream(write_to, std::ios::binary) << sdl::bench::wavy_tube_sdl(sections, points);
    return 0;
  }
  const auto dir = std::filesystem::temp_directory_path() / fmt::format("sdlc_tube_driver_{}", ::getpid());
  std::filesystem::create_directories(dir);
  const std::string in = (dir / "in.sdl").string(), ply = (dir / "out.ply").string();
  {
    const std::string text = sdl::bench::wavy_tube_sdl(sections, points);
    std::ofstream(in, std::ios::binary) << text;
    std::printf("tube: %d sections x %d points, %.1f MB of SDL; best of %d runs; wall s (process CPU s)\n", sections,
                points, static_cast<double>(text.size()) / 1e6, runs);
  }
  if (!fit.empty()) {
    std::vector<std::string> base{in, "-o", ply, "--search=fixed-start"};
    if (!threads.empty()) base.push_back("--threads=" + threads);
    const Timing flat = run(base, runs);
    base.push_back("--fit=" + fit);
    base.push_back(fmt::format("--fit-levels={}", fit_levels));
    const Timing fitted = run(base, runs);
    std::printf("\n--search=fixed-start, flat / --fit=%s --fit-levels=%d\n", fit.c_str(), fit_levels);
    std::printf("  end to end (parse .. PLY write) %7.3f s (%.3f) / %7.3f s (%.3f): fitting adds %.3f s (%.3f)\n",
                flat.wall, flat.cpu, fitted.wall, fitted.cpu, fitted.wall - flat.wall, fitted.cpu - flat.cpu);
    std::printf("  the fastest fitted run's --time-passes:\n%s", fitted.phases.c_str());
    std::filesystem::remove_all(dir);
    return 0;
  }
  for (const char* search : {"exact", "fixed-start"}) {
    std::vector<std::string> base{in, "-o", ply, fmt::format("--search={}", search)};
    if (!threads.empty()) base.push_back("--threads=" + threads);
    const Timing full = run(base, runs);
    std::printf("\n--search=%s\n", search);
    std::printf("  end to end (parse .. PLY write) %7.3f s (%.3f)\n", full.wall, full.cpu);
    std::printf("  the fastest run's --time-passes:\n%s", full.phases.c_str());
  }
  std::filesystem::remove_all(dir);
  return 0;
}
