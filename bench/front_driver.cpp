// Time of the phases around tiling on one SDL file, best of N, each piece
// alone: reading, the line index (which only diagnostics build), parsing
// (serial and in pieces), the passes before tile-contours, check-tiling, and
// the PLY write (built in memory then written, and streamed).
// With --profile PHASE, that phase alone is timed and runs 20 times per run
// (a pass then reruns on its own output), for `perf record`.
//
//   front_driver FILE [--runs N] [--threads N] [--profile read|parse|check|normalize|check-tiling|write]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "compiler/files.hpp"
#include "compiler/pipeline.hpp"
#include "grammar/parser.hpp"
#include "passes/registry.hpp"
#include "runtime/mesh/mesh_io.hpp"

namespace {

struct Best {
  double wall = 1e300, cpu = 1e300;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: front_driver FILE [--runs N] [--threads N] [--profile PHASE]\n");
    return 2;
  }
  const std::string path = argv[1];
  int runs = 5;
  std::string profile;
  sdl::CompileOptions options;
  options.tiling.search = sdl::TilingSearch::FixedStart;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--runs")) runs = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--threads")) options.threads = static_cast<unsigned>(std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--profile")) profile = argv[i + 1];
    else {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
  }
  std::vector<std::pair<std::string, Best>> table;
  auto timed = [&](const std::string& name, const std::function<void()>& f) {
    if (!profile.empty() && profile != name) return f();
    auto it = std::find_if(table.begin(), table.end(), [&](const auto& e) { return e.first == name; });
    if (it == table.end()) it = table.insert(table.end(), {name, Best{}});
    const int reps = profile == name ? 20 : 1;
    for (int r = 0; r < reps; ++r) {
      const double w0 = sdl::wall_clock(), c0 = sdl::process_cpu_clock();
      f();
      it->second.wall = std::min(it->second.wall, sdl::wall_clock() - w0);
      it->second.cpu = std::min(it->second.cpu, sdl::process_cpu_clock() - c0);
    }
  };
  const std::string out = (std::filesystem::temp_directory_path() / "front_driver_out.ply").string();
  std::istringstream no_input;
  for (int r = 0; r < runs; ++r) {
    std::string error, text;
    timed("read", [&] { text = *sdl::read_input(path, no_input, error); });
    std::optional<sdl::SourceFile> source;
    source.emplace(path, std::move(text));
    timed("line index", [&] { (void)source->line_count(); });  // built on first use
    sdl::Unit unit;
    unit.source = &*source;
    sdl::DiagnosticEngine diags;
    timed("parse serial", [&] { unit.ast = sdl::parse_sdl(*source, diags, 1); });
    timed("parse", [&] { unit.ast = sdl::parse_sdl(*source, diags, options.threads); });
    for (const auto& pass : sdl::all_passes()) {
      if (diags.has_errors()) break;
      if (pass.name == "tile-contours" || pass.name == "verify-mesh") {
        pass.run(unit, options, diags);
        continue;
      }
      timed(std::string(pass.name), [&] { pass.run(unit, options, diags); });
    }
    if (diags.has_errors()) {
      std::fprintf(stderr, "%s: errors\n", argv[1]);
      return 1;
    }
    std::string bytes;
    timed("write: build", [&] {
      sdl::Mesh storage;
      bytes = sdl::write_ply(sdl::compacted(unit.stack.mesh, storage));
    });
    timed("write: file", [&] {
      std::ostringstream ignored;
      sdl::write_output(out, bytes, ignored, error);
    });
    timed("write: streamed", [&] {
      std::ostringstream ignored;
      sdl::Mesh storage;
      const sdl::Mesh& mesh = sdl::compacted(unit.stack.mesh, storage);
      sdl::write_output(out, [&](sdl::ByteSink& sink) { sdl::write_ply(mesh, {}, sink); }, ignored, error);
    });
  }
  std::filesystem::remove(out);
  std::printf("%s: best of %d runs; wall s (process CPU s)\n", argv[1], runs);
  for (const auto& [name, b] : table)
    if (b.wall > 1e-4) std::printf("  %-22s %7.4f (%.4f)\n", name.c_str(), b.wall, b.cpu);
  return 0;
}
