// Syntax error messages, in the words of the language reference: what was
// expected, what is there, and for an unclosed block where it was opened.
#include <string>

#include "grammar/sdl_lexer.hpp"
#include "grammar/sdl_state.hpp"

namespace sdl::grammar {
namespace {

constexpr std::size_t max_shown = 32;

std::size_t utf8_length(unsigned char lead) {
  if (lead >= 0xF0) return 4;
  if (lead >= 0xE0) return 3;
  if (lead >= 0xC0) return 2;
  return 1;
}

// A token as it appears in a message: quoted, control bytes escaped, long
// words shortened at a character boundary.
std::string shown(const char* b, const char* e) {
  std::string out = "'";
  std::size_t n = static_cast<std::size_t>(e - b);
  bool cut = n > max_shown;
  const char* stop = b + (cut ? max_shown : n);
  while (cut && stop > b && (static_cast<unsigned char>(*stop) & 0xC0) == 0x80) --stop;
  for (const char* p = b; p != stop; ++p) {
    auto c = static_cast<unsigned char>(*p);
    if (c < 0x20 || c == 0x7F) out += fmt::format("\\x{:02x}", c);
    else out += *p;
  }
  if (cut) out += "...";
  return out + "'";
}

// The token a failed expectation ran into.
struct Found {
  Span span;
  std::string text;      // for the message
  std::string_view raw;  // the token itself (empty at end of file)
  bool eof = false;
  bool open_brace = false;
};

Found found_at(const ParseState& st, const char* where) {
  const char* p = lex::skip_blank(where, st.end);
  Found f;
  if (p == st.end) {
    f.span = st.span(p, p);
    f.text = "end of file";
    f.eof = true;
    return f;
  }
  const char* e = (*p == '{' || *p == '}') ? p + 1 : lex::word_end(p, st.end);
  f.span = st.span(p, e);
  f.text = shown(p, e);
  f.raw = std::string_view(p, static_cast<std::size_t>(e - p));
  f.open_brace = *p == '{';
  return f;
}

// "SECTION S0", "CONTOUR C0" or "ADJNEXT", read back from the block's header.
std::string block_label(const ParseState& st, const char* open) {
  const char* kw = lex::skip_blank(open + 1, st.end);
  const char* kw_end = lex::word_end(kw, st.end);
  std::string label(kw, kw_end);
  if (label == "ADJNEXT" || label == "ADJPREV") return label;
  const char* name = lex::skip_blank(kw_end, st.end);
  lex::NameScan s = lex::scan_name(name, st.end);
  if (s.end && !s.bad) {
    label.push_back(' ');
    label.append(name, s.end);
  }
  return label;
}

std::string_view close_what(Block b) {
  switch (b) {
    case Block::Section: return close_section_what;
    case Block::Contour: return close_contour_what;
    case Block::Adjacency: return close_adjacency_what;
  }
  return {};
}

std::string_view body_alternatives(Block b) {
  switch (b) {
    case Block::Section: return "'{ CONTOUR' or '}'";
    case Block::Contour: return "a point '{ x y z }', an adjacency or '}'";
    case Block::Adjacency: return "a bridge or '}'";
  }
  return {};
}

}  // namespace

void fail_expectation(ParseState& st, Block block, const char* rule_first, const char* where,
                      std::string_view which) {
  Found f = found_at(st, where);
  const char* open = lex::skip_blank(rule_first, st.end);
  if (which == close_what(block)) {
    std::string label = block_label(st, open);
    if (f.eof || f.open_brace) {
      // A '{' here starts a block this one cannot hold: this one is unclosed.
      LineCol lc = st.source.line_col(st.offset(open));
      st.diags
          .report(DiagKind::UnclosedBlock, {&st.source, f.span}, "expected '}}' to close {} opened at {}:{}",
                  label, lc.line, lc.column)
          .note({&st.source, st.span(open, open + 1)}, "{} opened here", label);
    } else {
      st.diags.report(DiagKind::SyntaxError, {&st.source, f.span}, "expected {} in {}, found {}",
                      body_alternatives(block), label, f.text);
    }
  } else if (which.starts_with("a name") && lex::is_keyword(f.raw)) {
    st.diags.report(DiagKind::KeywordAsName, {&st.source, f.span}, "expected {}, found keyword {}", which,
                    f.text);
  } else {
    st.diags.report(DiagKind::SyntaxError, {&st.source, f.span}, "expected {}, found {}", which, f.text);
  }
  throw reported_error{lex::skip_blank(where, st.end)};
}

void fail_number(ParseState& st, const char* b, const char* e, std::uint8_t status) {
  SourceRange r{&st.source, st.span(b, e)};
  switch (static_cast<lex::ScanStatus>(status)) {
    case lex::ScanStatus::NonFinite:
      st.diags.report(DiagKind::InvalidNumber, r, "{} is not a number in SDL; coordinates must be finite",
                      shown(b, e));
      break;
    case lex::ScanStatus::Overflow:
      st.diags.report(DiagKind::InvalidNumber, r, "number {} is too large for a double", shown(b, e));
      break;
    default:
      st.diags.report(DiagKind::InvalidNumber, r, "malformed number {}", shown(b, e));
      break;
  }
  throw reported_error{b};
}

void fail_integer(ParseState& st, const char* b, const char* e, std::uint8_t status, bool is_index) {
  SourceRange r{&st.source, st.span(b, e)};
  const char* what = is_index ? "point index" : "count";
  if (static_cast<lex::ScanStatus>(status) == lex::ScanStatus::Overflow)
    st.diags.report(DiagKind::IntegerOverflow, r, "{} {} is too large (the largest is {})", what,
                    shown(b, e), lex::max_integer);
  else
    st.diags.report(DiagKind::SyntaxError, r, "expected a {} (a whole number), found {}", what, shown(b, e));
  throw reported_error{b};
}

void fail_name(ParseState& st, const char* b, const char* bad) {
  const char* e = lex::word_end(bad, st.end);
  const char* bad_end = bad + std::min<std::size_t>(utf8_length(static_cast<unsigned char>(*bad)),
                                                    static_cast<std::size_t>(e - bad));
  st.diags.report(DiagKind::SyntaxError, {&st.source, st.span(b, e)}, "invalid character {} in name {}",
                  shown(bad, bad_end), shown(b, e));
  throw reported_error{b};
}

void report_not_a_section(ParseState& st, const char* where) {
  Found f = found_at(st, where);
  if (f.eof) return;
  if (f.raw == "}")
    st.diags.report(DiagKind::SyntaxError, {&st.source, f.span}, "unmatched '}'");
  else
    st.diags.report(DiagKind::SyntaxError, {&st.source, f.span}, "expected '{{ SECTION', found {}", f.text);
}

}  // namespace sdl::grammar
