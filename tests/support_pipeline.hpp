// The pass pipeline in-process on SDL text, for tests that look at the IR
// the passes leave (vertex origins, bands, links) rather than at the output.
#pragma once
#include <memory>
#include <sstream>
#include <string>

#include "compiler/pipeline.hpp"
#include "grammar/parser.hpp"
#include "runtime/diagnostics.hpp"

namespace sdl::test {

struct Compiled {
  std::unique_ptr<SourceFile> source;  // the unit points into it
  Unit unit;
  std::string diagnostics;  // as sdlc prints them
  bool ok = false;          // no errors
  std::shared_ptr<BlockPool> tree_pool;  // the parser's, still there when the pipeline dropped the tree
};

// Parses `text` and, when that succeeds, runs the pipeline on it.
inline Compiled compile_in_process(const std::string& text, const CompileOptions& options = {},
                                   const PipelineOptions& pipeline = {}) {
  Compiled c;
  c.source = std::make_unique<SourceFile>("gen.sdl", text);
  DiagnosticEngine diags;
  c.unit.source = c.source.get();
  c.unit.ast = parse_sdl(*c.source, diags);
  c.tree_pool = c.unit.ast.pool;
  std::ostringstream dump;
  if (!diags.has_errors()) run_pipeline(c.unit, options, pipeline, diags, dump);
  std::ostringstream ss;
  print_text(ss, diags.diagnostics());
  c.diagnostics = ss.str();
  c.ok = !diags.has_errors();
  return c;
}

}  // namespace sdl::test
