#include "compiler/driver.hpp"

#include <ostream>

namespace sdl {

int run_driver(const std::vector<std::string>& args, std::istream&, std::ostream& out, std::ostream& err) {
  (void)out;
  err << "sdlc: driver not built yet (" << args.size() << " arguments)\n";
  return 1;
}

}  // namespace sdl
