// libFuzzer target for the SDL front end. Any input: parse must not crash,
// hang or throw. An input without errors must obey both printing laws:
// print(parse(print(f))) == print(f) and equivalent(parse(print(f)), f).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "grammar/ast.hpp"
#include "grammar/parser.hpp"
#include "grammar/printer.hpp"
#include "runtime/diagnostics.hpp"
#include "runtime/source.hpp"

namespace {
[[noreturn]] void violation(const char* law, const std::string& printed) {
  std::fprintf(stderr, "fuzz_parser: %s violated; printed text:\n%s\n", law, printed.c_str());
  std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  sdl::SourceFile source("fuzz.sdl", std::string(reinterpret_cast<const char*>(data), size));
  sdl::DiagnosticEngine diags(sdl::DiagnosticOptions{.error_limit = 0});
  sdl::ast::File file = sdl::parse_sdl(source, diags);
  // Diagnostics must render, wherever their spans point.
  for (const auto& d : diags.diagnostics())
    if (d.range.file && d.range.span.end > source.text().size()) violation("span inside the file", "");
  if (diags.has_errors()) return 0;

  std::string printed = sdl::print_sdl(file);
  sdl::SourceFile again("printed.sdl", printed);
  sdl::DiagnosticEngine diags2;
  sdl::ast::File reparsed = sdl::parse_sdl(again, diags2);
  if (diags2.has_errors()) violation("printed text parses", printed);
  if (!sdl::ast::equivalent(reparsed, file)) violation("equivalent(parse(print(f)), f)", printed);
  if (sdl::print_sdl(reparsed) != printed) violation("print(parse(print(f))) == print(f)", printed);
  return 0;
}
