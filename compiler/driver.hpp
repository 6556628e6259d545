// The sdlc driver as a library function: tests run it in-process with their
// own streams; main.cpp only forwards argv.
#pragma once
#include <iosfwd>
#include <string>
#include <vector>

namespace sdl {

int run_driver(const std::vector<std::string>& args, std::istream& in, std::ostream& out,
               std::ostream& err);

}  // namespace sdl
