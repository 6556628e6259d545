// The one SDL printer: canonical form as in the language reference. Used by
// `sdlc fmt`, `--emit=sdl` and the annotated-SDL back end.
#pragma once
#include <string>

#include "grammar/ast.hpp"

namespace sdl {

struct PrintOptions {
  bool keep_comments = true;
};

// Canonical text: two-space indentation per level, one point per line,
// counts always written, numbers in the shortest form that reads back to the
// same double, comments kept before the item they preceded or at the end of
// the line they ended.
std::string print_sdl(const ast::File& file, const PrintOptions& options = {});

}  // namespace sdl
