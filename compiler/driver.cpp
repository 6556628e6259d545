// The sdlc command line. `sdlc FILE -o OUT` compiles; `lint`, `fmt` and
// `check-mesh` are the other front doors. Every mode parses its own options,
// collects diagnostics in one engine and prints them once, at the end.
#include "compiler/driver.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <ostream>
#include <sstream>
#include <unistd.h>

#include "compiler/annotate.hpp"
#include "compiler/batch.hpp"
#include "compiler/files.hpp"
#include "compiler/heap_setup.hpp"
#include "compiler/import/import.hpp"
#include "compiler/pipeline.hpp"
#include "compiler/report.hpp"
#include "grammar/parser.hpp"
#include "grammar/printer.hpp"
#include "passes/registry.hpp"
#include "runtime/heap.hpp"
#include "runtime/mesh/mesh_check.hpp"
#include "runtime/mesh/mesh_io.hpp"
#include "runtime/mesh/mesh_stl.hpp"
#include "runtime/mesh/mesh_vtp.hpp"

namespace sdl {
namespace {

constexpr std::string_view kVersion = "sdlc 0.1.0";

// Options every mode shares: diagnostics and their rendering.
struct CommonOptions {
  std::string diagnostics_format = "text";
  std::string color = "auto";
  std::size_t error_limit = 100;
  DiagnosticOptions diag;
};

// -W<code>, -Wno-<code> and -Werror are taken out before CLI11 sees the
// arguments: they are a family of flags, not one option.
bool take_warning_flags(std::vector<std::string>& args, CommonOptions& common, std::ostream& err) {
  std::vector<std::string> rest;
  bool ok = true;
  bool after_dashdash = false;
  for (auto& a : args) {
    if (after_dashdash || a.size() < 3 || a.rfind("-W", 0) != 0) {
      if (a == "--") after_dashdash = true;
      rest.push_back(a);
      continue;
    }
    std::string_view flag(a);
    flag.remove_prefix(2);
    if (flag == "error") {
      common.diag.warnings_as_errors = true;
      continue;
    }
    bool on = true;
    if (flag.rfind("no-", 0) == 0) {
      on = false;
      flag.remove_prefix(3);
    }
    auto kind = diag_kind_from_code(flag);
    if (!kind) {
      err << "sdlc: error: unknown warning option '" << a << "'; see 'sdlc --list-diagnostics'\n";
      ok = false;
      continue;
    }
    if (diag_info(*kind).default_severity == Severity::Error) {
      err << "sdlc: error: '" << a << "': " << flag << " is an error and cannot be turned off\n";
      ok = false;
      continue;
    }
    common.diag.overrides.emplace_back(*kind, on);
  }
  args = std::move(rest);
  return ok;
}

void add_common(CLI::App& app, CommonOptions& c) {
  app.add_option("--diagnostics-format", c.diagnostics_format, "text (default) or json")
      ->check(CLI::IsMember({"text", "json"}));
  app.add_option("--color", c.color, "colour diagnostics: auto, always, never")
      ->check(CLI::IsMember({"auto", "always", "never"}));
  app.add_option("--error-limit", c.error_limit, "stop after N errors (0: no limit; default 100)");
}

// Prints what the engine holds, in the chosen format, then a summary line.
void flush_diagnostics(const DiagnosticEngine& diags, const CommonOptions& c, std::ostream& err) {
  if (c.diagnostics_format == "json") {
    print_json(err, diags.diagnostics());
    return;
  }
  TextPrinterOptions p;
  p.color = c.color == "always" || (c.color == "auto" && &err == &std::cerr && ::isatty(2));
  print_text(err, diags.diagnostics(), p);
  auto summary = summary_line(diags);
  if (!summary.empty()) err << summary << '\n';
}

int cli_error(CLI::App& app, const CLI::Error& e, std::ostream& out, std::ostream& err) {
  if (e.get_exit_code() == 0) {  // --help
    out << app.help();
    return 0;
  }
  err << "sdlc: error: " << e.what() << "\n";
  return 2;
}

// Parses the command line; an exit status when the run ends here (--help,
// or a bad option), nothing when it goes on.
std::optional<int> parse_args(CLI::App& app, std::vector<std::string> args, std::ostream& out, std::ostream& err) {
  try {
    std::reverse(args.begin(), args.end());  // CLI11 takes them last first
    app.parse(args);
  } catch (const CLI::Error& e) {
    return cli_error(app, e, out, err);
  }
  return std::nullopt;
}

// Parses a file into `unit`; returns false when it cannot be read at all.
struct LoadedFile {
  std::unique_ptr<SourceFile> source;
  Unit unit;
  double section_thickness = 0;  // from an importer, 0 when unknown
};

constexpr std::size_t kMaxInput = 0xFFFFFFFEull;  // offsets are 32-bit

bool load(const std::string& path, std::istream& in, DiagnosticEngine& diags, LoadedFile& lf,
          std::size_t max_bytes = kMaxInput, unsigned threads = 1) {
  auto stamp = path == "-" ? std::nullopt : SourceFile::stamp(path);  // before reading: see release_text
  const std::size_t limit = std::min(max_bytes, kMaxInput);
  // A large regular file is mapped, not read (runtime/mapped_text.hpp).
  if (stamp && stamp->size <= limit)
    if (std::shared_ptr<const MappedText> mapped = MappedText::map(path, stamp->size))
      lf.source = std::make_unique<SourceFile>(path, std::move(mapped));
  if (!lf.source) {
    std::string error;
    auto text = read_input(path, in, error);
    if (!text) {
      diags.report(DiagKind::IoError, SourceRange{}, "{}", error);
      return false;
    }
    if (text->size() > limit) {
      diags.report(DiagKind::InputTooLarge, SourceRange{}, "'{}' is {} bytes; the limit is {} bytes", path,
                   text->size(), limit);
      return false;
    }
    lf.source = std::make_unique<SourceFile>(path == "-" ? "<stdin>" : path, std::move(*text));
  }
  if (stamp) lf.source->read_from(std::move(*stamp));
  lf.unit.source = lf.source.get();
  lf.unit.ast = parse_sdl(*lf.source, diags, threads);
  return true;
}

// A file from another tool: import one structure, then parse the SDL the
// importer wrote, so every later diagnostic points into that text.
bool load_imported(const std::string& path, const std::string& roi, DiagnosticEngine& diags, LoadedFile& lf) {
  ImportOptions options;
  options.select = roi;
  auto structures = import_contours(path, ImportFormat::Auto, options, diags);
  if (!structures) return false;
  if (structures->size() != 1) {
    std::string names;
    for (const auto& s : *structures) names += (names.empty() ? "" : ", ") + ("'" + s.name + "'");
    diags.report(DiagKind::ImportError, SourceRange{},
                 "'{}' holds {} structures ({}); choose one with --roi NAME", path, structures->size(), names);
    return false;
  }
  const auto& s = structures->front();
  lf.section_thickness = s.section_thickness.value_or(0);
  std::string text = render_imported(s, [](const ast::File& f) { return print_sdl(f); });
  lf.source = std::make_unique<SourceFile>(path + "#" + s.name, std::move(text));
  lf.unit.source = lf.source.get();
  lf.unit.ast = parse_sdl(*lf.source, diags);
  return true;
}

// ---------------------------------------------------------------- lint

int run_lint(std::vector<std::string> args, std::istream& in, std::ostream& out, std::ostream& err) {
  CommonOptions common;
  if (!take_warning_flags(args, common, err)) return 2;
  CLI::App app{"sdlc lint: check SDL files and report every problem", "sdlc lint"};
  std::vector<std::string> files;
  std::size_t max_bytes = kMaxInput;
  add_common(app, common);
  app.add_option("--max-input-bytes", max_bytes, "refuse inputs larger than this (default and most: 4 GiB - 2)");
  app.add_option("files", files, "SDL files ('-' for standard input)")->required();
  if (auto code = parse_args(app, args, out, err)) return *code;
  common.diag.error_limit = common.error_limit;
  DiagnosticEngine diags(common.diag);
  std::vector<LoadedFile> loaded(files.size());
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::size_t before = diags.error_count();
    if (!load(files[i], in, diags, loaded[i], max_bytes)) continue;
    if (diags.error_count() == before) run_check(loaded[i].unit, CompileOptions{}, diags);
  }
  flush_diagnostics(diags, common, err);
  return diags.has_errors() ? 1 : 0;
}

// ---------------------------------------------------------------- fmt

int run_fmt(std::vector<std::string> args, std::istream& in, std::ostream& out, std::ostream& err) {
  CommonOptions common;
  if (!take_warning_flags(args, common, err)) return 2;
  CLI::App app{"sdlc fmt: print SDL files in canonical form", "sdlc fmt"};
  std::vector<std::string> files;
  bool in_place = false, check = false;
  add_common(app, common);
  app.add_flag("-i,--in-place", in_place, "rewrite each file in place (atomically)");
  app.add_flag("--check", check, "list files that are not in canonical form; exit 1 if any");
  app.add_option("files", files, "SDL files ('-' for standard input)")->required();
  if (auto code = parse_args(app, args, out, err)) return *code;
  common.diag.error_limit = common.error_limit;
  DiagnosticEngine diags(common.diag);
  bool not_canonical = false;
  std::vector<LoadedFile> loaded(files.size());
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::size_t before = diags.error_count();
    if (!load(files[i], in, diags, loaded[i]) || diags.error_count() != before) continue;
    std::string text = print_sdl(loaded[i].unit.ast);
    if (check) {
      if (text != loaded[i].source->text()) {
        out << files[i] << '\n';
        not_canonical = true;
      }
    } else if (in_place && files[i] != "-") {
      if (text == loaded[i].source->text()) continue;
      std::string error;
      if (!write_output(files[i], text, out, error)) diags.report(DiagKind::IoError, SourceRange{}, "{}", error);
    } else {
      out << text;
    }
  }
  flush_diagnostics(diags, common, err);
  if (diags.has_errors()) return 1;
  return not_canonical ? 1 : 0;
}

