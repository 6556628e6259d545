// The whole-series batch (batch.hpp). Objects compile on worker threads,
// each into a diagnostics engine of its own; what they report is printed in
// object order as soon as every earlier object is done, so the output is
// the same on any number of threads. The table is written last, atomically.
#include "compiler/batch.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <memory>
#include <mutex>
#include <ostream>
#include <set>
#include <sstream>

#include "compiler/files.hpp"
#include "compiler/import/import.hpp"
#include "compiler/pipeline.hpp"
#include "grammar/parser.hpp"
#include "grammar/printer.hpp"
#include "runtime/parallel.hpp"

namespace sdl {
namespace {

namespace fs = std::filesystem;

// Diagnostics that say the input was changed so that it compiles: counted
// in the table's `repairs` column.
bool is_repair(DiagKind k) {
  switch (k) {
    case DiagKind::RepeatedPoint:
    case DiagKind::ClosingPoint:
    case DiagKind::AutoBridge:
    case DiagKind::ImportKeyhole:
    case DiagKind::LoneSlab:
    case DiagKind::RepairedContour:
    case DiagKind::MergedContours:
      return true;
    default:
      return false;
  }
}

struct ObjectResult {
  Measurement row;
  std::string text;  // rendered diagnostics (text mode)
  // JSON mode prints every diagnostic in one array at the end; their
  // locations point into the object's source, kept until then.
  std::unique_ptr<SourceFile> source;
  std::vector<Diagnostic> diagnostics;
  bool done = false;
};

void write_mesh(const Unit& unit, const std::string& path, const BatchOptions& o, DiagnosticEngine& diags) {
  std::ostringstream unused;
  std::string error;
  Mesh storage;
  const Mesh& mesh = compacted(unit.stack.mesh, storage);
  bool ok = o.emit == "obj" ? write_output(path, write_obj(mesh, o.obj), unused, error)
                            : write_output(path, [&](ByteSink& sink) { write_ply(mesh, o.ply, sink); }, unused, error);
  if (!ok) diags.report(DiagKind::IoError, SourceRange{}, "{}", error);
}

// What `sdlc INPUT --roi NAME -o PATH` does for one structure, with the
// diagnostics kept in `r` instead of printed.
void compile_object(const ImportedStructure& s, const std::string& path, const BatchOptions& o, unsigned threads,
                    ObjectResult& r) {
  DiagnosticEngine diags(o.diag);
  auto source = std::make_unique<SourceFile>(o.input + "#" + s.name, render_imported(s, [](const ast::File& f) {
                                               return print_sdl(f);
                                             }));
  Unit unit;
  unit.source = source.get();
  unit.ast = parse_sdl(*source, diags);
  if (!diags.has_errors()) {
    CompileOptions copt = o.compile;
    copt.threads = threads;
    copt.import_thickness = s.section_thickness.value_or(0);
    std::ostringstream dump;
    run_pipeline(unit, copt, mesh_pipeline(), diags, dump);
  }
  if (!diags.has_errors() && o.emit != "none") write_mesh(unit, path, o, diags);

  auto& m = r.row;
  m.ok = !diags.has_errors();
  if (!m.ok) m.file.clear();
  const auto& rep = unit.mesh_report;
  if (m.ok) {
    m.triangles = rep.triangles;
    m.area = rep.area;
    m.volume = rep.volume;
    m.components = rep.components;
    m.genus = rep.genus;
    m.added_points = rep.added_vertices;
  }
  for (const auto& d : diags.diagnostics()) m.repairs += is_repair(d.kind) ? 1 : 0;
  if (o.diagnostics_json) {
    r.diagnostics = diags.diagnostics();
    r.source = std::move(source);
  } else {
    std::ostringstream text;
    TextPrinterOptions p;
    p.color = o.color;
    print_text(text, diags.diagnostics(), p);
    r.text = text.str();
  }
}

// The progress bar: one line on a terminal, redrawn in place.
class Progress {
 public:
  Progress(std::ostream& err, bool on, std::size_t total) : err_(err), on_(on), total_(total) {}
  void clear() {
    if (on_ && drawn_) err_ << "\r\033[K";
    drawn_ = false;
  }
  void draw(std::size_t done, std::size_t failed) {
    if (!on_) return;
    constexpr std::size_t width = 30;
    std::size_t filled = total_ ? done * width / total_ : width;
    err_ << "\r\033[K[" << std::string(filled, '#') << std::string(width - filled, ' ') << "] " << done << '/'
         << total_ << " objects";
    if (failed) err_ << ", " << failed << " failed";
    err_.flush();
    drawn_ = true;
  }

