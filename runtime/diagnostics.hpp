// Diagnostics are data: a kind from diagnostics.def, a severity, where, what,
// and attached notes. Passes report into one DiagnosticEngine; one printer
// renders them as GNU-style text or as JSON. Nothing here writes to a stream
// until the driver asks it to.
#pragma once
#include <cstddef>
#include <cstdint>
#include <fmt/format.h>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/source.hpp"

namespace sdl {

enum class Severity : std::uint8_t { Ignored, Note, Remark, Warning, Error };
std::string_view severity_name(Severity);

enum class DiagKind : std::uint16_t {
#define DIAG(id, code, severity, summary) id,
#include "runtime/diagnostics.def"
#undef DIAG
};

struct DiagKindInfo {
  DiagKind kind;
  std::string_view id;  // the enumerator's name, e.g. "CountMismatch"
  std::string_view code;
  Severity default_severity;
  std::string_view summary;
};

// The whole table, in diagnostics.def order.
const std::vector<DiagKindInfo>& all_diag_kinds();
const DiagKindInfo& diag_info(DiagKind);
std::optional<DiagKind> diag_kind_from_code(std::string_view code);

struct DiagNote {
  SourceRange range;
  std::string message;
};

struct Diagnostic {
  DiagKind kind{};
  Severity severity = Severity::Error;
  bool promoted = false;  // a warning made an error by -Werror
  SourceRange range;
  std::string message;
  std::vector<DiagNote> notes;
};

struct DiagnosticOptions {
  bool warnings_as_errors = false;   // -Werror
  std::size_t error_limit = 100;     // 0 = no limit
  // Per-kind overrides from -W<code> / -Wno-<code>, applied in order.
  std::vector<std::pair<DiagKind, bool>> overrides;
};

class DiagnosticEngine {
 public:
  explicit DiagnosticEngine(DiagnosticOptions options = {}) : options_(std::move(options)) {}

  // Adds notes to a diagnostic that has been recorded; no-op for a suppressed one.
  class Builder {
   public:
    Builder(DiagnosticEngine* engine, std::size_t index) : engine_(engine), index_(index) {}
    Builder& note(SourceRange range, std::string message);
    template <typename... Args>
    Builder& note(SourceRange range, fmt::format_string<Args...> f, Args&&... args) {
      return note(range, fmt::format(f, std::forward<Args>(args)...));
    }

   private:
    DiagnosticEngine* engine_;
    std::size_t index_;
  };

  Builder report(DiagKind kind, SourceRange range, std::string message);
  template <typename... Args>
  Builder report(DiagKind kind, SourceRange range, fmt::format_string<Args...> f, Args&&... args) {
    return report(kind, range, fmt::format(f, std::forward<Args>(args)...));
  }

  // Reports every diagnostic `other` recorded, in its order, as if reported
  // here: lets a pass check parts on worker threads into engines of their
  // own (DiagnosticOptions with no error limit) and keep the serial order.
  void replay(const DiagnosticEngine& other);

  const std::vector<Diagnostic>& diagnostics() const { return diags_; }
  std::size_t error_count() const { return errors_; }
  std::size_t warning_count() const { return warnings_; }
  bool has_errors() const { return errors_ > 0; }
  // True once the error limit stopped recording; passes may stop early.
  bool limit_reached() const { return limit_reached_; }
  // Whether a kind would be recorded at all (lets passes skip costly checks).
  bool enabled(DiagKind kind) const { return effective_severity(kind) != Severity::Ignored; }
  const DiagnosticOptions& options() const { return options_; }
  void clear();

 private:
  Severity effective_severity(DiagKind kind) const;

  DiagnosticOptions options_;
  std::vector<Diagnostic> diags_;
  std::size_t errors_ = 0;
  std::size_t warnings_ = 0;
  bool limit_reached_ = false;
};

// Rendering. Text is `file:line:col: severity: message [code]`, the source
// line, a caret under the range, then the notes the same way.
struct TextPrinterOptions {
  bool color = false;
  bool show_source = true;
};
void print_text(std::ostream& out, const Diagnostic& d, const TextPrinterOptions& = {});
void print_text(std::ostream& out, const std::vector<Diagnostic>& ds, const TextPrinterOptions& = {});
// A JSON array of objects (one per diagnostic) for editors and CI.
void print_json(std::ostream& out, const std::vector<Diagnostic>& ds);
// "3 errors and 1 warning generated." style summary; empty when there is nothing.
std::string summary_line(const DiagnosticEngine& engine);

}  // namespace sdl