// ---------------------------------------------------------------- check-mesh

int run_check_mesh(std::vector<std::string> args, std::istream& in, std::ostream& out, std::ostream& err) {
  CLI::App app{"sdlc check-mesh: verify a PLY or OBJ mesh (watertight, manifold, oriented, no self-intersections)",
               "sdlc check-mesh"};
  std::string file, format;
  bool open = false, no_intersections = false;
  app.add_option("file", file, "mesh file (.ply, .obj or .stl; '-' for standard input with --format)")->required();
  app.add_option("--format", format, "ply, obj or stl (default: from the extension)")
      ->check(CLI::IsMember({"ply", "obj", "stl"}));
  app.add_flag("--open", open, "accept boundary loops (meshes compiled with --caps=none)");
  app.add_flag("--no-self-intersections", no_intersections, "skip the self-intersection test");
  if (auto code = parse_args(app, args, out, err)) return *code;
  if (format.empty()) {
    auto ext = std::filesystem::path(file).extension().string();
    if (ext == ".ply" || ext == ".obj" || ext == ".stl") format = ext.substr(1);
  }
  if (format.empty()) {
    err << "sdlc: error: cannot tell the format of '" << file << "'; use --format=ply|obj|stl [unknown-format]\n";
    return 1;
  }
  std::string error;
  auto bytes = read_input(file, in, error);
  if (!bytes) {
    err << "sdlc: error: " << error << " [io-error]\n";
    return 1;
  }
  auto mesh = format == "ply" ? read_ply(*bytes, error) : format == "stl" ? read_stl(*bytes, error) : read_obj(*bytes, error);
  if (!mesh) {
    err << (file == "-" ? "<stdin>" : file) << ": error: " << error << " [io-error]\n";
    return 1;
  }
  MeshCheckOptions opt;
  opt.require_closed = !open;
  opt.check_self_intersections = !no_intersections;
  opt.allow_added_vertices = true;  // a file carries no vertex origins
  auto report = check_mesh(*mesh, opt);
  out << format_report(report);
  if (report.ok()) return 0;
  err << (file == "-" ? "<stdin>" : file) << ": error: the mesh fails the mesh check (" << report.problems.size()
      << (report.problems.size() == 1 ? " problem" : " problems") << ") [mesh-invalid]\n";
  return 1;
}

