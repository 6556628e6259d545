// The HTML report back end: one self-contained page (three.js and the viewer
// embedded, no network at view time) that shows the compiled meshes, the
// contours on their section planes, every located diagnostic as a marker,
// the choices the passes made (bridges, canyons, links, added points), a
// table of measurements per object and the command line.
#pragma once
#include <string>
#include <vector>

#include "passes/pass.hpp"
#include "runtime/diagnostics.hpp"
#include "runtime/mesh/byte_sink.hpp"

namespace sdl {

// One compiled unit: its IR and mesh report after the pipeline, and the
// diagnostics of its compile. An object of the report is one tube of a unit.
struct ReportUnit {
  const Unit* unit = nullptr;
  std::string label;  // what the unit was compiled from, e.g. the input path
  std::vector<Diagnostic> diagnostics;
};

struct ReportInput {
  std::vector<ReportUnit> units;
  std::string command_line;  // as the user typed it, shell-quoted
  std::string title;
};

// Writes the page to `sink`. Mesh data goes in base64: positions as float32
// relative to the centre of all units' bounding box, triangles as indices
// grouped by tube (delta-coded varints, decoded to uint32 by the page);
// contours refer to the same vertices. O(size of the meshes).
void write_report(const ReportInput& input, ByteSink& sink);

// `sdlc a b` from the arguments, each quoted for a POSIX shell when needed.
std::string shell_command_line(const std::string& program, const std::vector<std::string>& args);

}  // namespace sdl
