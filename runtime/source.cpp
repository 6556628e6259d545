#include "runtime/source.hpp"

#include <algorithm>
#include <cstring>

namespace sdl {

SourceFile::SourceFile(std::string name, std::string text) : name_(std::move(name)), text_(std::move(text)) {}

const std::vector<std::uint32_t>& SourceFile::line_starts() const {
  std::lock_guard<std::mutex> lock(lines_.mutex);
  if (!lines_.built) {
    auto& starts = lines_.starts;
    starts.push_back(0);
    // Offsets are 32-bit: the driver refuses larger files before they get here.
    const std::size_t n = std::min<std::size_t>(text_.size(), 0xFFFFFFFFu);
    const char* const begin = text_.data();
    for (const char* p = begin;
         (p = static_cast<const char*>(std::memchr(p, '\n', n - static_cast<std::size_t>(p - begin)))); ++p)
      starts.push_back(static_cast<std::uint32_t>(p - begin + 1));
    lines_.built = true;
  }
  return lines_.starts;
}

LineCol SourceFile::line_col(std::uint32_t offset) const {
  offset = std::min<std::uint32_t>(offset, static_cast<std::uint32_t>(text_.size()));
  const auto& starts = line_starts();
  auto it = std::upper_bound(starts.begin(), starts.end(), offset);
  auto line = static_cast<std::uint32_t>(it - starts.begin());
  std::uint32_t start = starts[line - 1];
  std::uint32_t column = 1;
  for (std::uint32_t i = start; i < offset; ++i)
    if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) ++column;
  return {line, column};
}

std::string_view SourceFile::line_text(std::uint32_t line) const {
  const auto& starts = line_starts();
  if (line == 0 || line > starts.size()) return {};
  std::uint32_t start = starts[line - 1];
  std::uint32_t end = line < starts.size() ? starts[line] - 1 : static_cast<std::uint32_t>(text_.size());
  std::string_view s(text_.data() + start, end - start);
  if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
  return s;
}

}  // namespace sdl
