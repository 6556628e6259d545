// Running passes by name: the pipeline of registry.def in order, with
// --stop-after, --dump-after and --verify-each.
#pragma once
#include <iosfwd>
#include <string>
#include <vector>

#include "passes/pass.hpp"

namespace sdl {

// Wall-clock and process CPU seconds of one phase, the process's peak
// and current resident memory at its end, and the minor page faults it
// took (fresh pages touched: microseconds each on a VM) (--time-passes).
struct PhaseTime {
  std::string name;
  double wall = 0, cpu = 0, peak_mb = 0, resident_mb = 0;
  long minor_faults = 0;
};

// Seconds since an arbitrary start: steady wall clock, and CPU time of the
// whole process (every thread), for --time-passes.
double wall_clock();
double process_cpu_clock();
// The process's peak resident set so far, in MB (getrusage's ru_maxrss),
// and its resident set now (/proc/self/statm; 0 where there is none).
double peak_resident_mb();
double resident_mb();
// The process's minor page faults so far (getrusage's ru_minflt).
long minor_faults();

struct PipelineOptions {
  std::string stop_after;               // empty: run every pass
  std::vector<std::string> dump_after;  // pass names, or "all"
  bool verify_each = false;
  // Before the first pass, release the source text (SourceFile::release_text),
  // and after lower-to-ir free the syntax tree: nothing after needs them but
  // diagnostics; with them, the peak holds one copy of the input's points, not three.
  // Not for what reads the tree later (--emit=sdl, the HTML report).
  bool release_front_end = false;
  // Before verify-mesh: free the contours' points (ir::release_contour_points),
  // which the mesh then holds. Not for what reads them later (--emit=ir, the
  // HTML report, --dump-after, --verify-each).
  bool release_contour_points = false;
  std::vector<PhaseTime>* times = nullptr;  // when set, one entry per pass run is appended
};

// The pipeline as the driver runs it for a compile to a mesh, for the
// others that only want the mesh (--all, sdlc.compile): nothing reads the
// tree after lowering, or the contours' points once the mesh holds them.
inline PipelineOptions mesh_pipeline() {
  PipelineOptions p;
  p.release_front_end = true;
  p.release_contour_points = true;
  return p;
}

// Runs the passes after parsing. Stops at the first pass that leaves errors.
// Returns the name of the last pass that ran.
std::string run_pipeline(Unit& unit, const CompileOptions& options, const PipelineOptions& pipeline,
                         DiagnosticEngine& diags, std::ostream& dump);

// A readable dump of the IR (what --dump-after and --emit=ir print).
void dump_ir(std::ostream& out, const Unit& unit, const std::string& after);

}  // namespace sdl
