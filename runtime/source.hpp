// Source text and locations. Every diagnostic and AST node points into a
// SourceFile by byte offset; line and column are computed only when printed.
#pragma once
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/mapped_text.hpp"

namespace sdl {

// Half-open byte range [begin, end) in one source file.
struct Span {
  std::uint32_t begin = 0;
  std::uint32_t end = 0;
  friend bool operator==(const Span&, const Span&) = default;
};

struct LineCol {
  std::uint32_t line = 0;    // 1-based
  std::uint32_t column = 0;  // 1-based, in characters (UTF-8 code points)
};

class SourceFile {
 public:
  SourceFile(std::string name, std::string text);
  // The text of a mapped file (runtime/mapped_text.hpp); copies share it.
  SourceFile(std::string name, std::shared_ptr<const MappedText> text);

  const std::string& name() const { return name_; }
  std::string_view text() const;
  LineCol line_col(std::uint32_t offset) const;
  // The text of the line holding offset, without its line terminator.
  std::string_view line_text(std::uint32_t line) const;
  std::uint32_t line_count() const;

  // What stat() says of a regular file (nothing for a pipe, a terminal, or
  // no file), taken before reading it so that a change while reading shows.
  struct FileStamp {
    std::string path;
    std::uint64_t device = 0, inode = 0, size = 0;
    std::int64_t mtime_ns = 0;
    friend bool operator==(const FileStamp&, const FileStamp&) = default;
  };
  static std::optional<FileStamp> stamp(const std::string& path);
  // The text is all of that file: only such a text can be released.
  void read_from(FileStamp file) { file_ = std::move(file); }
  // Frees the text until something asks for it again (a diagnostic's line
  // and caret, at the end), when it is read back from the file: on a large
  // input the text is as big as the mesh's vertices, and after parsing
  // nothing but diagnostics needs it. Does nothing for a text from no file.
  // Should the file have changed meanwhile, locations print without line,
  // column and source line. Not while another thread reads the text.
  void release_text() const;
  bool text_released() const { return released_; }

 private:
  // Built as far as a location asks, under a lock (workers may report at
  // once): only a diagnostic needs lines, and on a large file indexing all
  // of it costs as much as a fifth of parsing it, while the usual remark
  // points at line 1. A copy builds its own. Sparse: the start of every
  // kLineStride-th line (1, 1 + kLineStride, ...), the lines between found
  // by a scan, so a file of a million lines indexes in 16 KB, not 4 MB of
  // fresh pages.
  static constexpr std::uint32_t kLineStride = 256;
  struct LineIndex {
    std::mutex mutex;
    std::vector<std::uint32_t> starts;  // empty until first asked
    std::uint32_t scanned = 0;          // the newlines before this offset are counted
    std::uint32_t lines = 1;            // lines begun before `scanned`: its newlines + 1
    bool complete = false;              // scanned to the end of the text
    LineIndex() = default;
    LineIndex(const LineIndex&) {}
    LineIndex& operator=(const LineIndex&) {
      std::lock_guard<std::mutex> lock(mutex);
      reset();
      return *this;
    }
    void reset() {
      std::vector<std::uint32_t>().swap(starts);
      scanned = 0, lines = 1, complete = false;
    }
  };
  // Under lines_.mutex: reads a released text back, then scans until every
  // line starting at or before `offset` is indexed, and line `line` too.
  void index_through(std::uint32_t offset, std::uint32_t line) const;
  // Where `line` (1 .. lines indexed) begins.
  std::uint32_t line_start(std::uint32_t line) const;
  // Reads a released text back, under lines_.mutex; false when the file changed.
  bool restore_text() const;
  // The text: the mapping's while there is one, else text_.
  std::string_view view() const { return mapped_ ? mapped_->view() : std::string_view(text_); }

  std::string name_;
  mutable std::string text_;
  // A large file is mapped when first read (the driver) and when a released
  // text is read back (its pages shared with the page cache): reading it
  // into a string touched a fresh page per 4 KB, which cost more than
  // parsing it, or than printing the diagnostics. Copies share the mapping.
  mutable std::shared_ptr<const MappedText> mapped_;
  std::optional<FileStamp> file_;
  mutable bool released_ = false;
  mutable bool lost_ = false;  // released, and the file changed since: no text to show
  mutable LineIndex lines_;
};

// Where a diagnostic points: a file (may be null for command-line problems) and a span.
struct SourceRange {
  const SourceFile* file = nullptr;
  Span span;
};

}  // namespace sdl
