// The sdlc command line. `sdlc FILE -o OUT` compiles; `lint`, `fmt` and
// `check-mesh` are the other front doors. Every mode parses its own options,
// collects diagnostics in one engine and prints them once, at the end.
#include "compiler/driver.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <ostream>
#include <sstream>
#include <unistd.h>

#include "compiler/annotate.hpp"
#include "compiler/files.hpp"
#include "compiler/import/import.hpp"
#include "compiler/pipeline.hpp"
#include "grammar/parser.hpp"
#include "grammar/printer.hpp"
#include "passes/registry.hpp"
#include "runtime/mesh/mesh_check.hpp"
#include "runtime/mesh/mesh_io.hpp"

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
  std::string error;
  auto text = read_input(path, in, error);
  if (!text) {
    diags.report(DiagKind::IoError, SourceRange{}, "{}", error);
    return false;
  }
  if (text->size() > std::min(max_bytes, kMaxInput)) {
    diags.report(DiagKind::InputTooLarge, SourceRange{}, "'{}' is {} bytes; the limit is {} bytes", path,
                 text->size(), std::min(max_bytes, kMaxInput));
    return false;
  }
  lf.source = std::make_unique<SourceFile>(path == "-" ? "<stdin>" : path, std::move(*text));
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
  app.add_option("file", file, "mesh file (.ply or .obj; '-' for standard input with --format)")->required();
  app.add_option("--format", format, "ply or obj (default: from the extension)")
      ->check(CLI::IsMember({"ply", "obj"}));
  app.add_flag("--open", open, "accept boundary loops (meshes compiled with --caps=none)");
  app.add_flag("--no-self-intersections", no_intersections, "skip the self-intersection test");
  if (auto code = parse_args(app, args, out, err)) return *code;
  if (format.empty()) {
    auto ext = std::filesystem::path(file).extension().string();
    if (ext == ".ply" || ext == ".obj") format = ext.substr(1);
  }
  if (format.empty()) {
    err << "sdlc: error: cannot tell the format of '" << file << "'; use --format=ply|obj [unknown-format]\n";
    return 1;
  }
  std::string error;
  auto bytes = read_input(file, in, error);
  if (!bytes) {
    err << "sdlc: error: " << error << " [io-error]\n";
    return 1;
  }
  auto mesh = format == "ply" ? read_ply(*bytes, error) : read_obj(*bytes, error);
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

struct EmitChoice {
  std::string kind;  // obj, ply, sdl, ir, none
};

std::string kind_from_extension(const std::string& path) {
  auto ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".obj") return "obj";
  if (ext == ".ply") return "ply";
  if (ext == ".sdl") return "sdl";
  return {};
}

std::string pass_list() {
  std::string s;
  for (const auto& p : all_passes()) s += fmt::format("  {:<21} {}\n", p.name, p.summary);
  return s;
}

// The help text after the options: the passes, what the searches cost, the warning flags.
void add_compile_footer(CLI::App& app) {
  app.footer("Passes, in order (for --stop-after / --dump-after):\n" + pass_list() +
             "\nTiling costs per contour pair of m and n points: --search=fixed-start runs one DP from the\n"
             "closest pair of points, O(mn) at worst; with the area metric it visits only the grid cells\n"
             "lower bounds cannot rule out (about 6% for similar sections: ~0.1 ms at 400 x 400).\n"
             "--search=exact finds the optimum over all tilings: the fixed-start tiling unless a bound over\n"
             "every other start says otherwise, about 2x fixed-start for similar sections, O(mn log m) at\n"
             "worst (the other metrics always take that tabulated search, ~0.9 ms at 400 x 400).\n"
             "Warnings: -W<code> enables, -Wno-<code> disables, -Werror makes them errors (sdlc --list-diagnostics).");
}

// --version, --list-passes, --list-diagnostics: the exit status once answered.
std::optional<int> answer_info_flags(bool version, bool list_passes, bool list_diags, std::ostream& out) {
  if (version) {
    out << kVersion << '\n';
    return 0;
  }
  if (list_passes) {
    out << pass_list();
    return 0;
  }
  if (list_diags) {
    for (const auto& k : all_diag_kinds())
      out << fmt::format("{:<26} {:<8} {}\n", k.code, severity_name(k.default_severity), k.summary);
    return 0;
  }
  return std::nullopt;
}