// ---------------------------------------------------------------- compile

// --repair when not given: auto for contours another tool drew (imported)
// or whose correspondence is inferred, none for SDL by name, whose author
// wrote each contour and is told exactly what to fix.
RepairMode default_repair(const std::string& given, bool imported, InferMethod infer) {
  if (!given.empty()) return given == "auto" ? RepairMode::Auto : RepairMode::None;
  return imported || infer != InferMethod::Name ? RepairMode::Auto : RepairMode::None;
}

std::string kind_from_extension(const std::string& path) {
  auto ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".obj") return "obj";
  if (ext == ".ply") return "ply";
  if (ext == ".stl") return "stl";
  if (ext == ".vtp") return "vtp";
  if (ext == ".sdl") return "sdl";
  if (ext == ".html" || ext == ".htm") return "html";
  return {};
}

// With --fit: the flat and the fitted mesh's area and volume, for --stats.
std::string fit_summary(const Unit& unit) {
  if (!unit.flat_report) return {};
  const MeshReport &a = *unit.flat_report, &b = unit.mesh_report;
  auto change = [](double from, double to) { return from != 0 ? fmt::format("{:+.3g}%", 100 * (to / from - 1)) : "";};
  return fmt::format("fit: area {:.6g} -> {:.6g} ({}), volume {:.6g} -> {:.6g} ({}), triangles {} -> {}\n", a.area,
                     b.area, change(a.area, b.area), a.volume, b.volume, change(a.volume, b.volume), a.triangles,
                     b.triangles);
}

std::string pass_list() {
  std::string s;
  for (const auto& p : all_passes()) s += fmt::format("  {:<21} {}\n", p.name, p.summary);
  return s;
}

// What --all, --shard and --stats-format cannot be combined with; nothing when
// the command line is fine.
std::optional<std::string> batch_usage_error(bool all, const std::string& input, const std::string& roi,
                                             const std::string& output,
                                             const std::string& emit, const std::string& stop_after,
                                             const std::vector<std::string>& dump_after, const std::string& shard,
                                             const std::string& stats_format) {
  if (!all) {
    if (!shard.empty()) return "--shard takes a share of --all; add --all";
    if (!stats_format.empty()) return "--stats-format applies to --all's measurements; add --all";
    return std::nullopt;
  }
  if (!is_import_path(input))
    return fmt::format("--all compiles every structure of a series from another tool (.dcm, .ser, .jser, .json, "
                       ".csv); '{}' is SDL, one object: compile it without --all", input);
  if (!roi.empty()) return "--all compiles every structure; --roi/--object picks one: give one of them";
  if (output.empty() || output == "-") return "--all writes one mesh per structure: give a folder, -o DIR/";
  if (emit == "sdl" || emit == "ir") return "--all writes meshes (--emit=ply, obj, or none for the table alone)";
  if (!stop_after.empty() || !dump_after.empty()) return "--stop-after and --dump-after take one structure, not --all";
  if (!shard.empty() && !parse_shard(shard)) return fmt::format("--shard {}: expected K/N with 1 <= K <= N", shard);
  return std::nullopt;
}

