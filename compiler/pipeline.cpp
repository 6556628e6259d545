#include "compiler/pipeline.hpp"

#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>

#include <algorithm>
#include <chrono>
#include <ostream>

#include "passes/registry.hpp"

namespace sdl {
namespace {

std::string vec(Vec3 v) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", v.x, v.y, v.z); }

}  // namespace

void dump_ir(std::ostream& out, const Unit& unit, const std::string& after) {
  const auto& st = unit.stack;
  const auto& mesh = st.mesh;
  out << "; IR after " << after << '\n';
  out << fmt::format("stack up={} sections={} links={} tubes={} vertices={} triangles={}\n", vec(st.up),
                     st.sections.size(), st.links.size(), mesh.tube_names.size(), mesh.positions.size(),
                     mesh.triangles.size());
  for (const auto& sec : st.sections) {
    out << fmt::format("section {} contours={} plane origin={} normal={}\n", sec.name, sec.contours.size(),
                       vec(sec.plane.origin), vec(sec.plane.normal));
    for (const auto& c : sec.contours) {
      std::string tube = c.tube == ir::kNoTube ? "none"
                         : c.tube < mesh.tube_names.size() ? mesh.tube_names[c.tube]
                                                          : std::to_string(c.tube);
      out << fmt::format("  contour {} points={} first_vertex={} tube={} depth={}{}\n", c.name,
                         st.contour_points_released ? std::string("released") : std::to_string(c.points.size()),
                         c.first_vertex, tube, c.depth, c.reversed ? " reversed" : "");
    }
    for (const auto& b : sec.bridges) {
      out << fmt::format("  bridge {} {}", b.direction == ir::Direction::Next ? "next" : "prev",
                         sec.contours[b.a].name);
      if (b.has_points) out << ':' << b.a_point;
      out << " -- " << sec.contours[b.b].name;
      if (b.has_points) out << ':' << b.b_point;
      out << (b.automatic ? " automatic" : "") << '\n';
    }
  }
  for (const auto& l : st.links) {
    const auto& lo = st.sections[l.lower_section];
    const auto& hi = st.sections[l.lower_section + 1];
    auto names = [](const ir::Section& s, const std::vector<std::uint32_t>& g) {
      std::string r;
      for (auto c : g) r += (r.empty() ? "" : " ") + s.contours[c].name;
      return r;
    };
    out << fmt::format("link {} [{}] -> {} [{}] tube={}\n", lo.name, names(lo, l.lower), hi.name,
                       names(hi, l.upper), l.tube < mesh.tube_names.size() ? mesh.tube_names[l.tube] : "?");
  }
  std::size_t counts[4] = {0, 0, 0, 0};
  for (const auto& o : mesh.triangle_origins) ++counts[static_cast<int>(o.pass)];
  out << fmt::format("mesh vertices={} added={} triangles={} (tile={} cap={} canyon={} other={})\n",
                     mesh.positions.size(), mesh.added_vertex_count(), mesh.triangles.size(), counts[0], counts[1],
                     counts[2], counts[3]);
}

double wall_clock() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double process_cpu_clock() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double resident_mb() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

long minor_faults() {
  rusage use{};
  getrusage(RUSAGE_SELF, &use);
  return use.ru_minflt;
}

double peak_resident_mb() {
  rusage use{};
  getrusage(RUSAGE_SELF, &use);
  return static_cast<double>(use.ru_maxrss) / 1024.0;  // KiB on Linux
}

std::string run_pipeline(Unit& unit, const CompileOptions& options, const PipelineOptions& pipeline,
                         DiagnosticEngine& diags, std::ostream& dump) {
  std::string last;
  auto wants_dump = [&](std::string_view name) {
    return std::any_of(pipeline.dump_after.begin(), pipeline.dump_after.end(),
                       [&](const std::string& d) { return d == name || d == "all"; });
  };
  unit.tree_dropped_after_lowering = pipeline.release_front_end;
  // The tree holds copies of what the passes read (names, numbers, spans), so
  // the text goes once parsed: only the diagnostics read it again, at the end.
  // Kept to lowering, its mapped pages were a fifth of the tree's peak there.
  if (pipeline.release_front_end && unit.source) unit.source->release_text();
  for (const auto& pass : all_passes()) {
    const double w0 = pipeline.times ? wall_clock() : 0, c0 = pipeline.times ? process_cpu_clock() : 0;
    const long f0 = pipeline.times ? minor_faults() : 0;
    if (pipeline.release_contour_points && pass.name == "verify-mesh") ir::release_contour_points(unit.stack);
    pass.run(unit, options, diags);
    // No trim after inference: its overlap buffers live per worker thread,
    // and what it frees lower-to-ir reuses. Trimming there only made
    // lowering fault the pages in again (1.8k faults on the anonymous
    // tree); the peaks of the three workloads are the same without it.
    // Dropped even after an error: lowering may have written over its points.
    if (pipeline.release_front_end && pass.name == "lower-to-ir") {
      unit.ast = ast::File{};
      // Not trimmed here: the tree's points are the IR's now (lowering wrote
      // over them, in its pool), and the later passes reuse its other
      // blocks. A trim here cost the tree 20 ms and lowered no workload's peak.
    }
    if (pipeline.times)
      pipeline.times->push_back(
          {std::string(pass.name), wall_clock() - w0, process_cpu_clock() - c0, peak_resident_mb(), resident_mb(),
           minor_faults() - f0});
    last = std::string(pass.name);
    if (pipeline.verify_each || options.verify_each) {
      std::string broken = verify_ir(unit);
      if (!broken.empty()) {
        diags.report(DiagKind::MeshInvalid, SourceRange{},
                     "internal error: the IR is invalid after pass '{}': {}", pass.name, broken);
        break;
      }
    }
    if (wants_dump(pass.name)) dump_ir(dump, unit, last);
    if (diags.has_errors() || pass.name == pipeline.stop_after) break;
  }
  return last;
}

}  // namespace sdl
