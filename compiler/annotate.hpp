// Annotated SDL: the input tree with the decisions of the passes written
// back into it, so the output says what the compiler chose and compiles to
// the same mesh on its own.
#pragma once
#include "passes/pass.hpp"

namespace sdl {

// Raises the bridges the compiler chose (unit.stack, after lower-branches)
// into unit.ast: a `{ ADJNEXT { C1 } }` gets its points, the second bridge
// of a canyon joins it in the same item, and a bridge added by
// --auto-bridges becomes a new item at the end of its contour. Each changed
// item is preceded by an own-line `%` comment saying why. Writes nothing
// when no bridge is automatic.
void annotate_bridges(Unit& unit);

}  // namespace sdl
