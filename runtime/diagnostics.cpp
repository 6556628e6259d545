#include "runtime/diagnostics.hpp"

#include <algorithm>
#include <ostream>

namespace sdl {

std::string_view severity_name(Severity s) {
  switch (s) {
    case Severity::Ignored: return "ignored";
    case Severity::Note: return "note";
    case Severity::Remark: return "remark";
    case Severity::Warning: return "warning";
    case Severity::Error: return "error";
  }
  return "error";
}

const std::vector<DiagKindInfo>& all_diag_kinds() {
  static const std::vector<DiagKindInfo> table = {
#define DIAG(id, code, severity, summary) {DiagKind::id, #id, code, Severity::severity, summary},
#include "runtime/diagnostics.def"
#undef DIAG
  };
  return table;
}

const DiagKindInfo& diag_info(DiagKind kind) {
  return all_diag_kinds()[static_cast<std::size_t>(kind)];
}

std::optional<DiagKind> diag_kind_from_code(std::string_view code) {
  for (const auto& k : all_diag_kinds())
    if (k.code == code) return k.kind;
  return std::nullopt;
}

Severity DiagnosticEngine::effective_severity(DiagKind kind) const {
  const auto& info = diag_info(kind);
  Severity s = info.default_severity;
  if (s == Severity::Error) return s;  // errors cannot be turned off
  for (const auto& [k, on] : options_.overrides)
    if (k == kind) s = on ? info.default_severity : Severity::Ignored;
  if (s == Severity::Warning && options_.warnings_as_errors) s = Severity::Error;
  return s;
}

DiagnosticEngine::Builder DiagnosticEngine::report(DiagKind kind, SourceRange range,
                                                   std::string message) {
  constexpr std::size_t none = static_cast<std::size_t>(-1);
  Severity s = effective_severity(kind);
  if (s == Severity::Ignored || limit_reached_) return Builder(this, none);
  if (s == Severity::Error && options_.error_limit != 0 && errors_ >= options_.error_limit) {
    limit_reached_ = true;
    Diagnostic d;
    d.kind = DiagKind::TooManyErrors;
    d.severity = Severity::Error;
    d.range = SourceRange{range.file, {}};
    d.message = fmt::format("too many errors emitted ({}), stopping now; use --error-limit=0 to see all",
                            options_.error_limit);
    d.range.file = nullptr;
    diags_.push_back(std::move(d));
    return Builder(this, none);
  }
  Diagnostic d;
  d.kind = kind;
  d.severity = s;
  d.promoted = s == Severity::Error && diag_info(kind).default_severity == Severity::Warning;
  d.range = range;
  d.message = std::move(message);
  diags_.push_back(std::move(d));
  if (s == Severity::Error) ++errors_;
  if (s == Severity::Warning) ++warnings_;
  return Builder(this, diags_.size() - 1);
}

DiagnosticEngine::Builder& DiagnosticEngine::Builder::note(SourceRange range, std::string message) {
  if (index_ != static_cast<std::size_t>(-1))
    engine_->diags_[index_].notes.push_back({range, std::move(message)});
  return *this;
}

void DiagnosticEngine::replay(const DiagnosticEngine& other) {
  for (const Diagnostic& d : other.diags_) {
    Builder b = report(d.kind, d.range, d.message);
    for (const DiagNote& n : d.notes) b.note(n.range, n.message);
  }
}

void DiagnosticEngine::clear() {
  diags_.clear();
  errors_ = warnings_ = 0;
  limit_reached_ = false;
}

namespace {

const char* color_of(Severity s) {
  switch (s) {
    case Severity::Error: return "\x1b[1;31m";
    case Severity::Warning: return "\x1b[1;35m";
    case Severity::Note: return "\x1b[1;36m";
    default: return "\x1b[1;32m";
  }
}

void print_one(std::ostream& out, const SourceRange& range, Severity severity,
               std::string_view message, std::string_view code, const TextPrinterOptions& opt) {
  const char* bold = opt.color ? "\x1b[1m" : "";
  const char* reset = opt.color ? "\x1b[0m" : "";
  if (range.file) {
    // Line 0: a released text whose file changed since (SourceFile::release_text).
    LineCol lc = range.file->line_col(range.span.begin);
    out << bold << range.file->name();
    if (lc.line != 0) out << ':' << lc.line << ':' << lc.column;
    out << ": " << reset;
  } else {
    out << bold << "sdlc: " << reset;
  }
  out << (opt.color ? color_of(severity) : "") << severity_name(severity) << ": " << reset
      << bold << message << reset;
  if (!code.empty()) out << " [" << code << ']';
  out << '\n';
  if (!range.file || !opt.show_source) return;
  LineCol lc = range.file->line_col(range.span.begin);
  if (lc.line == 0) return;
  std::string_view line = range.file->line_text(lc.line);
  out << line << '\n';
  // Caret line: keep tabs so the caret lines up under the source.
  std::string caret;
  std::uint32_t col = 1;
  std::size_t i = 0;
  for (; i < line.size() && col < lc.column; ++i) {
    unsigned char c = static_cast<unsigned char>(line[i]);
    if ((c & 0xC0) == 0x80) continue;
    caret += c == '\t' ? '\t' : ' ';
    ++col;
  }
  caret += '^';
  // Underline the rest of the range that lies on this line.
  LineCol end = range.file->line_col(range.span.end > range.span.begin ? range.span.end : range.span.begin);
  std::uint32_t last = end.line == lc.line ? end.column : static_cast<std::uint32_t>(line.size()) + 1;
  for (std::uint32_t c = lc.column + 1; c < last; ++c) caret += '~';
  out << (opt.color ? "\x1b[1;32m" : "") << caret << reset << '\n';
}

void json_string(std::ostream& out, std::string_view s) {
  out << '"';
  for (char ch : s) {
    auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out << "\\\""; break;
      case '\\': out << "\\\\"; break;
      case '\n': out << "\\n"; break;
      case '\t': out << "\\t"; break;
      case '\r': out << "\\r"; break;
      default:
        if (c < 0x20) out << fmt::format("\\u{:04x}", c);
        else out << ch;
    }
  }
  out << '"';
}

void json_location(std::ostream& out, const SourceRange& r) {
  if (!r.file) {
    out << "null";
    return;
  }
  LineCol b = r.file->line_col(r.span.begin);
  LineCol e = r.file->line_col(std::max(r.span.begin, r.span.end));
  out << "{\"file\":";
  json_string(out, r.file->name());
  out << ",\"line\":" << b.line << ",\"column\":" << b.column << ",\"end_line\":" << e.line
      << ",\"end_column\":" << e.column << ",\"offset\":" << r.span.begin
      << ",\"length\":" << (r.span.end > r.span.begin ? r.span.end - r.span.begin : 0) << '}';
}

}  // namespace