// Everything `sdlc FILE ...` can be told, as the command line gives it.
struct CompileArgs {
  std::string input, output, emit, metric = "area", search = "exact", caps = "flat", ends = "contour", stop_after;
  std::string ply_encoding = "binary", stl_encoding = "binary", canyon_score = "delaunay", roi, infer = "name";
  std::string lone = "auto", repair, shard, stats_format, fit = "none", fit_caps = "dome";
  unsigned fit_levels = 2;
  double slab_thickness = 0;
  std::size_t max_bytes = kMaxInput;
  std::vector<std::string> dump_after;
  bool verify_each = false, stats = false, ply_float = false, obj_normals = false, version = false;
  bool list_passes = false, list_diags = false, auto_bridges = false, no_added_points = false, time_passes = false, all = false;
  bool normals = false;
  unsigned threads = 0;
};

// The command line's help: usage, the pass list and the cost of the searches.
void describe_compile(CLI::App& app) {
  app.description("sdlc: compile stacks of planar contours (SDL) into closed triangle meshes\n\n"
                  "usage: sdlc [options] FILE.sdl -o OUT.{ply,obj,stl,vtp,sdl,html}\n"
                  "       sdlc lint FILE...        check SDL files\n"
                  "       sdlc fmt [-i|--check] FILE...  canonical formatting\n"
                  "       sdlc check-mesh FILE.{ply,obj,stl}  verify a mesh\n"
                  "       sdlc SERIES --all -o DIR/  every structure of a series: DIR/NAME.ply, DIR/measurements.csv\n"
                  "       sdlc infer FILE [--method=M] -o OUT.sdl  infer correspondence, write annotated SDL\n");
  app.footer("Passes, in order (for --stop-after / --dump-after):\n" + pass_list() +
             "\nTiling costs per contour pair of m and n points: --search=fixed-start runs one DP from the\n"
             "closest pair of points, O(mn) at worst; with the area metric it visits only the grid cells\n"
             "lower bounds cannot rule out (about 6% for similar sections: ~0.1 ms at 400 x 400).\n"
             "--search=exact finds the optimum over all tilings: the fixed-start tiling unless a bound over\n"
             "every other start says otherwise, about 2x fixed-start for similar sections, O(mn log m) at\n"
             "worst (the other metrics always take that tabulated search, ~0.9 ms at 400 x 400).\n"
             "Warnings: -W<code> enables, -Wno-<code> disables, -Werror makes them errors (sdlc --list-diagnostics).");
}

// Input, output and which structures.
void add_io_options(CLI::App& app, CompileArgs& a) {
  app.add_option("input", a.input, "SDL file to compile ('-' for standard input)");
  app.add_option("-o,--output", a.output, "output file ('-' for standard output; format from the extension)");
  app.add_option("--roi,--object", a.roi,
                 "with an input from another tool (.dcm, .ser, .jser, .json, .csv): the structure to compile");
  app.add_flag("--all", a.all,
               "with an input from another tool: compile every structure to DIR/NAME.ply (-o DIR/) on all cores, "
               "with DIR/measurements.csv; go on past a failed one, exit 1 at the end if any failed");
  app.add_option("--shard", a.shard, "with --all: compile only share K of N (objects K, K+N, ... counting from 1); "
                                     "its table is DIR/measurements-K-of-N.csv");
  app.add_option("--stats-format", a.stats_format, "with --all: print the measurements on standard output as text "
                                                   "(CSV) or json")
      ->check(CLI::IsMember({"text", "json"}));
  app.add_option("--max-input-bytes", a.max_bytes, "refuse inputs larger than this (default and most: 4 GiB - 2)");
  app.add_option("--emit", a.emit, "output kind: ply, obj, stl, vtp (VTK XML PolyData), sdl (annotated SDL), html "
                                   "(report to view in a browser), ir (IR dump), none")
      ->check(CLI::IsMember({"ply", "obj", "stl", "vtp", "sdl", "html", "ir", "none"}));
}

