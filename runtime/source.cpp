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
  lines_.reset();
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

// Counts the newlines of text[begin, end), given `lines` begun before
// `begin`, and appends the start of every kLineStride-th line to `starts`;
// returns the lines begun before `end`.
std::uint32_t scan_lines(const char* text, std::uint32_t begin, std::uint32_t end, std::uint32_t lines,
                         std::vector<std::uint32_t>& starts, std::uint32_t stride) {
  for (const char* p = text + begin;
       (p = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(text + end - p)))); ++p)
    if (lines++ % stride == 0) starts.push_back(static_cast<std::uint32_t>(p - text + 1));
  return lines;
}
}  // namespace

void SourceFile::index_through(std::uint32_t offset, std::uint32_t line) const {
  restore_text();
  auto& ix = lines_;
  if (ix.starts.empty()) ix.starts.push_back(0);
  if (ix.complete || (ix.scanned > offset && ix.lines >= line)) return;
  const std::string_view text = indexed(view());
  // In blocks well past what was asked, so that diagnostics printed in file
  // order do not rescan from each one.
  constexpr std::uint32_t kBlock = 1u << 18;
  const std::uint32_t size = static_cast<std::uint32_t>(text.size());
  while (!ix.complete && (ix.scanned <= offset || ix.lines < line)) {
    const std::uint32_t end = size - ix.scanned > kBlock ? ix.scanned + kBlock : size;
    ix.lines = scan_lines(text.data(), ix.scanned, end, ix.lines, ix.starts, kLineStride);
    ix.scanned = end;
    ix.complete = end == size;
  }
}

std::uint32_t SourceFile::line_count() const {
  std::lock_guard<std::mutex> lock(lines_.mutex);
  index_through(0xFFFFFFFFu, 0xFFFFFFFFu);
  return lines_.lines;
}

std::uint32_t SourceFile::line_start(std::uint32_t line) const {
  const std::string_view text = indexed(view());
  std::uint32_t start = lines_.starts[(line - 1) / kLineStride];
  for (std::uint32_t skip = (line - 1) % kLineStride; skip > 0; --skip)
    start = static_cast<std::uint32_t>(static_cast<const char*>(std::memchr(text.data() + start, '\n', text.size() - start)) -
                                       text.data()) + 1;
  return start;
}

LineCol SourceFile::line_col(std::uint32_t offset) const {
  std::lock_guard<std::mutex> lock(lines_.mutex);
  index_through(offset, 1);  // first: it reads a released text back
  if (lost_) return {0, 0};
  const std::string_view text = view();
  offset = std::min<std::uint32_t>(offset, static_cast<std::uint32_t>(text.size()));
  // The last indexed line starting at or before offset, then the newlines before it.
  const auto& starts = lines_.starts;
  const auto block =
      static_cast<std::uint32_t>(std::upper_bound(starts.begin(), starts.end(), offset) - starts.begin()) - 1;
  std::uint32_t line = block * kLineStride + 1, start = starts[block];
  for (const char* p = text.data() + start;
       (p = static_cast<const char*>(std::memchr(p, '\n', offset - static_cast<std::size_t>(p - text.data())))); ++p)
    ++line, start = static_cast<std::uint32_t>(p - text.data()) + 1;
  std::uint32_t column = 1;
  for (std::uint32_t i = start; i < offset; ++i)
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) ++column;
  return {line, column};
}

std::string_view SourceFile::line_text(std::uint32_t line) const {
  std::lock_guard<std::mutex> lock(lines_.mutex);
  index_through(0, line);
  if (lost_ || line == 0 || line > lines_.lines) return {};
  const std::uint32_t start = line_start(line);
  const std::string_view text = indexed(view());
  const void* nl = std::memchr(text.data() + start, '\n', text.size() - start);
  const std::uint32_t end = nl ? static_cast<std::uint32_t>(static_cast<const char*>(nl) - text.data())
                               : static_cast<std::uint32_t>(view().size());
  std::string_view s(view().data() + start, end - start);
  if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
  return s;
}

}  // namespace sdl