 private:
  std::ostream& err_;
  bool on_;
  std::size_t total_;
  bool drawn_ = false;
};

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + '"';
}

std::string json_text(std::string_view s) {
  std::string q = "\"";
  for (char ch : s) {
    auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') q += {'\\', ch};
    else if (c < 0x20) q += fmt::format("\\u{:04x}", c);
    else q += ch;
  }
  return q + '"';
}

// Shortest text that reads back to the same double.
std::string number(double v) { return fmt::format("{}", v); }

std::string measurements_path(const BatchOptions& o) {
  std::string leaf =
      o.shards == 1 ? "measurements.csv" : fmt::format("measurements-{}-of-{}.csv", o.shard, o.shards);
  return (fs::path(o.output_dir) / leaf).string();
}

// Imports the series and picks this shard's objects; false when the series
// cannot be read. Its diagnostics are printed, or in JSON kept for the one
// array printed at the end.
bool select_objects(const BatchOptions& o, std::vector<ImportedStructure>& structures,
                    std::vector<std::size_t>& share, std::vector<Diagnostic>& json_diags, std::ostream& err) {
  DiagnosticEngine diags(o.diag);
  auto imported = import_contours(o.input, ImportFormat::Auto, ImportOptions{}, diags);
  if (o.diagnostics_json) {
    json_diags = diags.diagnostics();
    if (!imported || diags.has_errors()) print_json(err, json_diags);
  } else {
    TextPrinterOptions p;
    p.color = o.color;
    print_text(err, diags.diagnostics(), p);
  }
  if (!imported || diags.has_errors()) return false;
  structures = std::move(*imported);
  for (std::size_t i = 0; i < structures.size(); ++i)
    if (i % o.shards == o.shard - 1) share.push_back(i);
  return true;
}

}  // namespace

std::optional<std::pair<std::size_t, std::size_t>> parse_shard(std::string_view text) {
  auto slash = text.find('/');
  if (slash == std::string_view::npos) return std::nullopt;
  auto num = [](std::string_view s, std::size_t& v) {
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return !s.empty() && ec == std::errc{} && p == s.data() + s.size();
  };
  std::size_t k = 0, n = 0;
  if (!num(text.substr(0, slash), k) || !num(text.substr(slash + 1), n) || k < 1 || k > n) return std::nullopt;
  return std::pair{k, n};
}

std::vector<std::string> safe_file_stems(const std::vector<std::string>& names) {
  std::vector<std::string> stems;
  std::set<std::string> taken;  // lower case: case-insensitive file systems
  auto lower = [](std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  for (const auto& name : names) {
    std::string stem;
    for (unsigned char c : name) stem += std::isalnum(c) || c == '-' || c == '_' || c == '.' ? char(c) : '_';
    if (stem.empty() || stem.front() == '.') stem.insert(0, "_");
    std::string s = stem;
    for (std::size_t k = 2; !taken.insert(lower(s)).second; ++k) s = fmt::format("{}_{}", stem, k);
    stems.push_back(s);
  }
  return stems;
}

std::string measurements_csv(const std::vector<Measurement>& rows) {
  std::string s =
      "index,object,file,units,sections,contours,points,triangles,area,volume,components,genus,repairs,"
      "added_points,ends,status\n";
  for (const auto& m : rows) {
    s += fmt::format("{},{},{},{},{},{},{},", m.index, csv_field(m.object), csv_field(m.file), csv_field(m.units),
                     m.sections, m.contours, m.points);
    if (m.ok)
      s += fmt::format("{},{},{},{},{},", m.triangles, number(m.area), number(m.volume), m.components, m.genus);
    else
      s += ",,,,,";
    s += fmt::format("{},{},{},{}\n", m.repairs, m.ok ? std::to_string(m.added_points) : "", m.ends,
                     m.ok ? "ok" : "failed");
  }
  return s;
}

std::string measurements_json(const std::vector<Measurement>& rows) {
  std::string s = "[";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& m = rows[i];
    s += fmt::format("{}{{\"index\":{},\"object\":{},\"file\":{},\"units\":{},\"sections\":{},\"contours\":{},"
                     "\"points\":{},",
                     i ? ",\n " : "\n ", m.index, json_text(m.object), json_text(m.file), json_text(m.units),
                     m.sections, m.contours, m.points);
    if (m.ok)
      s += fmt::format("\"triangles\":{},\"area\":{},\"volume\":{},\"components\":{},\"genus\":{},", m.triangles,
                       number(m.area), number(m.volume), m.components, m.genus);
    else
      s += "\"triangles\":null,\"area\":null,\"volume\":null,\"components\":null,\"genus\":null,";
    s += fmt::format("\"repairs\":{},\"added_points\":{},\"ends\":\"{}\",\"status\":\"{}\"}}", m.repairs,
                     m.ok ? std::to_string(m.added_points) : "null", m.ends, m.ok ? "ok" : "failed");
  }
  return s + (rows.empty() ? "]\n" : "\n]\n");
}

