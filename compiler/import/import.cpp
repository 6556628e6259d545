// The importers' front door: picks a format (named, or sniffed from the
// content and the file name) and hands the file to its reader.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "compiler/import/detail.hpp"

namespace sdl {
namespace {

std::string lower(std::string_view s) {
  std::string r(s);
  std::transform(r.begin(), r.end(), r.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return r;
}

// The first bytes decide where they can; the extension settles the rest.
std::optional<ImportFormat> detect(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) return ImportFormat::Reconstruct;  // a series folder
  std::ifstream f(path, std::ios::binary);
  std::string head(4096, '\0');
  f.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(f.gcount()));
  std::string ext = lower(fs::path(path).extension().string());
  if (head.size() >= 132 && head.compare(128, 4, "DICM") == 0) return ImportFormat::RtStruct;
  std::size_t first = head.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  if (first != std::string::npos && head[first] == '<') {
    if (head.find("<Series") != std::string::npos || head.find("<Section") != std::string::npos)
      return ImportFormat::Reconstruct;
    return std::nullopt;
  }
  if (first != std::string::npos && head[first] == '{') {
    if (ext == ".jser") return ImportFormat::PyReconstruct;
    // A PyReconstruct series is one object whose keys are "<name>.ser" and "<name>.<n>".
    std::size_t q = head.find('"', first);
    std::size_t q2 = q == std::string::npos ? q : head.find('"', q + 1);
    if (q2 != std::string::npos) {
      std::string key = head.substr(q + 1, q2 - q - 1);
      std::size_t dot = key.rfind('.');
      if (dot != std::string::npos && dot + 1 < key.size() &&
          (key.substr(dot) == ".ser" ||
           std::all_of(key.begin() + static_cast<long>(dot) + 1, key.end(), [](unsigned char c) { return std::isdigit(c); })))
        return ImportFormat::PyReconstruct;
    }
    return ImportFormat::Json;
  }
  if (ext == ".dcm") return ImportFormat::RtStruct;
  if (ext == ".ser") return ImportFormat::Reconstruct;
  if (ext == ".jser") return ImportFormat::PyReconstruct;
  if (ext == ".json") return ImportFormat::Json;
  if (ext == ".csv" || ext == ".txt") return ImportFormat::Csv;
  // CSV has no signature beyond its header line.
  std::string line = head.substr(0, head.find('\n'));
  if (lower(line).find("contour_id") != std::string::npos) return ImportFormat::Csv;
  return std::nullopt;
}

}  // namespace

std::optional<ImportFormat> import_format_from_name(std::string_view name) {
  std::string n = lower(name);
  if (n == "auto") return ImportFormat::Auto;
  if (n == "rtstruct" || n == "dicom" || n == "dcm") return ImportFormat::RtStruct;
  if (n == "reconstruct" || n == "ser") return ImportFormat::Reconstruct;
  if (n == "pyreconstruct" || n == "jser") return ImportFormat::PyReconstruct;
  if (n == "json") return ImportFormat::Json;
  if (n == "csv") return ImportFormat::Csv;
  return std::nullopt;
}

std::string_view import_format_name(ImportFormat f) {
  switch (f) {
    case ImportFormat::Auto: return "auto";
    case ImportFormat::RtStruct: return "rtstruct";
    case ImportFormat::Reconstruct: return "reconstruct";
    case ImportFormat::PyReconstruct: return "pyreconstruct";
    case ImportFormat::Json: return "json";
    case ImportFormat::Csv: return "csv";
  }
  return "auto";
}

std::optional<std::vector<ImportedStructure>> import_contours(const std::string& path, ImportFormat format,
                                                              const ImportOptions& options,
                                                              DiagnosticEngine& diags) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    diags.report(DiagKind::IoError, SourceRange{}, "cannot open '{}': No such file or directory", path);
    return std::nullopt;
  }
  if (format == ImportFormat::Auto) {
    auto found = detect(path);
    if (!found) {
      diags.report(DiagKind::UnknownFormat, SourceRange{},
                   "cannot tell the format of '{}'; name it with --format=rtstruct|reconstruct|pyreconstruct|json|csv",
                   path);
      return std::nullopt;
    }
    format = *found;
  }
  try {
    switch (format) {
      case ImportFormat::RtStruct: return import_detail::import_rtstruct(path, options, diags);
      case ImportFormat::Reconstruct: return import_detail::import_reconstruct(path, options, diags);
      case ImportFormat::PyReconstruct: return import_detail::import_pyreconstruct(path, options, diags);
      case ImportFormat::Json: return import_detail::import_json(path, options, diags);
      case ImportFormat::Csv: return import_detail::import_csv(path, options, diags);
      case ImportFormat::Auto: break;
    }
  } catch (const std::bad_alloc&) {
    diags.report(DiagKind::ImportError, SourceRange{}, "{}: out of memory while importing", path);
  } catch (const std::exception& e) {
    // A reader bug must not take the compiler down; say what happened instead.
    diags.report(DiagKind::ImportError, SourceRange{}, "{}: cannot import: {}", path, e.what());
  }
  return std::nullopt;
}

}  // namespace sdl
