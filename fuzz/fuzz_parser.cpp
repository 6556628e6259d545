// libFuzzer target for the SDL front end and the compiler behind it. Any
// input: parse must not crash, hang or throw. An input without errors must
// obey both printing laws, print(parse(print(f))) == print(f) and
// equivalent(parse(print(f)), f); then the checker and (for small inputs)
// every pass up to the mesh checker must run without crashing (one in 3
// inferring correspondence, one in 16 fitted as well). An exception out of any of it is what the driver
// reports as an internal error (exit 70): a failure, reported here as one.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <exception>
#include <sstream>

#include "compiler/pipeline.hpp"
#include "grammar/ast.hpp"
#include "grammar/parser.hpp"
#include "grammar/printer.hpp"
#include "runtime/diagnostics.hpp"
#include "runtime/source.hpp"

namespace {
[[noreturn]] void violation(const std::string& law, const std::string& printed) {
  std::fprintf(stderr, "fuzz_parser: %s violated; printed text:\n%s\n", law.c_str(), printed.c_str());
  std::abort();
}

int test_one_input(const std::uint8_t* data, std::size_t size) {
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

  sdl::Unit unit;
  unit.source = &source;
  unit.ast = std::move(file);
  sdl::CompileOptions options;
  options.threads = 1;
  options.verify_each = true;
  // Half the inputs go through repair-contours as well (its own geometry).
  if (size % 2) options.repair = sdl::RepairMode::Auto;
  // A third have their correspondence inferred, names ignored: the methods,
  // the choice between them and the links by motion.
  if (size % 3 == 0) options.infer = sdl::InferMethod::Auto;
  // One in 16 is fitted too (subdivision, blending, the moving check): more
  // would slow the whole run down, fitting costing 20-50x a compile here.
  if (size % 16 == 0) {
    options.fit.mode = size % 32 ? sdl::FitMode::Interpolating : sdl::FitMode::Approximating;
    options.fit.levels = 1;
  }
  sdl::DiagnosticEngine diags3(sdl::DiagnosticOptions{.error_limit = 0});
  sdl::PipelineOptions pipeline;
  // Half drop the tree after lowering, as the driver does: lowering then
  // writes the IR over the tree's points (passes/input/lower_to_ir.cpp).
  pipeline.release_front_end = (size / 2) % 2 == 0;
  if (size > 4096) pipeline.stop_after = "check";  // keep each run fast
  std::ostringstream dump;
  sdl::run_pipeline(unit, options, pipeline, diags3, dump);
  for (const auto& d : diags3.diagnostics())
    if (d.message.rfind("internal error", 0) == 0) violation("the IR stays valid after every pass", printed);
  return 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    return test_one_input(data, size);
  } catch (const std::exception& e) {
    violation(std::string("no internal error (exception: ") + e.what() + ")",
              std::string(reinterpret_cast<const char*>(data), size));
  }
}