int run_batch(const BatchOptions& o, std::ostream& out, std::ostream& err) {
  std::vector<ImportedStructure> structures;
  std::vector<std::size_t> share;
  std::vector<Diagnostic> all_diags;  // JSON mode: printed as one array at the end
  if (!select_objects(o, structures, share, all_diags, err)) return 1;
  std::error_code ec;
  fs::create_directories(o.output_dir, ec);
  if (ec) {
    err << "sdlc: error: cannot create folder '" << o.output_dir << "': " << ec.message() << " [io-error]\n";
    return 1;
  }
  std::vector<std::string> names;
  for (const auto& s : structures) names.push_back(s.name);
  const auto stems = safe_file_stems(names);
  const std::string ext = o.emit == "obj" ? ".obj" : ".ply";

  std::vector<ObjectResult> results(share.size());
  for (std::size_t j = 0; j < share.size(); ++j) {
    const auto& s = structures[share[j]];
    auto& m = results[j].row;
    m.index = share[j];
    m.object = s.name;
    m.file = o.emit == "none" ? "" : stems[share[j]] + ext;  // cleared if it fails
    m.units = s.units;
    m.ends = o.compile.ends == EndsMode::HalfSlab ? "half-slab" : "contour";
    m.sections = s.sections, m.contours = s.contours, m.points = s.points;
  }
  // Threads over objects; an object gets the rest when there are fewer
  // objects than threads.
  const unsigned all = resolve_threads(o.compile.threads);
  const unsigned pool = static_cast<unsigned>(std::clamp<std::size_t>(share.size(), 1, all));
  const unsigned per_object = std::max(1u, all / pool);

  std::mutex lock;
  std::size_t printed = 0, done = 0, failed = 0;
  Progress progress(err, o.progress, share.size());
  progress.draw(0, 0);
  parallel_for(share.size(), pool, [&](std::size_t j) {
    auto& r = results[j];
    try {
      compile_object(structures[share[j]], (fs::path(o.output_dir) / r.row.file).string(), o, per_object, r);
    } catch (const std::exception& e) {  // a bug in a pass fails this object only
      r.row.ok = false;
      r.row.file.clear();
      r.text += fmt::format("sdlc: internal error compiling {}#{}: {}\n", o.input, r.row.object, e.what());
    }
    std::lock_guard<std::mutex> g(lock);
    r.done = true;
    ++done;
    failed += r.row.ok ? 0 : 1;
    progress.clear();
    for (; printed < results.size() && results[printed].done; ++printed) {
      err << results[printed].text;
      std::string().swap(results[printed].text);
    }
    progress.draw(done, failed);
  });
  progress.clear();

  std::vector<Measurement> rows;
  for (auto& r : results) {
    rows.push_back(r.row);
    all_diags.insert(all_diags.end(), r.diagnostics.begin(), r.diagnostics.end());
  }
  std::string error;
  bool table_ok = write_output(measurements_path(o), measurements_csv(rows), out, error);
  if (o.diagnostics_json) print_json(err, all_diags);
  if (o.stats == "json") out << measurements_json(rows);
  else if (!o.stats.empty()) out << measurements_csv(rows);
  if (!table_ok) err << "sdlc: error: " << error << " [io-error]\n";

  std::string failures;
  for (const auto& m : rows)
    if (!m.ok) failures += (failures.empty() ? "" : ", ") + m.object;
  if (!o.diagnostics_json) {
    err << fmt::format("sdlc: {} of {} object{} compiled", rows.size() - failed, rows.size(),
                       rows.size() == 1 ? "" : "s");
    if (o.shards > 1) err << fmt::format(" (shard {} of {}; the series has {})", o.shard, o.shards, structures.size());
    if (failed) err << fmt::format("; {} failed: {}", failed, failures);
    err << "; measurements in " << measurements_path(o) << '\n';
  }
  return failed || !table_ok ? 1 : 0;
}

}  // namespace sdl