// An input, and passes that exist for --stop-after and --dump-after; false after saying what is wrong.
bool check_compile_args(const std::string& input, const std::string& stop_after,
                        const std::vector<std::string>& dump_after, std::ostream& err) {
  if (input.empty()) {
    err << "sdlc: error: no input file; try 'sdlc --help'\n";
    return false;
  }
  if (!stop_after.empty() && !find_pass(stop_after)) {
    err << "sdlc: error: --stop-after: no pass named '" << stop_after << "'; try 'sdlc --list-passes'\n";
    return false;
  }
  for (const auto& d : dump_after)
    if (d != "all" && !find_pass(d)) {
      err << "sdlc: error: --dump-after: no pass named '" << d << "'; try 'sdlc --list-passes'\n";
      return false;
    }
  return true;
}

// The back end: the mesh as OBJ or PLY (streamed), annotated SDL, or the IR dump, written atomically.
void write_result(LoadedFile& lf, const std::string& emit, std::string& output, const std::string& stop_after,
                  bool obj_normals, const std::string& ply_encoding, bool ply_float, std::ostream& out,
                  DiagnosticEngine& diags) {
  std::string bytes;
  if (emit == "obj") {
    ObjOptions o;
    o.normals = obj_normals;
    Mesh storage;
    bytes = write_obj(compacted(lf.unit.stack.mesh, storage), o);
  } else if (emit == "ply") {
    PlyOptions o;
    o.encoding = ply_encoding == "ascii" ? PlyEncoding::Ascii : PlyEncoding::BinaryLittleEndian;
    o.double_precision = !ply_float;
    // Streamed to the file: a large mesh's PLY is never one block in memory.
    std::string error;
    Mesh storage;
    const Mesh& mesh = compacted(lf.unit.stack.mesh, storage);
    if (!write_output(output, [&](ByteSink& sink) { write_ply(mesh, o, sink); }, out, error))
      diags.report(DiagKind::IoError, SourceRange{}, "{}", error);
    return;
  } else if (emit == "sdl") {
    annotate_bridges(lf.unit);
    bytes = print_sdl(lf.unit.ast);
  } else if (emit == "ir") {
    std::ostringstream ss;
    dump_ir(ss, lf.unit, stop_after.empty() ? "verify-mesh" : stop_after);
    bytes = ss.str();
    if (output.empty()) output = "-";
  }
  std::string error;
  if (emit != "none" && !write_output(output, bytes, out, error))
    diags.report(DiagKind::IoError, SourceRange{}, "{}", error);
}

// --time-passes: each phase and the total, on standard error.
void print_phase_times(const std::vector<PhaseTime>& times, std::ostream& err) {
  double wall = 0, cpu = 0;
  err << "sdlc: time per phase: wall s (process CPU s, all threads)\n";
  for (const auto& t : times) {
    err << fmt::format("  {:<22} {:8.4f} ({:.4f})\n", t.name, t.wall, t.cpu);
    wall += t.wall, cpu += t.cpu;
  }
  err << fmt::format("  {:<22} {:8.4f} ({:.4f})\n", "total", wall, cpu);
}

