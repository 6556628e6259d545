// Importers: contours drawn in other tools (DICOM RTSTRUCT, Reconstruct,
// PyReconstruct, plain JSON, CSV) become SDL syntax trees, one per structure,
// so that the rest of sdlc never sees a foreign format. docs/import.md says
// what each format contributes and how names, sections and units are chosen.
#pragma once
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "grammar/ast.hpp"
#include "runtime/diagnostics.hpp"

namespace sdl {

struct ImportOptions {
  std::string select;  // --roi / --object name; empty = all
};

struct ImportedStructure {
  std::string name;                 // ROI / object name as the file spells it
  std::string units;                // "mm", "um", ... ("" when the file does not say)
  std::vector<std::string> header;  // lines for the `%` header comment: source, structure, units, conversions
  ast::File file;                   // sections of contours; spans are zero
  std::size_t sections = 0, contours = 0, points = 0;
  // The series' section thickness when all its sections share one (Reconstruct,
  // PyReconstruct): what --lone=slab extrudes a one-section object by.
  std::optional<double> section_thickness;
};

enum class ImportFormat { Auto, RtStruct, Reconstruct, PyReconstruct, Json, Csv };

// "auto", "rtstruct" (or "dicom"), "reconstruct", "pyreconstruct" (or "jser"), "json", "csv".
std::optional<ImportFormat> import_format_from_name(std::string_view);
std::string_view import_format_name(ImportFormat);

// Detects the format (by content, then extension) unless given, reads the
// file(s) and converts them. Problems go to diags with a message that names
// the element or line; on any error the result is nullopt (never partial).
// Structures with no usable contour are reported (warning) and left out.
std::optional<std::vector<ImportedStructure>> import_contours(const std::string& path, ImportFormat format,
                                                              const ImportOptions& options,
                                                              DiagnosticEngine& diags);

// The SDL text of one imported structure: its `%` header, then print(file).
std::string render_imported(const ImportedStructure& s, const std::function<std::string(const ast::File&)>& print);

// True when the path names a file sdlc imports rather than parses as SDL
// (by extension: .dcm .ser .jser .json .csv).
bool is_import_path(const std::string& path);

// `sdlc import FILE [-o OUT] [--roi NAME | --object NAME] [--list] [--format=F]`.
// `print` turns a syntax tree into SDL text (the driver passes print_sdl).
// Returns the exit status: 0 ok, 1 errors reported, 2 bad command line.
int run_import_command(std::vector<std::string> args, std::istream& in, std::ostream& out, std::ostream& err,
                       const std::function<std::string(const ast::File&)>& print);

}  // namespace sdl
