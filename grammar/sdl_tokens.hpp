// X3 primitive parsers for SDL's tokens, thin wrappers over sdl_lexer.hpp.
// Hand-written rather than composed from char_ classes: each token must end
// at a boundary (`1.2.3` is one bad number, not two numbers), numbers must
// round correctly and refuse nan/inf, and each is on the hot path.
#pragma once
#include <boost/spirit/home/x3.hpp>
#include <functional>

#include "grammar/ast.hpp"
#include "grammar/sdl_lexer.hpp"
#include "grammar/sdl_state.hpp"

namespace sdl::grammar {
namespace x3 = boost::spirit::x3;

template <typename Context>
ParseState& state_of(const Context& ctx) {
  return x3::get<state_tag>(ctx).get();
}

// White space and `%` comments. Comments are collected apart (parser.cpp),
// so skipping has no side effects and backtracking is harmless.
struct blank_parser : x3::parser<blank_parser> {
  using attribute_type = x3::unused_type;
  static bool const has_attribute = false;

  template <typename It, typename Ctx, typename RCtx, typename Attr>
  bool parse(It& first, const It& last, const Ctx&, RCtx&, Attr&) const {
    const char* p = lex::skip_blank(first, last);
    bool moved = p != first;
    first = p;
    return moved;
  }
};

// A keyword; its attribute is where it stands.
struct keyword_parser : x3::parser<keyword_parser> {
  using attribute_type = Span;
  static bool const has_attribute = true;
  std::string_view word;
  constexpr explicit keyword_parser(std::string_view w) : word(w) {}

  template <typename It, typename Ctx, typename RCtx, typename Attr>
  bool parse(It& first, const It& last, const Ctx& ctx, RCtx&, Attr& attr) const {
    x3::skip_over(first, last, ctx);
    if (!lex::keyword_at(first, last, word)) return false;
    if constexpr (!std::is_same_v<Attr, x3::unused_type>) attr = state_of(ctx).span(first, first + word.size());
    first += word.size();
    return true;
  }
};

// Any keyword, for lookahead only.
struct any_keyword_parser : x3::parser<any_keyword_parser> {
  using attribute_type = x3::unused_type;
  static bool const has_attribute = false;

  template <typename It, typename Ctx, typename RCtx, typename Attr>
  bool parse(It& first, const It& last, const Ctx& ctx, RCtx&, Attr&) const {
    x3::skip_over(first, last, ctx);
    if (first == last || (*first != 'S' && *first != 'C' && *first != 'A')) return false;
    for (std::string_view kw : {"SECTION", "CONTOUR", "ADJNEXT", "ADJPREV"})
      if (lex::keyword_at(first, last, kw)) {
        first += kw.size();
        return true;
      }
    return false;
  }
};

// A name that is not a keyword. A keyword fails quietly: the rule's
// expectation reports it in the user's terms.
struct name_parser : x3::parser<name_parser> {
  using attribute_type = ast::Name;
  static bool const has_attribute = true;

  template <typename It, typename Ctx, typename RCtx, typename Attr>
  bool parse(It& first, const It& last, const Ctx& ctx, RCtx&, Attr& attr) const {
    x3::skip_over(first, last, ctx);
    lex::NameScan s = lex::scan_name(first, last);
    if (!s.end) return false;
    if (s.bad) fail_name(state_of(ctx), first, s.bad);
    std::string_view text(first, static_cast<std::size_t>(s.end - first));
    if (lex::is_keyword(text)) return false;
    attr.text.assign(text);
    attr.span = state_of(ctx).span(first, s.end);
    first = s.end;
    return true;
  }
};

// A count or a point index.
struct integer_parser : x3::parser<integer_parser> {
  using attribute_type = ast::Count;
  static bool const has_attribute = true;
  bool is_index;
  constexpr explicit integer_parser(bool index) : is_index(index) {}

  template <typename It, typename Ctx, typename RCtx, typename Attr>
  bool parse(It& first, const It& last, const Ctx& ctx, RCtx&, Attr& attr) const {
    x3::skip_over(first, last, ctx);
    lex::IntegerScan s = lex::scan_integer(first, last);
    if (s.status == lex::ScanStatus::None) return false;
    if (s.status != lex::ScanStatus::Ok)
      fail_integer(state_of(ctx), first, s.end, static_cast<std::uint8_t>(s.status), is_index);
    attr.value = s.value;
    attr.span = state_of(ctx).span(first, s.end);
    first = s.end;
    return true;
  }
};

// A coordinate.
struct number_parser : x3::parser<number_parser> {
  using attribute_type = double;
  static bool const has_attribute = true;

  template <typename It, typename Ctx, typename RCtx, typename Attr>
  bool parse(It& first, const It& last, const Ctx& ctx, RCtx&, Attr& attr) const {
    x3::skip_over(first, last, ctx);
    lex::NumberScan s = lex::scan_number(first, last);
    if (s.status == lex::ScanStatus::None) return false;
    if (s.status != lex::ScanStatus::Ok)
      fail_number(state_of(ctx), first, s.end, static_cast<std::uint8_t>(s.status));
    attr = s.value;
    first = s.end;
    return true;
  }
};

// `{ x y z }` when it is exactly a well-formed point, read straight off the
// text; fails without moving or reporting otherwise, and the point rule then
// parses it (or reports it) as if this were not there. Nearly every item of
// a contour is a point, and X3's sequence costs as much as the numbers.
struct quick_point_parser : x3::parser<quick_point_parser> {
  using attribute_type = ast::Point;
  static bool const has_attribute = true;

  template <typename It, typename Ctx, typename RCtx, typename Attr>
  bool parse(It& first, const It& last, const Ctx& ctx, RCtx&, Attr& attr) const {
    const char* open = lex::skip_blank(first, last);
    if (open == last || *open != '{') return false;
    const char* q = open + 1;
    double xyz[3];
    for (double& v : xyz) {
      q = lex::skip_blank(q, last);
      const lex::NumberScan s = lex::scan_number(q, last);
      if (s.status != lex::ScanStatus::Ok) return false;
      v = s.value;
      q = s.end;
    }
    q = lex::skip_blank(q, last);
    if (q == last || *q != '}') return false;
    ++q;
    // The rule's span: from the '{' (past the blanks) to after the '}'.
    if constexpr (!std::is_same_v<Attr, x3::unused_type>)
      attr = ast::Point{xyz[0], xyz[1], xyz[2], state_of(ctx).span(open, q)};
    first = q;
    return true;
  }
};

}  // namespace sdl::grammar
