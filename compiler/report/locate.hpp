// Where in 3D a diagnostic points: the data point its location is written
// at, else the centre of the contour or section whose text holds it; from
// the IR when lowered, else from the syntax tree (a compile with errors).
#pragma once
#include <cstdint>

#include "passes/pass.hpp"

namespace sdl {

struct Located {
  bool found = false;
  Vec3 position{0, 0, 0};
  std::uint32_t tube = ir::kNoTube;  // the tube of the contour it is in, if any
};

// O(sections + contours of the section + points of the contour) a call.
Located locate(const Unit& unit, const Diagnostic& d);

}  // namespace sdl