int run_compile(std::vector<std::string> args, std::istream& in, std::ostream& out, std::ostream& err) {
  CommonOptions common;
  if (!take_warning_flags(args, common, err)) return 2;
  CLI::App app{"sdlc: compile stacks of planar contours (SDL) into closed triangle meshes\n\n"
               "usage: sdlc [options] FILE.sdl -o OUT.{ply,obj,sdl}\n"
               "       sdlc lint FILE...        check SDL files\n"
               "       sdlc fmt [-i|--check] FILE...  canonical formatting\n"
               "       sdlc check-mesh FILE.{ply,obj}  verify a mesh\n"
               "       sdlc infer FILE [--method=M] -o OUT.sdl  infer correspondence, write annotated SDL\n",
               "sdlc"};
  add_compile_footer(app);
  std::string input, output, emit, metric = "area", search = "exact", caps = "flat", stop_after;
  std::string ply_encoding = "binary", canyon_score = "delaunay", roi, infer = "name", lone = "skip";
  double slab_thickness = 0;
  std::size_t max_bytes = kMaxInput;
  std::vector<std::string> dump_after;
  bool verify_each = false, stats = false, ply_float = false, obj_normals = false, version = false;
  bool list_passes = false, list_diags = false, auto_bridges = false, time_passes = false;
  unsigned threads = 0;
  add_common(app, common);
  app.add_option("input", input, "SDL file to compile ('-' for standard input)");
  app.add_option("-o,--output", output, "output file ('-' for standard output; format from the extension)");
  app.add_option("--roi,--object", roi,
                 "with an input from another tool (.dcm, .ser, .jser, .json, .csv): the structure to compile");
  app.add_option("--max-input-bytes", max_bytes, "refuse inputs larger than this (default and most: 4 GiB - 2)");
  app.add_option("--emit", emit, "output kind: ply, obj, sdl (annotated SDL), ir (IR dump), none")
      ->check(CLI::IsMember({"ply", "obj", "sdl", "ir", "none"}));
  app.add_option("--metric", metric, "tiling cost: area (default, minimum surface area), span (minimum span "
                                     "length), volume (maximum enclosed volume)")
      ->check(CLI::IsMember({"area", "span", "volume"}));
  app.add_option("--search", search, "tiling search: exact (default) or fixed-start")
      ->check(CLI::IsMember({"exact", "fixed-start"}));
  app.add_option("--caps", caps, "tube ends: flat (default, triangulated end contours) or none (open surface)")
      ->check(CLI::IsMember({"flat", "none"}));
  app.add_option("--canyon-score", canyon_score,
                 "edge-flip evaluation for canyons: delaunay (default, larger circumradius) or cross-canyon "
                 "(also penalises triangles with all corners on one wall)")
      ->check(CLI::IsMember({"delaunay", "cross-canyon"}));
  app.add_option("--infer", infer,
                 "correspondence: name (default, as written), mst, cylinders, overlap or auto (see 'sdlc infer')")
      ->check(CLI::IsMember({"name", "mst", "cylinders", "overlap", "auto"}));
  app.add_flag("--auto-bridges", auto_bridges,
               "where contours link ambiguously, add the missing ADJNEXT/ADJPREV bridge (with a remark) instead of "
               "an error");
  app.add_option("--lone", lone,
                 "contours linked to nothing in either neighbouring section: skip (default, with a warning) or slab "
                 "(extrude each into a slab of the section thickness; adds one point per point)")
      ->check(CLI::IsMember({"skip", "slab"}));
  app.add_option("--slab-thickness", slab_thickness,
                 "with --lone=slab: the slab thickness (default: the imported series' section thickness, else half "
                 "the spacing to the nearest section)")
      ->check(CLI::PositiveNumber);
  app.add_option("--ply-encoding", ply_encoding, "PLY encoding: binary (little-endian, default) or ascii")
      ->check(CLI::IsMember({"binary", "ascii"}));
  app.add_flag("--ply-float", ply_float, "PLY positions as float32 (default float64)");
  app.add_flag("--obj-normals", obj_normals, "write per-vertex normals in OBJ");
  app.add_option("--stop-after", stop_after, "stop after this pass (see the list below)");
  app.add_option("--dump-after", dump_after, "dump the IR to standard error after this pass ('all' for every pass)")
      ->delimiter(',');
  app.add_flag("--verify-each", verify_each, "check the IR's invariants after every pass");
  app.add_flag("--stats", stats, "print the mesh checker's report (counts, area, volume, genus, per tube)");
  app.add_flag("--time-passes", time_passes,
               "print the wall-clock and process CPU time of reading, each pass and writing, to standard error");
  app.add_option("-j,--threads", threads, "worker threads for the passes that split by section or section pair (default: all cores)");
  app.add_flag("--version", version, "print the version");
  app.add_flag("--list-passes", list_passes, "list the passes and exit");
  app.add_flag("--list-diagnostics", list_diags, "list every diagnostic code and exit");
  if (auto code = parse_args(app, args, out, err)) return *code;
  if (auto code = answer_info_flags(version, list_passes, list_diags, out)) return *code;
  if (!check_compile_args(input, stop_after, dump_after, err)) return 2;
  common.diag.error_limit = common.error_limit;
  DiagnosticEngine diags(common.diag);

  if (output.empty() && emit != "none" && emit != "ir") {
    if (input == "-") {
      err << "sdlc: error: reading standard input: name the output with -o FILE or -o -\n";
      return 2;
    }
    output = std::filesystem::path(input).stem().string() + "." + (emit.empty() ? "ply" : emit);
  }
  if (emit.empty()) emit = kind_from_extension(output);
  if (emit.empty()) {
    diags.report(DiagKind::UnknownFormat, SourceRange{},
                 "cannot tell the output format of '{}'; use a .ply, .obj or .sdl name or --emit=ply|obj|sdl",
                 output);
    flush_diagnostics(diags, common, err);
    return 1;
  }

  CompileOptions copt;
  copt.tiling.metric = metric == "span" ? TilingMetric::SpanLength
                       : metric == "volume" ? TilingMetric::Volume
                                            : TilingMetric::Area;
  copt.tiling.search = search == "fixed-start" ? TilingSearch::FixedStart : TilingSearch::Exact;
  copt.caps = caps == "none" ? CapMode::None : CapMode::Flat;
  copt.canyon_score = canyon_score == "cross-canyon" ? CanyonScore::CrossCanyon : CanyonScore::Delaunay;
  copt.verify_each = verify_each;
  copt.auto_bridges = auto_bridges;
  copt.lone = lone == "slab" ? LoneMode::Slab : LoneMode::Skip;
  copt.slab_thickness = slab_thickness;
  copt.threads = threads;
  copt.infer = *infer_method_from_name(infer);
  PipelineOptions pipe;
  pipe.stop_after = stop_after;
  pipe.dump_after = dump_after;
  pipe.verify_each = verify_each;

  std::vector<PhaseTime> times;
  if (time_passes) pipe.times = &times;
  auto timed = [&](const char* name, auto&& f) {
    const double w0 = wall_clock(), c0 = process_cpu_clock();
    f();
    if (time_passes) times.push_back({name, wall_clock() - w0, process_cpu_clock() - c0});
  };

  LoadedFile lf;
  std::size_t before = diags.error_count();
  bool loaded = false;
  timed(is_import_path(input) ? "import + parse" : "read + parse", [&] {
    loaded = is_import_path(input) ? load_imported(input, roi, diags, lf)
                                   : load(input, in, diags, lf, max_bytes, threads);
  });
  if (loaded && diags.error_count() == before) {
    // Annotated SDL writes back what the passes up to lower-branches chose
    // (inferred names and bridges, bridge points).
    if (emit == "sdl" && stop_after.empty()) pipe.stop_after = "lower-branches";
    copt.import_thickness = lf.section_thickness;
    run_pipeline(lf.unit, copt, pipe, diags, err);
  }
  if (!diags.has_errors()) timed("write", [&] {
    write_result(lf, emit, output, stop_after, obj_normals, ply_encoding, ply_float, out, diags);
  });
  if (!diags.has_errors() && stats && lf.source) (output == "-" ? err : out) << format_report(lf.unit.mesh_report);
  flush_diagnostics(diags, common, err);
  if (time_passes) print_phase_times(times, err);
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
  std::string input, output = "-", method = "auto";
  add_common(app, common);
  app.add_option("input", input, "SDL file ('-' for standard input)")->required();
  app.add_option("-o,--output", output, "annotated SDL file (default: standard output)");
  app.add_option("--method", method, "mst, cylinders, overlap or auto (default)")
      ->check(CLI::IsMember({"mst", "cylinders", "overlap", "auto"}));
  if (auto code = parse_args(app, args, out, err)) return *code;
  common.diag.error_limit = common.error_limit;
  DiagnosticEngine diags(common.diag);
  CompileOptions copt;
  copt.infer = *infer_method_from_name(method);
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
