// Time of each pass on one SDL file: parses it once per run, then runs the
// pipeline pass by pass, timing each (wall and process CPU). Best of N runs
// per pass, so one pass's figure does not depend on the noise of another's
// run. Complements tube_driver's phases (differences of whole runs).
//
//   pass_driver FILE [--runs N] [--threads N] [--search exact|fixed-start]
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "compiler/pipeline.hpp"
#include "grammar/parser.hpp"
#include "passes/registry.hpp"

namespace {

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: pass_driver FILE [--runs N] [--threads N] [--search exact|fixed-start]\n");
    return 2;
  }
  int runs = 3;
  sdl::CompileOptions options;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--runs")) runs = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--threads")) options.threads = static_cast<unsigned>(std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--search"))
      options.tiling.search =
          std::strcmp(argv[i + 1], "exact") ? sdl::TilingSearch::FixedStart : sdl::TilingSearch::Exact;
    else {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
  }
  std::ifstream f(argv[1], std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  const sdl::SourceFile source(argv[1], ss.str());
  const auto passes = sdl::all_passes();
  std::vector<double> wall(passes.size(), 1e300), cpu(passes.size(), 1e300);
  for (int r = 0; r < runs; ++r) {
    sdl::DiagnosticEngine diags;
    sdl::Unit unit;
    unit.source = &source;
    unit.ast = sdl::parse_sdl(source, diags);
    for (std::size_t p = 0; p < passes.size() && !diags.has_errors(); ++p) {
      const double w0 = sdl::wall_clock(), c0 = sdl::process_cpu_clock();
      passes[p].run(unit, options, diags);
      wall[p] = std::min(wall[p], sdl::wall_clock() - w0);
      cpu[p] = std::min(cpu[p], sdl::process_cpu_clock() - c0);
    }
    if (diags.has_errors()) {
      std::fprintf(stderr, "%s: errors\n", argv[1]);
      return 1;
    }
  }
  std::printf("%s: best of %d runs per pass; wall s (process CPU s)\n", argv[1], runs);
  for (std::size_t p = 0; p < passes.size(); ++p)
    std::printf("  %-22.*s %7.4f (%.4f)\n", static_cast<int>(passes[p].name.size()), passes[p].name.data(), wall[p],
                cpu[p]);
  return 0;
}
