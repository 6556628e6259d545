// Public entry point of the SDL front end: text in, syntax tree out, every
// syntax error reported to the engine. After an error the parser resumes at
// the next `{ SECTION`, so one run reports every error in a file.
#pragma once
#include "grammar/ast.hpp"
#include "runtime/diagnostics.hpp"
#include "runtime/source.hpp"

namespace sdl {

// Parses the whole file. Sections that failed to parse are left out of the
// result; the engine holds the errors. Never throws on bad input. With
// threads != 1 (0: all cores) a big file is parsed in pieces on worker
// threads; the tree and the diagnostics are the same as with one.
ast::File parse_sdl(const SourceFile& source, DiagnosticEngine& diags, unsigned threads = 1);

}  // namespace sdl
