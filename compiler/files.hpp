// Reading inputs and writing outputs the way a compiler must: `-` is the
// standard stream, and every output file is written atomically (a temporary
// file in the same folder, then rename) so no error leaves half a file.
#pragma once
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>

#include "runtime/mesh/byte_sink.hpp"

namespace sdl {

// Reads a whole file, or `in` when path is "-". On failure returns nullopt
// and sets `error` (e.g. "cannot open 'x.sdl': No such file or directory").
std::optional<std::string> read_input(const std::string& path, std::istream& in, std::string& error);

// Writes bytes to path atomically, or to `out` when path is "-".
bool write_output(const std::string& path, std::string_view bytes, std::ostream& out, std::string& error);
// The same for what `produce` sends its sink, which goes out as it comes:
// the whole output never needs to be in memory.
bool write_output(const std::string& path, const std::function<void(ByteSink&)>& produce, std::ostream& out,
                  std::string& error);

}  // namespace sdl