// How the surface is made: tiling, ends, canyons, correspondence, repair.
void add_surface_options(CLI::App& app, CompileArgs& a) {
  app.add_option("--metric", a.metric, "tiling cost: area (default, minimum surface area), span (minimum span "
                                       "length), volume (maximum enclosed volume)")
      ->check(CLI::IsMember({"area", "span", "volume"}));
  app.add_option("--search", a.search, "tiling search: exact (default) or fixed-start")
      ->check(CLI::IsMember({"exact", "fixed-start"}));
  app.add_option("--caps", a.caps, "tube ends: flat (default, triangulated end contours) or none (open surface)")
      ->check(CLI::IsMember({"flat", "none"}));
  app.add_option("--ends", a.ends,
                 "where flat caps lie: contour (default, in the end contours' planes) or half-slab (moved out by half "
                 "the section spacing, as radiotherapy systems count volumes; adds the moved caps' points)")
      ->check(CLI::IsMember({"contour", "half-slab"}));
  app.add_option("--canyon-score", a.canyon_score,
                 "edge-flip evaluation for canyons: delaunay (default, larger circumradius) or cross-canyon "
                 "(also penalises triangles with all corners on one wall)")
      ->check(CLI::IsMember({"delaunay", "cross-canyon"}));
  app.add_option("--infer", a.infer,
                 "correspondence: name (default, as written), mst, cylinders, overlap or auto (see 'sdlc infer')")
      ->check(CLI::IsMember({"name", "mst", "cylinders", "overlap", "auto"}));
  app.add_option("--repair", a.repair,
                 "contours that cross or touch themselves, spikes, keyholes, overlapping contours of one object: auto "
                 "(repair, with a warning each; the default for imported input and with --infer) or none (errors; "
                 "the default for SDL by name)")
      ->check(CLI::IsMember({"auto", "none"}));
  app.add_flag("--auto-bridges", a.auto_bridges,
               "where contours link ambiguously, add the missing ADJNEXT/ADJPREV bridge (with a remark) instead of "
               "an error");
  app.add_flag("--no-added-points", a.no_added_points,
               "where no tiling of a band is free of crossings (mend-bands), refuse with an error naming the band "
               "instead of rebuilding it with added points (walls to mid-height, flat faces there)");
  app.add_option("--lone", a.lone,
                 "contours linked to nothing in either neighbouring section: skip (with a warning), slab (extrude "
                 "each into a slab of the section thickness; adds one point per point) or auto (default: under "
                 "--infer, slab for an imported object with a section thickness that no contour links, with a "
                 "warning; else skip)")
      ->check(CLI::IsMember({"skip", "slab", "auto"}));
  app.add_option("--slab-thickness", a.slab_thickness,
                 "with --lone=slab: the slab thickness (default: the imported series' section thickness, else half "
                 "the spacing to the nearest section)")
      ->check(CLI::PositiveNumber);
  app.add_option("--fit", a.fit,
                 "surface fitting after the flat mesh is checked: none (default), interpolating (modified butterfly "
                 "subdivision through every data point) or approximating (Loop subdivision, for noisy traces)")
      ->check(CLI::IsMember({"none", "interpolating", "approximating"}));
  app.add_option("--fit-levels", a.fit_levels, "with --fit: subdivision levels, each 4x the triangles (default 2)")
      ->check(CLI::Range(1, 6));
  app.add_option("--fit-caps", a.fit_caps,
                 "with --fit: the rim of a flat end cap is a crease and the cap rises to a dome where the last band "
                 "says the solid closes (dome, the default; planar where it is a cut), a crease with every cap "
                 "planar (crease), or smooth")
      ->check(CLI::IsMember({"dome", "crease", "smooth"}));
}

// Output encodings, the pipeline's debugging switches and the queries.
void add_output_and_debug_options(CLI::App& app, CompileArgs& a) {
  app.add_option("--ply-encoding", a.ply_encoding, "PLY encoding: binary (little-endian, default) or ascii")
      ->check(CLI::IsMember({"binary", "ascii"}));
  app.add_flag("--ply-float", a.ply_float, "PLY positions as float32 (default float64)");
  app.add_option("--stl-encoding", a.stl_encoding, "STL encoding: binary (float32, default) or ascii (full precision)")
      ->check(CLI::IsMember({"binary", "ascii"}));
  app.add_flag("--obj-normals", a.obj_normals, "write per-vertex normals in OBJ (area-weighted; see --normals)");
  app.add_flag("--normals", a.normals,
               "write per-vertex normals in PLY and OBJ: with --fit=approximating the limit surface's (Loop's tangent "
               "masks), else area-weighted over the final mesh");
  app.add_option("--stop-after", a.stop_after, "stop after this pass (see the list below)");
  app.add_option("--dump-after", a.dump_after, "dump the IR to standard error after this pass ('all' for every pass)")
      ->delimiter(',');
  app.add_flag("--verify-each", a.verify_each, "check the IR's invariants after every pass");
  app.add_flag("--stats", a.stats, "print the mesh checker's report (counts, area, volume, genus, per tube)");
  app.add_flag("--time-passes", a.time_passes,
               "print the wall-clock and process CPU time of reading, each pass and writing, and the resident and "
               "peak memory after each, to standard error");
  app.add_option("-j,--threads", a.threads,
                 "worker threads for the passes that split by section or section pair (default: all cores)");
  app.add_flag("--version", a.version, "print the version");
  app.add_flag("--list-passes", a.list_passes, "list the passes and exit");
  app.add_flag("--list-diagnostics", a.list_diags, "list every diagnostic code and exit");
}

// --version, --list-passes, --list-diagnostics: the exit status once answered.
std::optional<int> answer_query(const CompileArgs& a, std::ostream& out) {
  if (a.version) out << kVersion << '\n';
  if (a.list_passes) out << pass_list();
  if (a.list_diags)
    for (const auto& k : all_diag_kinds())
      out << fmt::format("{:<26} {:<8} {}\n", k.code, severity_name(k.default_severity), k.summary);
  return a.version || a.list_passes || a.list_diags ? std::optional<int>(0) : std::nullopt;
}

