// `sdlc import`: converts a file from another tool into one SDL file per
// structure (or the one --roi/--object picks), or lists what the file holds.
// Every output is rendered before anything is written, and written through a
// temporary file in its folder, so an error leaves no file behind.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <set>
#include <unistd.h>

#include "compiler/import/detail.hpp"

namespace sdl {
namespace {

namespace fs = std::filesystem;

struct Output {
  std::string path;  // "-" for standard output
  std::string text;
  std::string temp;
};

void flush(const DiagnosticEngine& diags, std::ostream& err) {
  TextPrinterOptions p;
  p.show_source = false;
  print_text(err, diags.diagnostics(), p);
  auto summary = summary_line(diags);
  if (!summary.empty()) err << summary << '\n';
}

void list(std::ostream& out, const std::string& file, const std::vector<ImportedStructure>& v) {
  std::size_t w = 9;
  for (const auto& s : v) w = std::max(w, s.name.size());
  out << fmt::format("{}: {} structure{}\n", file, v.size(), v.size() == 1 ? "" : "s");
  out << fmt::format("  {:<{}}  {:>8}  {:>8}  {:>8}  units\n", "structure", w, "sections", "contours", "points");
  for (const auto& s : v)
    out << fmt::format("  {:<{}}  {:>8}  {:>8}  {:>8}  {}\n", s.name, w, s.sections, s.contours, s.points,
                       s.units.empty() ? "-" : s.units);
}

// Writes every output to its temporary file, then renames them all; on a
// failure removes what it made and says why.
bool write_all(std::vector<Output>& outs, std::ostream& out, std::string& error) {
  auto cleanup = [&] {
    for (auto& o : outs) {
      if (o.temp.empty()) continue;
      std::remove(o.temp.c_str());
      o.temp.clear();
    }
  };
  for (std::size_t i = 0; i < outs.size(); ++i) {
    auto& o = outs[i];
    if (o.path == "-") continue;
    fs::path target(o.path);
    fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    o.temp = (dir / fmt::format(".{}.tmp.{}.{}", target.filename().string(), ::getpid(), i)).string();
    std::ofstream f(o.temp, std::ios::binary | std::ios::trunc);
    if (f) f.write(o.text.data(), static_cast<std::streamsize>(o.text.size()));
    if (f) f.flush();
    if (!f) {
      error = fmt::format("cannot write '{}': {}", o.path, std::strerror(errno));
      f.close();
      cleanup();
      return false;
    }
  }
  for (auto& o : outs) {
    if (o.path == "-") continue;
    std::error_code ec;
    fs::rename(o.temp, o.path, ec);
    if (ec) {
      error = fmt::format("cannot write '{}': {}", o.path, ec.message());
      cleanup();
      return false;
    }
    o.temp.clear();
  }
  for (auto& o : outs)
    if (o.path == "-") out << o.text;
  out.flush();
  return true;
}

}  // namespace

int run_import_command(std::vector<std::string> args, std::istream& /*in*/, std::ostream& out, std::ostream& err,
                       const std::function<std::string(const ast::File&)>& print) {
  CLI::App app{"sdlc import: convert contours from another tool into SDL, one file per structure",
               "sdlc import"};
  std::string input, output, roi, object, format_name = "auto";
  bool list_only = false;
  app.add_option("file", input, "DICOM RTSTRUCT, Reconstruct .ser (or its folder), PyReconstruct .jser, JSON, CSV")
      ->required();
  app.add_option("-o,--output", output,
                 "output: a file (one structure), '-' (standard output), a folder ending in '/', or a pattern "
                 "where {} stands for the structure name; default {}.sdl, or standard output with --roi/--object");
  app.add_option("--roi", roi, "import only this ROI (RTSTRUCT)");
  app.add_option("--object", object, "import only this object (Reconstruct, PyReconstruct)");
  app.add_flag("--list", list_only, "list the structures with their sections, contours and points; write nothing");
  app.add_option("--format", format_name, "auto (default), rtstruct, reconstruct, pyreconstruct, json, csv");
  app.footer("sdlc import FILE --all -o DIR/ [options] compiles every structure to a mesh instead, as\n"
             "sdlc FILE --all does (see sdlc --help): DIR/NAME.ply and DIR/measurements.csv.");
  try {
    std::reverse(args.begin(), args.end());
    app.parse(args);
  } catch (const CLI::Error& e) {
    if (e.get_exit_code() == 0) {
      out << app.help();
      return 0;
    }
    err << "sdlc: error: " << e.what() << "\n";
    return 2;
  }
  auto format = import_format_from_name(format_name);
  if (!format) {
    err << "sdlc: error: unknown format '" << format_name
        << "'; use auto, rtstruct, reconstruct, pyreconstruct, json or csv\n";
    return 2;
  }
  if (!roi.empty() && !object.empty() && roi != object) {
    err << "sdlc: error: --roi and --object name the same thing; give one\n";
    return 2;
  }
  if (input == "-") {
    err << "sdlc: error: import reads files (DICOM, series folders); standard input is not supported\n";
    return 2;
  }
  ImportOptions options;
  options.select = roi.empty() ? object : roi;

  DiagnosticEngine diags;
  auto result = import_contours(input, *format, options, diags);
  if (!result) {
    flush(diags, err);
    return 1;
  }
  if (list_only) {
    list(out, input, *result);
    flush(diags, err);
    return diags.has_errors() ? 1 : 0;
  }

  // Where each structure goes.
  bool single = !options.select.empty();
  if (output.empty()) output = single ? "-" : "{}.sdl";
  std::error_code ec;
  bool to_dir = output.back() == '/' || fs::is_directory(output, ec);
  bool pattern = output.find("{}") != std::string::npos;
  if (!to_dir && !pattern && result->size() > 1) {
    diags.report(DiagKind::IoError, SourceRange{},
                 "-o {} names one file, but '{}' holds {} structures; give a folder ending in '/', a pattern "
                 "with {{}} such as 'out/{{}}.sdl', or --roi/--object",
                 output, input, result->size());
    flush(diags, err);
    return 1;
  }
  std::vector<Output> outs;
  std::set<std::string> taken;
  for (const auto& s : *result) {
    std::string stem = import_detail::sdl_name(s.name);
    std::string path;
    for (std::size_t k = 1;; ++k) {
      std::string leaf = k == 1 ? stem : fmt::format("{}_{}", stem, k);
      if (to_dir)
        path = (fs::path(output) / (leaf + ".sdl")).string();
      else if (pattern) {
        path = output;
        for (std::size_t at; (at = path.find("{}")) != std::string::npos;) path.replace(at, 2, leaf);
      } else
        path = output;
      if (path == "-" || taken.insert(path).second) break;
    }
    outs.push_back(Output{path, render_imported(s, print), {}});
  }
  if (to_dir && !fs::is_directory(output, ec)) {
    fs::create_directories(output, ec);
    if (ec) {
      diags.report(DiagKind::IoError, SourceRange{}, "cannot create folder '{}': {}", output, ec.message());
      flush(diags, err);
      return 1;
    }
  }
  std::string error;
  if (!write_all(outs, out, error)) diags.report(DiagKind::IoError, SourceRange{}, "{}", error);
  flush(diags, err);
  return diags.has_errors() ? 1 : 0;
}

std::string render_imported(const ImportedStructure& s, const std::function<std::string(const ast::File&)>& print) {
  std::string text;
  for (const auto& line : s.header) text += "% " + line + "\n";
  text += fmt::format("% {} sections, {} contours, {} points\n", s.sections, s.contours, s.points);
  text += print(s.file);
  return text;
}

}  // namespace sdl

namespace sdl {

bool is_import_path(const std::string& path) {
  auto ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".dcm" || ext == ".ser" || ext == ".jser" || ext == ".json" || ext == ".csv";
}

}  // namespace sdl
