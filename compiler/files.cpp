#include "compiler/files.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <unistd.h>

namespace sdl {

std::optional<std::string> read_input(const std::string& path, std::istream& in, std::string& error) {
  if (path == "-") {
    std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    return text;
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    error = "cannot read '" + path + "': it is a directory";
    return std::nullopt;
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    error = "cannot open '" + path + "': " + std::strerror(errno);
    return std::nullopt;
  }
  // Sized from the file system when it can tell (one allocation, no copy),
  // then read to the end whatever it said: the file may be a pipe or grow.
  std::string text;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec) text.reserve(static_cast<std::size_t>(size) + 1);
  constexpr std::size_t kChunk = 1 << 20;
  while (f) {
    const std::size_t at = text.size();
    text.resize(at + std::max(kChunk, text.capacity() - at));
    f.read(text.data() + at, static_cast<std::streamsize>(text.size() - at));
    text.resize(at + static_cast<std::size_t>(f.gcount()));
  }
  if (f.bad()) {
    error = "cannot read '" + path + "': " + std::strerror(errno);
    return std::nullopt;
  }
  return text;
}

bool write_output(const std::string& path, std::string_view bytes, std::ostream& out, std::string& error) {
  if (path == "-") {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    return static_cast<bool>(out);
  }
  namespace fs = std::filesystem;
  fs::path target(path);
  fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  // Same folder as the target, so rename() never crosses a file system.
  std::string leaf = ".";
  leaf += target.filename().string();
  leaf += ".tmp.";
  leaf += std::to_string(::getpid());
  std::string tmp = (dir / leaf).string();
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) {
      error = "cannot write '" + path + "': " + std::strerror(errno);
      return false;
    }
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.flush();
    if (!f) {
      error = "cannot write '" + path + "': " + std::strerror(errno);
      f.close();
      std::remove(tmp.c_str());
      return false;
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    error = "cannot write '" + path + "': " + ec.message();
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

}  // namespace sdl