// A command line that cannot run (exit 2), said on err; nothing when it can.
std::optional<int> usage_error(const CompileArgs& a, std::ostream& err) {
  if (a.input.empty()) {
    err << "sdlc: error: no input file; try 'sdlc --help'\n";
    return 2;
  }
  if (!a.stop_after.empty() && !find_pass(a.stop_after)) {
    err << "sdlc: error: --stop-after: no pass named '" << a.stop_after << "'; try 'sdlc --list-passes'\n";
    return 2;
  }
  for (const auto& d : a.dump_after)
    if (d != "all" && !find_pass(d)) {
      err << "sdlc: error: --dump-after: no pass named '" << d << "'; try 'sdlc --list-passes'\n";
      return 2;
    }
  if (auto bad = batch_usage_error(a.all, a.input, a.roi, a.output, a.emit, a.stop_after, a.dump_after, a.shard,
                                   a.stats_format)) {
    err << "sdlc: error: " << *bad << '\n';
    return 2;
  }
  if (a.output.empty() && a.emit != "none" && a.emit != "ir" && !a.all && a.input == "-") {
    err << "sdlc: error: reading standard input: name the output with -o FILE or -o -\n";
    return 2;
  }
  return std::nullopt;
}

CompileOptions compile_options(const CompileArgs& a) {
  CompileOptions copt;
  copt.tiling.metric = a.metric == "span" ? TilingMetric::SpanLength
                       : a.metric == "volume" ? TilingMetric::Volume
                                              : TilingMetric::Area;
  copt.tiling.search = a.search == "fixed-start" ? TilingSearch::FixedStart : TilingSearch::Exact;
  copt.caps = a.caps == "none" ? CapMode::None : CapMode::Flat;
  copt.ends = a.ends == "half-slab" ? EndsMode::HalfSlab : EndsMode::Contour;
  copt.canyon_score = a.canyon_score == "cross-canyon" ? CanyonScore::CrossCanyon : CanyonScore::Delaunay;
  copt.verify_each = a.verify_each;
  copt.auto_bridges = a.auto_bridges;
  copt.no_added_points = a.no_added_points;
  copt.lone = a.lone == "slab" ? LoneMode::Slab : a.lone == "skip" ? LoneMode::Skip : LoneMode::Auto;
  copt.slab_thickness = a.slab_thickness;
  copt.threads = a.threads;
  copt.infer = *infer_method_from_name(a.infer);
  copt.repair = default_repair(a.repair, is_import_path(a.input), copt.infer);
  copt.fit.mode = a.fit == "interpolating"   ? FitMode::Interpolating
                  : a.fit == "approximating" ? FitMode::Approximating
                                             : FitMode::None;
  copt.fit.levels = a.fit_levels;
  copt.fit.caps = a.fit_caps == "smooth" ? FitCaps::Smooth : a.fit_caps == "crease" ? FitCaps::Crease : FitCaps::Dome;
  copt.fit.normals = a.normals;
  return copt;
}

// --all: every structure of the series, by compiler/batch.
int compile_series(const CompileArgs& a, const CompileOptions& copt, const CommonOptions& common, std::ostream& out,
                   std::ostream& err) {
  BatchOptions b;
  b.input = a.input, b.output_dir = a.output, b.emit = a.emit, b.compile = copt, b.diag = common.diag;
  b.ply.encoding = a.ply_encoding == "ascii" ? PlyEncoding::Ascii : PlyEncoding::BinaryLittleEndian;
  b.ply.double_precision = !a.ply_float;
  b.obj.normals = a.obj_normals;
  b.diagnostics_json = common.diagnostics_format == "json";
  b.color = common.color == "always" || (common.color == "auto" && &err == &std::cerr && ::isatty(2));
  b.progress = &err == &std::cerr && ::isatty(2);
  b.stats = a.stats || !a.stats_format.empty() ? (a.stats_format.empty() ? "text" : a.stats_format) : "";
  if (!a.shard.empty()) std::tie(b.shard, b.shards) = *parse_shard(a.shard);
  return run_batch(b, out, err);
}

// The back end: the compiled unit in the chosen kind to `output`, atomically;
// a failure to write is an io-error in diags.
void write_result(const CompileArgs& a, std::string output, LoadedFile& lf, const std::string& command_line,
                  DiagnosticEngine& diags, std::ostream& out) {
  const std::string& emit = a.emit;
  auto report_io = [&](bool ok, const std::string& error) {
    if (!ok) diags.report(DiagKind::IoError, SourceRange{}, "{}", error);
  };
  std::string bytes, error;
  Mesh storage;
  if (emit == "ply") {
    PlyOptions o;
    o.encoding = a.ply_encoding == "ascii" ? PlyEncoding::Ascii : PlyEncoding::BinaryLittleEndian;
    o.double_precision = !a.ply_float;
    o.normals = a.normals;
    // Streamed to the file: a large mesh's PLY is never one block in memory,
    // nor copied to leave out unused vertices.
    const Mesh& mesh = lf.unit.stack.mesh;
    return report_io(write_output(output, [&](ByteSink& sink) { write_compacted_ply(mesh, o, sink); }, out, error),
                     error);
  }
  if (emit == "html") {
    ReportInput report{{ReportUnit{&lf.unit, a.input, diags.diagnostics()}}, command_line, a.input};
    return report_io(write_output(output, [&](ByteSink& sink) { write_report(report, sink); }, out, error), error);
  }
  if (emit == "obj") {
    ObjOptions o;
    o.normals = a.obj_normals || a.normals;
    bytes = write_obj(compacted(lf.unit.stack.mesh, storage), o);
  } else if (emit == "stl" || emit == "vtp") {
    const Mesh& mesh = compacted(lf.unit.stack.mesh, storage);
    bytes = emit == "vtp" ? write_vtp(mesh)
                          : write_stl(mesh, {a.stl_encoding == "ascii" ? StlEncoding::Ascii : StlEncoding::Binary});
  } else if (emit == "sdl") {
    annotate_bridges(lf.unit);
    bytes = print_sdl(lf.unit.ast);
  } else if (emit == "ir") {
    std::ostringstream ss;
    dump_ir(ss, lf.unit, a.stop_after.empty() ? "verify-mesh" : a.stop_after);
    bytes = ss.str();
    if (output.empty()) output = "-";
  }
  if (emit != "none") report_io(write_output(output, bytes, out, error), error);
}

