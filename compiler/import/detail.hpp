// What the importers share: one reporter that says which file is wrong, one
// builder that turns "contour of structure S on section K" into named,
// ordered SDL sections, and the geometry fixes (keyhole split, Reconstruct's
// polynomial transform) that are worth testing on their own.
#pragma once
#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "compiler/import/import.hpp"

namespace sdl::import_detail {

// Reports into the engine with the file name in front of every message
// (importers hold no SourceFile, so the location is in the text).
class Reporter {
 public:
  Reporter(DiagnosticEngine& diags, std::string file)
      : diags_(diags), file_(std::move(file)), errors_at_start_(diags.error_count()) {}

  template <typename... Args>
  void error(fmt::format_string<Args...> f, Args&&... args) {
    diags_.report(DiagKind::ImportError, SourceRange{}, "{}: {}", file_, fmt::format(f, std::forward<Args>(args)...));
  }
  template <typename... Args>
  void skipped(fmt::format_string<Args...> f, Args&&... args) {
    diags_.report(DiagKind::ImportSkipped, SourceRange{}, "{}: {}", file_,
                  fmt::format(f, std::forward<Args>(args)...));
  }
  template <typename... Args>
  void report(DiagKind kind, fmt::format_string<Args...> f, Args&&... args) {
    diags_.report(kind, SourceRange{}, "{}: {}", file_, fmt::format(f, std::forward<Args>(args)...));
  }
  // True once anything this importer reported (or a promoted warning) is an error.
  bool failed() const { return diags_.error_count() > errors_at_start_; }
  bool stop() const { return diags_.limit_reached(); }
  const std::string& file() const { return file_; }

 private:
  DiagnosticEngine& diags_;
  std::string file_;
  std::size_t errors_at_start_;
};

// An SDL name for any label: characters outside [A-Za-z0-9_.:-] become '_',
// a leading digit, '.', ':' or '-' gets a '_' in front, a keyword gets '_' after.
std::string sdl_name(std::string_view label);

// Section names: "z-12.5" (position in file units, at most 6 decimals) and
// "s0019" (section number, at least 4 digits).
std::string section_name_z(double z);
std::string section_name_index(long long n);

// Drops consecutive repeats, a last point equal to the first, and zero-width
// spikes (a trace that goes out to a point and straight back); returns how
// many points were dropped.
std::size_t clean_polygon(std::vector<ast::Point>& points);
double signed_area_xy(const std::vector<ast::Point>& points);
// Why a cleaned polygon cannot be an SDL contour ("2 distinct points",
// "no area"), or empty when it can.
std::string degenerate(const std::vector<ast::Point>& points);

// A keyhole contour (a hole joined to its outer contour by a zero-width
// channel: the polygon runs along one segment twice, in opposite directions)
// split into its simple loops. Points closer than tol count as equal. Loops
// with fewer than 3 points (the channel itself) are dropped. A polygon without
// a channel comes back as the only element.
std::vector<std::vector<ast::Point>> split_keyholes(const std::vector<ast::Point>& points, double tol);

// Reconstruct's 2D polynomial transform. `dim` says how many coefficients are
// live (0 identity, 1 translation, 2 translation and axis scale, 3 affine,
// 4..6 adding xy, x², y²):
//   u = a0 + a1 x + a2 y + a3 xy + a4 x² + a5 y²   (v likewise with b)
// except that dim 2 scales y by b1 (not b2), as Reconstruct itself does.
// The stored map goes from section coordinates to the trace's own ones, so a
// trace is placed on its section by the inverse.
struct PolyTransform {
  int dim = 0;
  std::array<double, 6> a{0, 1, 0, 0, 0, 0};
  std::array<double, 6> b{0, 0, 1, 0, 0, 0};

  std::array<double, 2> forward(double x, double y) const;
  // Exact for dim <= 3, Newton's method above; nullopt when it does not converge.
  std::optional<std::array<double, 2>> inverse(double u, double v) const;
};

// Collects contours by structure and section; build() names and orders them:
// sections by key (their position along the stack), contours of one section
// by decreasing area, named after the structure with _2, _3, ... for the
// second, third, ... so that same-named contours of neighbouring sections are
// the natural correspondence.
class StackBuilder {
 public:
  explicit StackBuilder(std::string select) : select_(std::move(select)) {}

  // Records that the file holds this structure (also when it turns out empty).
  void declare(const std::string& structure);
  // Whether --roi/--object lets this structure through.
  bool wanted(const std::string& structure) const;
  // A contour named by the file keeps its name; the others are named by area.
  void add(const std::string& structure, double key, const std::string& section_name,
           std::vector<ast::Point> points, std::string contour_name = {});

  // kind is what the file calls a structure ("ROI", "object"); `units` goes to every result.
  // Reports an unmatched selection (error) and structures without contours (warning).
  std::vector<ImportedStructure> build(Reporter& rep, std::string_view kind, const std::string& units);

 private:
  struct Section {
    std::string name;
    std::vector<std::pair<std::string, std::vector<ast::Point>>> contours;  // given name (or empty), points
  };
  struct Structure {
    std::string name;
    std::map<double, Section> sections;
  };
  Structure& structure(const std::string& name);

  std::string select_;
  std::vector<Structure> structures_;  // in file order
};

// The per-format readers; import_contours() picks one.
using Result = std::optional<std::vector<ImportedStructure>>;
Result import_rtstruct(const std::string& path, const ImportOptions& options, DiagnosticEngine& diags);
Result import_reconstruct(const std::string& path, const ImportOptions& options, DiagnosticEngine& diags);
Result import_pyreconstruct(const std::string& path, const ImportOptions& options, DiagnosticEngine& diags);
Result import_json(const std::string& path, const ImportOptions& options, DiagnosticEngine& diags);
Result import_csv(const std::string& path, const ImportOptions& options, DiagnosticEngine& diags);

// Reads a whole file; reports io-error and returns nullopt when it cannot.
std::optional<std::string> read_file(const std::string& path, DiagnosticEngine& diags);
// "12.5" for 12.5, shortest round-trip form.
std::string number(double v);

}  // namespace sdl::import_detail
