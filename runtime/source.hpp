// Source text and locations. Every diagnostic and AST node points into a
// SourceFile by byte offset; line and column are computed only when printed.
#pragma once
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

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

  const std::string& name() const { return name_; }
  std::string_view text() const { return text_; }
  LineCol line_col(std::uint32_t offset) const;
  // The text of the line holding offset, without its line terminator.
  std::string_view line_text(std::uint32_t line) const;
  std::uint32_t line_count() const { return static_cast<std::uint32_t>(line_starts().size()); }

 private:
  // Built on first use, under a lock (workers may report at once): only a
  // diagnostic needs lines, and on a large file the index costs as much as a
  // fifth of parsing it. A copy builds its own.
  struct LineIndex {
    std::mutex mutex;
    bool built = false;
    std::vector<std::uint32_t> starts;
    LineIndex() = default;
    LineIndex(const LineIndex&) {}
    LineIndex& operator=(const LineIndex&) {
      std::lock_guard<std::mutex> lock(mutex);
      built = false;
      starts.clear();
      return *this;
    }
  };
  const std::vector<std::uint32_t>& line_starts() const;

  std::string name_;
  std::string text_;
  mutable LineIndex lines_;
};

// Where a diagnostic points: a file (may be null for command-line problems) and a span.
struct SourceRange {
  const SourceFile* file = nullptr;
  Span span;
};

}  // namespace sdl