void print_times(const std::vector<PhaseTime>& times, std::ostream& err) {
  double wall = 0, cpu = 0;
  long faults = 0;
  err << "sdlc: time per phase: wall s (process CPU s, all threads), resident MB at its end (peak so far), "
         "minor page faults; heap on " << heap_page_note() << "\n";
  for (const auto& t : times) {
    err << fmt::format("  {:<22} {:8.4f} ({:.4f}) {:7.1f} ({:.1f}) {:8}\n", t.name, t.wall, t.cpu, t.resident_mb,
                       t.peak_mb, t.minor_faults);
    wall += t.wall, cpu += t.cpu, faults += t.minor_faults;
  }
  err << fmt::format("  {:<22} {:8.4f} ({:.4f}) {:7.1f} ({:.1f}) {:8}\n", "total", wall, cpu, resident_mb(),
                     peak_resident_mb(), faults);
}

// How far into the source text printing the diagnostics reads: their
// locations' and notes' ends (the line index scans up to there).
std::uint32_t text_read_back(const DiagnosticEngine& diags) {
  std::uint32_t end = 0;
  for (const auto& d : diags.diagnostics()) {
    if (d.range.file) end = std::max(end, d.range.span.end);
    for (const auto& n : d.notes)
      if (n.range.file) end = std::max(end, n.range.span.end);
  }
  return end;
}

// The phases: parse the command line, answer queries or refuse it, pick the
// output kind, then read, run the pipeline, write, report.
int run_compile(std::vector<std::string> args, std::istream& in, std::ostream& out, std::ostream& err) {
  const std::string command_line = shell_command_line("sdlc", args);  // for the HTML report
  CommonOptions common;
  if (!take_warning_flags(args, common, err)) return 2;
  CLI::App app{"", "sdlc"};
  describe_compile(app);
  CompileArgs a;
  add_common(app, common);
  add_io_options(app, a);
  add_surface_options(app, a);
  add_output_and_debug_options(app, a);
  if (auto code = parse_args(app, args, out, err)) return *code;
  if (auto code = answer_query(a, out)) return *code;
  if (auto code = usage_error(a, err)) return *code;
  common.diag.error_limit = common.error_limit;
  DiagnosticEngine diags(common.diag);

  std::string output = a.output;
  if (output.empty() && a.emit != "none" && a.emit != "ir" && !a.all)
    output = std::filesystem::path(a.input).stem().string() + "." + (a.emit.empty() ? "ply" : a.emit);
  if (a.emit.empty()) a.emit = a.all ? "ply" : kind_from_extension(output);
  if (a.emit.empty()) {
    diags.report(DiagKind::UnknownFormat, SourceRange{},
                 "cannot tell the output format of '{}'; use a .ply, .obj, .stl, .vtp, .sdl or .html name or "
                 "--emit=ply|obj|stl|vtp|sdl|html",
                 output);
    flush_diagnostics(diags, common, err);
    return 1;
  }
  CompileOptions copt = compile_options(a);
  set_heap_thresholds(heap_thresholds(input_file_size(a.input), copt.fit.mode != FitMode::None, std::getenv("SDLC_HEAP"),
                                      std::getenv("GLIBC_TUNABLES")));
  if (a.all) return compile_series(a, copt, common, out, err);

  PipelineOptions pipe;
  pipe.stop_after = a.stop_after;
  pipe.dump_after = a.dump_after;
  pipe.verify_each = a.verify_each;
  std::vector<PhaseTime> times;
  if (a.time_passes) pipe.times = &times;
  auto timed = [&](const char* name, auto&& f) {
    const double w0 = wall_clock(), c0 = process_cpu_clock();
    const long f0 = minor_faults();
    f();
    if (a.time_passes)
      times.push_back({name, wall_clock() - w0, process_cpu_clock() - c0, peak_resident_mb(), resident_mb(),
                       minor_faults() - f0});
  };

  LoadedFile lf;
  const std::size_t before = diags.error_count();
  const bool imported = is_import_path(a.input);
  bool loaded = false;
  timed(imported ? "import + parse" : "read + parse", [&] {
    loaded = imported ? load_imported(a.input, a.roi, diags, lf) : load(a.input, in, diags, lf, a.max_bytes, a.threads);
  });
  if (loaded && diags.error_count() == before) {
    // Annotated SDL writes back what the passes up to lower-branches chose
    // (inferred names and bridges, bridge points).
    if (a.emit == "sdl" && a.stop_after.empty()) pipe.stop_after = "lower-branches";
    copt.import_thickness = lf.section_thickness;
    pipe.release_front_end = a.emit != "sdl" && a.emit != "html";
    pipe.release_contour_points = pipe.release_front_end && a.emit != "ir" && pipe.dump_after.empty() &&
                                  !pipe.verify_each && !copt.verify_each;
    run_pipeline(lf.unit, copt, pipe, diags, err);
  }
  // The HTML report is also written for an input with errors: it shows them.
  if (!diags.has_errors() || (a.emit == "html" && lf.source))
    timed("write", [&] { write_result(a, output, lf, command_line, diags, out); });
  // The IR and mesh are written: free them before the diagnostics are
  // printed, which reads a released source text back, and give their pages
  // back when that reads far into it (those pages add to what is resident).
  // Not for a remark at line 1: the trim cost 3 ms of the vessel tree's 0.3 s.
  if (pipe.release_front_end) {
    lf.unit.stack = ir::Stack{};
    if (text_read_back(diags) > (1u << 20)) give_back_freed_memory();
  }
  if (!diags.has_errors() && a.stats && lf.source)
    (output == "-" ? err : out) << fit_summary(lf.unit) << format_report(lf.unit.mesh_report) << "ends: " << a.ends
                                << '\n';
  flush_diagnostics(diags, common, err);
  if (a.time_passes) print_times(times, err);
  return diags.has_errors() ? 1 : 0;
}

