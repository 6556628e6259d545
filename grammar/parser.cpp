// The front end's driver: collects comments, then parses the file one
// section at a time with the X3 grammar. A section with an error is
// reported once and dropped, and parsing resumes at the next `{ SECTION`.
#include "grammar/parser.hpp"

#include <limits>
#include <new>

#include "grammar/sdl_config.hpp"
#include "grammar/sdl_lexer.hpp"
#include "grammar/sdl_rules.hpp"

namespace sdl {
namespace {

using grammar::lex::is_space;

// SDL has no string literals, so every '%' outside a comment starts one:
// comments can be found without parsing, whatever the syntax errors.
void collect_comments(const char* base, const char* begin, const char* end, std::vector<ast::Comment>& out) {
  const char* p = begin;
  const char* line_start = begin;
  while (p != end) {
    const void* hit = std::memchr(p, '%', static_cast<std::size_t>(end - p));
    if (!hit) break;
    const char* c = static_cast<const char*>(hit);
    // Start of c's line: scan back only as far as needed.
    const char* ls = c;
    while (ls != line_start && ls[-1] != '\n') --ls;
    bool own_line = true;
    for (const char* q = ls; q != c; ++q)
      if (!is_space(*q)) {
        own_line = false;
        break;
      }
    const char* eol = grammar::lex::skip_comment(c, end);
    const char* text_end = eol;
    if (text_end != c && text_end[-1] == '\n') --text_end;
    while (text_end != c + 1 && (text_end[-1] == ' ' || text_end[-1] == '\t' || text_end[-1] == '\r'))
      --text_end;
    ast::Comment comment;
    comment.text.assign(c + 1, text_end);
    comment.span = {static_cast<std::uint32_t>(c - base), static_cast<std::uint32_t>(text_end - base)};
    comment.own_line = own_line;
    out.push_back(std::move(comment));
    p = line_start = eol;
  }
}

}  // namespace

ast::File parse_sdl(const SourceFile& source, DiagnosticEngine& diags) {
  namespace x3 = boost::spirit::x3;
  ast::File file;
  std::string_view text = source.text();
  if (text.size() > std::numeric_limits<std::uint32_t>::max()) {
    diags.report(DiagKind::InputTooLarge, {&source, {}}, "{} is {} bytes; sdlc reads files up to 4 GiB",
                 source.name(), text.size());
    return file;
  }
  const char* base = text.data();
  const char* end = base + text.size();
  grammar::ParseState state{source, diags, base, end};
  try {
    const char* it = grammar::lex::skip_bom(base, end);
    collect_comments(base, it, end, file.comments);
    const grammar::skipper_type skipper{};
    const auto parser = x3::with<grammar::state_tag>(std::ref(state))[grammar::section()];
    it = grammar::lex::skip_blank(it, end);
    while (it != end && !diags.limit_reached()) {
      const char* start = it;
      ast::Section section;
      try {
        if (x3::phrase_parse(it, end, parser, skipper, section)) {
          file.sections.push_back(std::move(section));
          continue;
        }
        grammar::report_not_a_section(state, start);
        it = grammar::lex::next_section(start + 1, end);
      } catch (const grammar::reported_error& e) {
        it = grammar::lex::next_section(std::max(e.where, start + 1), end);
      } catch (const x3::expectation_failure<const char*>& e) {
        // Every expectation is inside a rule with a handler; kept as a backstop.
        diags.report(DiagKind::SyntaxError, {&source, state.span(e.where(), e.where())}, "expected {}",
                     e.which());
        it = grammar::lex::next_section(std::max(e.where(), start + 1), end);
      }
    }
  } catch (const std::bad_alloc&) {
    diags.report(DiagKind::InputTooLarge, {&source, {}}, "not enough memory to parse {}", source.name());
  }
  return file;
}

}  // namespace sdl
