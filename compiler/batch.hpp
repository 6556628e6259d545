// `sdlc SERIES --all -o DIR/`: every structure of an imported series (RTSTRUCT
// ROIs, Reconstruct and PyReconstruct objects, JSON and CSV structures)
// compiled on its own, as `sdlc SERIES --roi NAME` would, on a pool of
// threads over the objects; one mesh file each and one measurements table.
// A failed object is reported and the rest go on; the exit status says
// whether any failed. `--shard K/N` takes every N-th object, so that N runs
// (machines, array jobs) share a series and their tables merge by index.
#pragma once
#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "passes/pass.hpp"
#include "runtime/mesh/mesh_io.hpp"

namespace sdl {

struct BatchOptions {
  std::string input;       // an import path (is_import_path)
  std::string output_dir;  // created when missing
  std::string emit = "ply";  // ply, obj, or none (the table only)
  PlyOptions ply;
  ObjOptions obj;
  CompileOptions compile;  // per object; compile.threads is the whole batch's
  DiagnosticOptions diag;
  bool diagnostics_json = false;
  bool color = false;
  bool progress = false;     // draw a progress bar on err (only when it is a terminal)
  std::string stats;         // "", "text" (the CSV) or "json": the table on out as well
  std::size_t shard = 1, shards = 1;  // 1-based: objects i (0-based) with i % shards == shard - 1
};

// One row of measurements.csv. Lengths in the importer's units.
struct Measurement {
  std::size_t index = 0;  // position in the series, 0-based: the merge key of shards
  std::string object, file, units;
  std::string ends = "contour";  // the end convention (--ends): contour or half-slab
  std::size_t sections = 0, contours = 0, points = 0;  // as imported
  std::size_t triangles = 0, components = 0, repairs = 0, added_points = 0;
  double area = 0, volume = 0;
  long genus = -1;
  bool ok = false;
};

// "K/N" with 1 <= K <= N; nullopt when malformed.
std::optional<std::pair<std::size_t, std::size_t>> parse_shard(std::string_view text);

// File-system-safe stems, one per name in order: characters other than
// letters, digits, '-', '_' and '.' become '_', no leading '.', never empty;
// a stem equal to an earlier one, ignoring case, gets _2, _3, ... So every
// shard of a series gives each object the same file.
std::vector<std::string> safe_file_stems(const std::vector<std::string>& names);

// The table: a header line, then one line per row; fields that need it are
// quoted as RFC 4180 says. Numbers read back to the same double.
std::string measurements_csv(const std::vector<Measurement>& rows);
std::string measurements_json(const std::vector<Measurement>& rows);

// Runs the batch; returns the exit status (0 all compiled, 1 any failed or
// the series cannot be read).
int run_batch(const BatchOptions& options, std::ostream& out, std::ostream& err);

}  // namespace sdl
