// Shared helpers for the grammar tests: parse a string, render diagnostics.
#pragma once
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "grammar/ast.hpp"
#include "grammar/parser.hpp"
#include "grammar/printer.hpp"
#include "runtime/diagnostics.hpp"
#include "runtime/source.hpp"

namespace sdl::test {

struct Parsed {
  std::unique_ptr<SourceFile> source;
  DiagnosticEngine diags;
  ast::File file;

  bool ok() const { return !diags.has_errors(); }
  // Rendered as the user sees them.
  std::string text(bool show_source = true) const {
    std::ostringstream out;
    print_text(out, diags.diagnostics(), TextPrinterOptions{false, show_source});
    return out.str();
  }
  std::vector<std::string> codes() const {
    std::vector<std::string> out;
    for (const auto& d : diags.diagnostics()) out.emplace_back(diag_info(d.kind).code);
    return out;
  }
  std::vector<std::string> messages() const {
    std::vector<std::string> out;
    for (const auto& d : diags.diagnostics()) out.push_back(d.message);
    return out;
  }
};

inline std::unique_ptr<Parsed> parse(std::string text, std::string name = "t.sdl",
                                     DiagnosticOptions options = {}) {
  auto p = std::make_unique<Parsed>(Parsed{std::make_unique<SourceFile>(std::move(name), std::move(text)),
                                           DiagnosticEngine(std::move(options)), {}});
  p->file = parse_sdl(*p->source, p->diags);
  return p;
}

}  // namespace sdl::test