void print_text(std::ostream& out, const Diagnostic& d, const TextPrinterOptions& opt) {
  print_one(out, d.range, d.severity, d.message, diag_info(d.kind).code, opt);
  for (const auto& n : d.notes) print_one(out, n.range, Severity::Note, n.message, {}, opt);
}

void print_text(std::ostream& out, const std::vector<Diagnostic>& ds, const TextPrinterOptions& opt) {
  for (const auto& d : ds) print_text(out, d, opt);
}

void print_json(std::ostream& out, const std::vector<Diagnostic>& ds) {
  out << "[";
  for (std::size_t i = 0; i < ds.size(); ++i) {
    const auto& d = ds[i];
    out << (i ? ",\n " : "\n ") << "{\"severity\":\"" << severity_name(d.severity) << "\",\"code\":";
    json_string(out, diag_info(d.kind).code);
    out << ",\"promoted\":" << (d.promoted ? "true" : "false") << ",\"message\":";
    json_string(out, d.message);
    out << ",\"location\":";
    json_location(out, d.range);
    out << ",\"notes\":[";
    for (std::size_t j = 0; j < d.notes.size(); ++j) {
      out << (j ? "," : "") << "{\"message\":";
      json_string(out, d.notes[j].message);
      out << ",\"location\":";
      json_location(out, d.notes[j].range);
      out << '}';
    }
    out << "]}";
  }
  out << (ds.empty() ? "]\n" : "\n]\n");
}

std::string summary_line(const DiagnosticEngine& e) {
  auto plural = [](std::size_t n, std::string_view w) {
    return fmt::format("{} {}{}", n, w, n == 1 ? "" : "s");
  };
  if (e.error_count() && e.warning_count())
    return plural(e.warning_count(), "warning") + " and " + plural(e.error_count(), "error") + " generated.";
  if (e.error_count()) return plural(e.error_count(), "error") + " generated.";
  if (e.warning_count()) return plural(e.warning_count(), "warning") + " generated.";
  return {};
}

}  // namespace sdl
