#include "runtime/source.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cstring>
#include <fstream>

namespace sdl {

SourceFile::SourceFile(std::string name, std::string text) : name_(std::move(name)), text_(std::move(text)) {}

SourceFile::SourceFile(std::string name, std::shared_ptr<const MappedText> text)
    : name_(std::move(name)), mapped_(std::move(text)) {}

std::optional<SourceFile::FileStamp> SourceFile::stamp(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return std::nullopt;
  FileStamp id;
  id.path = path;
  id.device = static_cast<std::uint64_t>(st.st_dev);
  id.inode = static_cast<std::uint64_t>(st.st_ino);
  id.size = static_cast<std::uint64_t>(st.st_size);
  id.mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  return id;
}

void SourceFile::release_text() const {
  std::lock_guard<std::mutex> lock(lines_.mutex);
  // Only a text that is all of the file as stat() saw it can be read back.
  if (!file_ || released_ || content().size() != file_->size) return;
  std::string().swap(text_);
  mapped_.reset();
  lines_.built = false;
  std::vector<std::uint32_t>().swap(lines_.starts);
  released_ = true;
}

bool SourceFile::restore_text() const {
  if (!released_ || lost_) return !lost_;
  std::string text;
  if (stamp(file_->path) == file_) {
    std::ifstream f(file_->path, std::ios::binary);
    text.resize(file_->size);
    f.read(text.data(), static_cast<std::streamsize>(text.size()));
    if (!f || static_cast<std::uint64_t>(f.gcount()) != file_->size) text.clear();
  }
  if (text.size() != file_->size) {
    lost_ = true;
    return false;
  }
  text_ = std::move(text);
  released_ = false;
  return true;
}

std::string_view SourceFile::text() const {
  std::lock_guard<std::mutex> lock(lines_.mutex);
  restore_text();
  return content();
}

const std::vector<std::uint32_t>& SourceFile::line_starts() const {
  std::lock_guard<std::mutex> lock(lines_.mutex);
  restore_text();
  if (!lines_.built) {
    auto& starts = lines_.starts;
    starts.push_back(0);
    // Offsets are 32-bit: the driver refuses larger files before they get here.
    const std::string_view text = content();
    const std::size_t n = std::min<std::size_t>(text.size(), 0xFFFFFFFFu);
    const char* const begin = text.data();
    for (const char* p = begin;
         (p = static_cast<const char*>(std::memchr(p, '\n', n - static_cast<std::size_t>(p - begin)))); ++p)
      starts.push_back(static_cast<std::uint32_t>(p - begin + 1));
    lines_.built = true;
  }
  return lines_.starts;
}

LineCol SourceFile::line_col(std::uint32_t offset) const {
  const auto& starts = line_starts();  // first: it reads a released text back
  if (lost_) return {0, 0};
  const std::string_view text = content();
  offset = std::min<std::uint32_t>(offset, static_cast<std::uint32_t>(text.size()));
  auto it = std::upper_bound(starts.begin(), starts.end(), offset);
  auto line = static_cast<std::uint32_t>(it - starts.begin());
  std::uint32_t start = starts[line - 1];
  std::uint32_t column = 1;
  for (std::uint32_t i = start; i < offset; ++i)
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) ++column;
  return {line, column};
}

std::string_view SourceFile::line_text(std::uint32_t line) const {
  const auto& starts = line_starts();
  if (lost_ || line == 0 || line > starts.size()) return {};
  std::uint32_t start = starts[line - 1];
  const std::string_view text = content();
  std::uint32_t end = line < starts.size() ? starts[line] - 1 : static_cast<std::uint32_t>(text.size());
  std::string_view s(text.data() + start, end - start);
  if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
  return s;
}

}  // namespace sdl
