// The canonical printer (language reference §4). Output is a list of
// lines, each tied to the source offset of the item that starts it; a
// comment goes before the first line whose item came after it (own-line
// comments) or at the end of the last line before it (trailing comments),
// so printed text parses back to the same placement.
#include "grammar/printer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

namespace sdl {
namespace {

class Printer {
 public:
  Printer(const ast::File& file, const PrintOptions& options)
      : comments_(file.comments), keep_comments_(options.keep_comments) {}

  std::string finish() {
    // Comments after the last item: trailing ones may still end its line.
    flush_comments(std::numeric_limits<std::uint64_t>::max(), 0);
    end_line();
    return fmt::to_string(out_);
  }

  void section(const ast::Section& s) {
    begin_line(s.span.begin, 0);
    fmt::format_to(std::back_inserter(out_), "{{ SECTION {} {}", s.name.text, s.contours.size());
    for (const ast::Contour& c : s.contours) contour(c);
    close(s.span, 0);
  }

 private:
  void contour(const ast::Contour& c) {
    begin_line(c.span.begin, 2);
    fmt::format_to(std::back_inserter(out_), "{{ CONTOUR {} {}", c.name.text, c.points.size());
    std::size_t next_adj = 0;
    for (std::size_t i = 0; i <= c.points.size(); ++i) {
      while (next_adj < c.adjacencies.size() &&
             (c.adjacencies[next_adj].position <= i || i == c.points.size()))
        adjacency(c.adjacencies[next_adj++]);
      if (i < c.points.size()) point(c.points[i]);
    }
    close(c.span, 2);
  }

  void point(const ast::Point& p) {
    begin_line(p.span.begin, 4);
    fmt::format_to(std::back_inserter(out_), "{{ {} {} {} }}", p.x, p.y, p.z);
  }

  void adjacency(const ast::Adjacency& a) {
    begin_line(a.span.begin, 4);
    out_.append(std::string_view(a.kind == ast::AdjacencyKind::Next ? "{ ADJNEXT" : "{ ADJPREV"));
    for (const ast::Bridge& b : a.bridges) {
      fmt::format_to(std::back_inserter(out_), " {{ {}", b.contour.text);
      // Half a pair cannot be written; the grammar takes both or none.
      if (b.from && b.to) fmt::format_to(std::back_inserter(out_), " {} {}", b.from->value, b.to->value);
      out_.append(std::string_view(" }"));
    }
    out_.append(std::string_view(" }"));
  }

  // A closing brace stands for the block's last byte; comments before it
  // belong to the block's body and take its indentation.
  void close(Span span, int indent) {
    std::uint64_t anchor = span.end > span.begin ? span.end - 1u : span.begin;
    flush_comments(anchor, indent + 2);
    start_line(indent);
    out_.push_back('}');
  }

  void begin_line(std::uint64_t anchor, int indent) {
    flush_comments(anchor, indent);
    start_line(indent);
  }

  void start_line(int indent) {
    end_line();
    out_.append(std::string_view("                ", static_cast<std::size_t>(std::min(indent, 16))));
    line_open_ = true;
    line_has_comment_ = false;
  }

  void end_line() {
    if (line_open_) out_.push_back('\n');
    line_open_ = false;
  }

  // Prints the comments that came before `anchor`.
  void flush_comments(std::uint64_t anchor, int indent) {
    if (!keep_comments_) return;
    while (next_comment_ < comments_.size() && comments_[next_comment_].span.begin < anchor) {
      const ast::Comment& c = comments_[next_comment_++];
      if (!c.own_line && line_open_ && !line_has_comment_) {
        out_.append(std::string_view(" %"));
      } else {
        start_line(indent);
        out_.push_back('%');
      }
      comment_text(c.text);
      line_has_comment_ = true;
      // Nothing may follow a comment on its line.
      end_line();
      line_open_ = false;
    }
  }

  void comment_text(const std::string& text) {
    // A line feed would end the comment early (only a pass can put one
    // there); trailing blanks would not read back.
    std::size_t n = text.size();
    while (n > 0 && (text[n - 1] == ' ' || text[n - 1] == '\t' || text[n - 1] == '\r')) --n;
    for (std::size_t i = 0; i < n; ++i) out_.push_back(text[i] == '\n' ? ' ' : text[i]);
  }

  const std::vector<ast::Comment>& comments_;
  bool keep_comments_;
  fmt::memory_buffer out_;
  std::size_t next_comment_ = 0;
  bool line_open_ = false;
  bool line_has_comment_ = false;
};

}  // namespace

std::string print_sdl(const ast::File& file, const PrintOptions& options) {
  Printer p(file, options);
  for (const ast::Section& s : file.sections) p.section(s);
  return p.finish();
}

}  // namespace sdl