// ---------------------------------------------------------------- infer

// `sdlc infer FILE --method=M -o OUT.sdl`: the front end and the
// infer-correspondence pass, then the tree as annotated SDL.
int run_infer(std::vector<std::string> args, std::istream& in, std::ostream& out, std::ostream& err) {
  CommonOptions common;
  if (!take_warning_flags(args, common, err)) return 2;
  CLI::App app{"sdlc infer: decide which contours correspond and write annotated SDL (names, bridges, comments)",
               "sdlc infer"};
  std::string input, output = "-", method = "auto", repair = "auto";
  add_common(app, common);
  app.add_option("input", input, "SDL file ('-' for standard input)")->required();
  app.add_option("-o,--output", output, "annotated SDL file (default: standard output)");
  app.add_option("--method", method, "mst, cylinders, overlap or auto (default)")
      ->check(CLI::IsMember({"mst", "cylinders", "overlap", "auto"}));
  app.add_option("--repair", repair, "auto (default: repair self-crossing and overlapping contours, warning each) or none")
      ->check(CLI::IsMember({"auto", "none"}));
  if (auto code = parse_args(app, args, out, err)) return *code;
  common.diag.error_limit = common.error_limit;
  DiagnosticEngine diags(common.diag);
  CompileOptions copt;
  copt.infer = *infer_method_from_name(method);
  copt.repair = repair == "none" ? RepairMode::None : RepairMode::Auto;
  PipelineOptions pipe;
  pipe.stop_after = "infer-correspondence";
  LoadedFile lf;
  std::size_t before = diags.error_count();
  if (load(input, in, diags, lf) && diags.error_count() == before) run_pipeline(lf.unit, copt, pipe, diags, err);
  if (!diags.has_errors()) {
    std::string error;
    if (!write_output(output, print_sdl(lf.unit.ast), out, error))
      diags.report(DiagKind::IoError, SourceRange{}, "{}", error);
  }
  flush_diagnostics(diags, common, err);
  return diags.has_errors() ? 1 : 0;
}

}  // namespace

int run_driver(const std::vector<std::string>& args_in, std::istream& in, std::ostream& out, std::ostream& err) {
  std::vector<std::string> args = args_in;
  std::string mode = args.empty() ? "" : args.front();
  try {
    if (mode == "lint") return run_lint({args.begin() + 1, args.end()}, in, out, err);
    if (mode == "fmt") return run_fmt({args.begin() + 1, args.end()}, in, out, err);
    if (mode == "infer") return run_infer({args.begin() + 1, args.end()}, in, out, err);
    if (mode == "check-mesh") return run_check_mesh({args.begin() + 1, args.end()}, in, out, err);
    // `sdlc import FILE --all ...` is the whole-series compile.
    if (mode == "import" && std::find(args.begin(), args.end(), "--all") != args.end())
      return run_compile({args.begin() + 1, args.end()}, in, out, err);
    if (mode == "import")
      return run_import_command({args.begin() + 1, args.end()}, in, out, err,
                                [](const ast::File& f) { return print_sdl(f); });
    return run_compile(args, in, out, err);
  } catch (const std::bad_alloc&) {
    err << "sdlc: error: out of memory\n";
  } catch (const std::exception& e) {
    err << "sdlc: internal error: " << e.what() << "\n";
  }
  return 70;  // EX_SOFTWARE
}

}  // namespace sdl
