// The front end's driver: collects comments, then parses the file one
// section at a time with the X3 grammar. A section with an error is
// reported once and dropped, and parsing resumes at the next `{ SECTION`.
#include "grammar/parser.hpp"

#include <algorithm>
#include <cstring>
#include <iterator>
#include <limits>
#include <new>
#include <thread>
#include <vector>

#include "grammar/sdl_config.hpp"
#include "grammar/sdl_lexer.hpp"
#include "grammar/sdl_rules.hpp"
#include "runtime/parallel.hpp"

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

// Parses sections from `it` while they start before `stop` (serially: the
// end). Returns where the next section would start.
const char* parse_sections(grammar::ParseState& state, const char* it, const char* stop,
                           std::vector<ast::Section>& out) {
  namespace x3 = boost::spirit::x3;
  const grammar::skipper_type skipper{};
  const auto parser = x3::with<grammar::state_tag>(std::ref(state))[grammar::section()];
  const char* end = state.end;
  DiagnosticEngine& diags = state.diags;
  it = grammar::lex::skip_blank(it, end);
  while (it != end && it < stop && !diags.limit_reached()) {
    const char* start = it;
    ast::Section section;
    try {
      if (x3::phrase_parse(it, end, parser, skipper, section)) {
        out.push_back(std::move(section));
        continue;
      }
      grammar::report_not_a_section(state, start);
      it = grammar::lex::next_section(start + 1, end);
    } catch (const grammar::reported_error& e) {
      it = grammar::lex::next_section(std::max(e.where, start + 1), end);
    } catch (const x3::expectation_failure<const char*>& e) {
      // Every expectation is inside a rule with a handler; kept as a backstop.
      diags.report(DiagKind::SyntaxError, {&state.source, state.span(e.where(), e.where())}, "expected {}",
                   e.which());
      it = grammar::lex::next_section(std::max(e.where(), start + 1), end);
    }
  }
  return it;
}

// Big inputs on several threads: the text is cut at section starts found
// by scanning from evenly spaced line starts, each piece parsed into an
// engine of its own. The pieces stand only if each one ended exactly where
// the next began and none reported anything; otherwise (a cut inside a
// comment, any syntax error) the caller parses serially, so the result and
// every diagnostic are always the serial parse's.
bool parse_in_pieces(const SourceFile& source, const char* base, const char* begin, const char* end,
                     unsigned threads, ast::File& out) {
  constexpr std::size_t kMinPiece = 4u << 20;
  const auto size = static_cast<std::size_t>(end - begin);
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t pieces = std::min<std::size_t>(threads, size / kMinPiece);
  if (pieces < 2) return false;
  std::vector<const char*> cut{begin};
  for (std::size_t j = 1; j < pieces; ++j) {
    const char* p = begin + j * (size / pieces);
    const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(end - p));
    p = grammar::lex::next_section(nl ? static_cast<const char*>(nl) + 1 : end, end);
    if (p <= cut.back()) return false;
    cut.push_back(p);
  }
  cut.push_back(end);
  std::vector<std::vector<ast::Section>> parts(pieces);
  std::vector<std::vector<ast::Comment>> comments(pieces);
  std::vector<const char*> reached(pieces);
  std::vector<std::size_t> reports(pieces);
  parallel_for(pieces, threads, [&](std::size_t j) {
    // A piece starts at a '{' outside any comment (or at the text's start),
    // so its comments are the serial scan's from there on.
    collect_comments(base, cut[j], cut[j + 1], comments[j]);
    DiagnosticEngine local;
    grammar::ParseState state{source, local, base, end, out.pool.get()};
    reached[j] = parse_sections(state, cut[j], cut[j + 1], parts[j]);
    reports[j] = local.diagnostics().size();
  });
  for (std::size_t j = 0; j < pieces; ++j)
    if (reports[j] != 0 || reached[j] != cut[j + 1]) return false;
  std::size_t total = 0, total_comments = 0;
  for (const auto& p : parts) total += p.size();
  for (const auto& c : comments) total_comments += c.size();
  out.sections.reserve(total);
  for (auto& p : parts) std::move(p.begin(), p.end(), std::back_inserter(out.sections));
  out.comments.reserve(total_comments);
  for (auto& c : comments) std::move(c.begin(), c.end(), std::back_inserter(out.comments));
  return true;
}

}  // namespace

ast::File parse_sdl(const SourceFile& source, DiagnosticEngine& diags, unsigned threads) {
  ast::File file;
  std::string_view text = source.text();
  if (text.size() > std::numeric_limits<std::uint32_t>::max()) {
    diags.report(DiagKind::InputTooLarge, {&source, {}}, "{} is {} bytes; sdlc reads files up to 4 GiB",
                 source.name(), text.size());
    return file;
  }
  const char* base = text.data();
  const char* end = base + text.size();
  file.pool = std::make_shared<BlockPool>();
  grammar::ParseState state{source, diags, base, end, file.pool.get()};
  try {
    const char* it = grammar::lex::skip_bom(base, end);
    if (threads != 1 && parse_in_pieces(source, base, it, end, threads, file)) return file;
    file = ast::File{};
    file.pool = std::make_shared<BlockPool>();
    state.pool = file.pool.get();
    collect_comments(base, it, end, file.comments);
    parse_sections(state, it, end, file.sections);
  } catch (const std::bad_alloc&) {
    diags.report(DiagKind::InputTooLarge, {&source, {}}, "not enough memory to parse {}", source.name());
  }
  return file;
}

}  // namespace sdl
