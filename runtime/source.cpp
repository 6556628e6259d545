#include "runtime/source.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cstring>
#include <fstream>

namespace sdl {

SourceFile::SourceFile(std::string name, std::string text) : name_(std::move(name)), text_(std::move(text)) {}

SourceFile::SourceFile(std::string name, std::shared_ptr<const MappedText> text)
    : name_(std::move(name)), mapped_(std::move(text)) {}

namespace {

std::optional<SourceFile::FileStamp> stamp_of(const struct stat& st, const std::string& path) {
  if (!S_ISREG(st.st_mode)) return std::nullopt;
  SourceFile::FileStamp id;
  id.path = path;
  id.device = static_cast<std::uint64_t>(st.st_dev);
  id.inode = static_cast<std::uint64_t>(st.st_ino);
  id.size = static_cast<std::uint64_t>(st.st_size);
  id.mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  return id;
}

// The same for an open file.
std::optional<SourceFile::FileStamp> stamp_of(int fd, const std::string& path) {
  struct stat st {};
  return ::fstat(fd, &st) == 0 ? stamp_of(st, path) : std::nullopt;
}

}  // namespace

std::optional<SourceFile::FileStamp> SourceFile::stamp(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? stamp_of(st, path) : std::nullopt;
}

void SourceFile::release_text() const {
  std::lock_guard<std::mutex> lock(lines_.mutex);
  // Only a text that is all of the file as stat() saw it can be read back.
  if (!file_ || released_ || view().size() != file_->size) return;
  std::string().swap(text_);
  mapped_.reset();
  lines_.built = false;
  std::vector<std::uint32_t>().swap(lines_.starts);
  released_ = true;
}

bool SourceFile::restore_text() const {
  if (!released_ || lost_) return !lost_;
  // Mapped, when the open file is still the one read (checked on the
  // descriptor mapped, so a file replaced meanwhile is never shown).
  mapped_ = MappedText::map(file_->path, file_->size, [&](int fd) { return stamp_of(fd, file_->path) == file_; });
  if (mapped_) {
    released_ = false;
    return true;
  }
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
  return view();
}

namespace {
// Offsets are 32-bit: the driver refuses larger files before they get here.
std::string_view indexed(std::string_view text) {
  return text.substr(0, std::min<std::size_t>(text.size(), 0xFFFFFFFFu));
}
}  // namespace

const SourceFile::LineIndex& SourceFile::line_index() const {
  std::lock_guard<std::mutex> lock(lines_.mutex);
  restore_text();
  if (!lines_.built) {
    auto& starts = lines_.starts;
    starts.push_back(0);
    const std::string_view text = indexed(view());
    const char* const begin = text.data();
    std::uint32_t count = 1;
    for (const char* p = begin;
         (p = static_cast<const char*>(std::memchr(p, '\n', text.size() - static_cast<std::size_t>(p - begin)))); ++p)
      if (count++ % kLineStride == 0) starts.push_back(static_cast<std::uint32_t>(p - begin + 1));
    lines_.count = count;
    lines_.built = true;
  }
  return lines_;
}

std::uint32_t SourceFile::line_start(const LineIndex& index, std::uint32_t line) const {
  const std::string_view text = indexed(view());
  std::uint32_t start = index.starts[(line - 1) / kLineStride];
  for (std::uint32_t skip = (line - 1) % kLineStride; skip > 0; --skip)
    start = static_cast<std::uint32_t>(static_cast<const char*>(std::memchr(text.data() + start, '\n', text.size() - start)) -
                                       text.data()) + 1;
  return start;
}

LineCol SourceFile::line_col(std::uint32_t offset) const {
  const auto& index = line_index();  // first: it reads a released text back
  if (lost_) return {0, 0};
  const std::string_view text = view();
  offset = std::min<std::uint32_t>(offset, static_cast<std::uint32_t>(text.size()));
  // The last indexed line starting at or before offset, then the newlines before it.
  const auto block = static_cast<std::uint32_t>(std::upper_bound(index.starts.begin(), index.starts.end(), offset) -
                                                index.starts.begin()) - 1;
  std::uint32_t line = block * kLineStride + 1, start = index.starts[block];
  for (const char* p = text.data() + start;
       (p = static_cast<const char*>(std::memchr(p, '\n', offset - static_cast<std::size_t>(p - text.data())))); ++p)
    ++line, start = static_cast<std::uint32_t>(p - text.data()) + 1;
  std::uint32_t column = 1;
  for (std::uint32_t i = start; i < offset; ++i)
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) ++column;
  return {line, column};
}

std::string_view SourceFile::line_text(std::uint32_t line) const {
  const auto& index = line_index();
  if (lost_ || line == 0 || line > index.count) return {};
  const std::uint32_t start = line_start(index, line);
  const std::string_view text = indexed(view());
  const void* nl = std::memchr(text.data() + start, '\n', text.size() - start);
  const std::uint32_t end = nl ? static_cast<std::uint32_t>(static_cast<const char*>(nl) - text.data())
                               : static_cast<std::uint32_t>(view().size());
  std::string_view s(view().data() + start, end - start);
  if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
  return s;
}

}  // namespace sdl
