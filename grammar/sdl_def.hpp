// The SDL grammar (language reference §2) as X3 rules. Included by
// sdl_x3.cpp only. Keywords are followed by `>`: once the user has written
// `{ CONTOUR` the rest must be a contour, and the failure is reported in the
// block's terms by its on_error handler.
#pragma once
#include <algorithm>
#include <boost/spirit/home/x3.hpp>

#include "grammar/ast.hpp"
#include "grammar/sdl_ast_adapted.hpp"
#include "grammar/sdl_rules.hpp"
#include "grammar/sdl_state.hpp"
#include "grammar/sdl_tokens.hpp"

// An action does not change what its parser is expected to be: without
// this, a failed `> rule[action]` would say a mangled type name.
namespace boost::spirit::x3 {
template <typename Subject, typename Action>
struct get_info<action<Subject, Action>> {
  using result_type = std::string;
  std::string operator()(const action<Subject, Action>& p) const { return what(p.subject); }
};
}  // namespace boost::spirit::x3

namespace sdl::grammar {
namespace x3 = boost::spirit::x3;

namespace detail {

// Spans as plain offsets, set when a node has parsed: the first iterator is
// already past the white space before the node.
struct span_setter {
  template <typename It, typename Attr, typename Ctx>
  void on_success(const It& first, const It& last, Attr& attr, const Ctx& ctx) const {
    attr.span = state_of(ctx).span(first, last);
  }
};

// Blocks set their spans in actions (open/close): a rule with actions
// hands on_success no attribute.
template <Block B>
struct block_handler {
  template <typename It, typename Exception, typename Ctx>
  x3::error_handler_result on_error(It& first, const It&, const Exception& x, const Ctx& ctx) const {
    fail_expectation(state_of(ctx), B, first, x.where(), x.which());
  }
};

// A declared count is a hint for reserving, never trusted beyond what the
// remaining text could hold: nothing counted is shorter than `{0 0 0}`.
inline std::size_t reservation(std::uint64_t declared, std::size_t remaining, std::size_t cap) {
  return static_cast<std::size_t>(std::min<std::uint64_t>({declared, remaining / 7 + 1, cap}));
}

}  // namespace detail

struct section_class : detail::block_handler<Block::Section> {};
struct contour_class : detail::block_handler<Block::Contour> {};
struct adjacency_class : detail::block_handler<Block::Adjacency> {};
struct point_class : detail::span_setter {};
struct bridge_class;

// Rules exist for their names: an expectation failure says "expected <name>".
struct kw_section_class;
struct kw_contour_class;
struct section_name_class;
struct contour_name_class;
struct number_class;
struct second_index_class;
struct bridges_class;
struct close_point_class;
struct close_bridge_class;
struct close_section_class;
struct close_contour_class;
struct close_adjacency_class;

const section_type section_rule = "a section";
const x3::rule<contour_class, ast::Contour> contour_rule = "a contour";
const x3::rule<adjacency_class, ast::Adjacency> adjacency_rule = "an adjacency";
const x3::rule<point_class, ast::Point> point_rule = "a point";
const x3::rule<bridge_class, ast::Bridge> bridge_rule = "a bridge";
const x3::rule<bridges_class, std::vector<ast::Bridge>> bridges_rule = "a bridge such as '{ C1 7 8 }'";
const x3::rule<kw_section_class, Span> kw_section_rule = "SECTION after '{'";
const x3::rule<kw_contour_class, Span> kw_contour_rule = "CONTOUR after '{'";
const x3::rule<section_name_class, ast::Name> section_name_rule = "a name after SECTION";
const x3::rule<contour_name_class, ast::Name> contour_name_rule = "a name after CONTOUR";
const x3::rule<number_class, double> number_rule = "a number";
const x3::rule<second_index_class, ast::Count> second_index_rule =
    "a second point index (a bridge gives both points or none)";
const x3::rule<close_point_class> close_point_rule = "'}' after the three coordinates of a point";
const x3::rule<close_bridge_class> close_bridge_rule = "'}' to end the bridge";
const x3::rule<close_section_class> close_section_rule = close_section_what.data();
const x3::rule<close_contour_class> close_contour_rule = close_contour_what.data();
const x3::rule<close_adjacency_class> close_adjacency_rule = close_adjacency_what.data();

namespace tok {
constexpr auto lbrace = x3::lit('{');
constexpr auto rbrace = x3::lit('}');
constexpr keyword_parser section{"SECTION"};
constexpr keyword_parser contour{"CONTOUR"};
constexpr keyword_parser adjnext{"ADJNEXT"};
constexpr keyword_parser adjprev{"ADJPREV"};
constexpr any_keyword_parser any_keyword{};
constexpr name_parser name{};
constexpr integer_parser count{false};
constexpr integer_parser index{true};
constexpr number_parser number{};
constexpr quick_point_parser quick_point{};
}  // namespace tok

namespace act {
using x3::_attr;
using x3::_val;
using x3::_where;

// Spans of nodes built by actions: `_where` starts right after the brace.
const auto open = [](auto& ctx) { _val(ctx).span.begin = state_of(ctx).offset(_where(ctx).begin()) - 1; };
const auto close = [](auto& ctx) { _val(ctx).span.end = state_of(ctx).offset(_where(ctx).begin()); };
const auto set_keyword = [](auto& ctx) { _val(ctx).keyword = _attr(ctx); };
const auto set_name = [](auto& ctx) { _val(ctx).name = std::move(_attr(ctx)); };
const auto set_section_count = [](auto& ctx) {
  ast::Section& s = _val(ctx);
  s.count = _attr(ctx);
  auto remaining = static_cast<std::size_t>(state_of(ctx).end - _where(ctx).begin());
  s.contours.reserve(detail::reservation(s.count->value, remaining, 1u << 12));
};
const auto set_contour_count = [](auto& ctx) {
  ast::Contour& c = _val(ctx);
  c.count = _attr(ctx);
  auto remaining = static_cast<std::size_t>(state_of(ctx).end - _where(ctx).begin());
  c.points.reserve(detail::reservation(c.count->value, remaining, 1u << 16));
};
const auto push_contour = [](auto& ctx) {
  ast::Contour& c = _attr(ctx);
  if (BlockPool* pool = state_of(ctx).pool) {
    // Read on the heap (its buffer freed here, and reused by the next
    // contour), kept in the pool at its exact size: an overstated count
    // reserves nothing there.
    c.points = PooledVector<ast::Point>(c.points.begin(), c.points.end(), PoolAllocator<ast::Point>(pool));
  } else if (c.points.capacity() > 2 * c.points.size() + 16) {
    c.points.shrink_to_fit();  // give back what an overstated count reserved
  }
  _val(ctx).contours.push_back(std::move(c));
};
const auto push_point = [](auto& ctx) { _val(ctx).points.push_back(_attr(ctx)); };
const auto push_adjacency = [](auto& ctx) {
  ast::Contour& c = _val(ctx);
  ast::Adjacency& a = _attr(ctx);
  a.position = static_cast<std::uint32_t>(c.points.size());
  c.adjacencies.push_back(std::move(a));
};
const auto set_next = [](auto& ctx) {
  _val(ctx).kind = ast::AdjacencyKind::Next;
  _val(ctx).keyword = _attr(ctx);
};
const auto set_prev = [](auto& ctx) {
  _val(ctx).kind = ast::AdjacencyKind::Prev;
  _val(ctx).keyword = _attr(ctx);
};
const auto set_bridges = [](auto& ctx) { _val(ctx).bridges = std::move(_attr(ctx)); };
const auto set_contour = [](auto& ctx) { _val(ctx).contour = std::move(_attr(ctx)); };
const auto set_from = [](auto& ctx) { _val(ctx).from = _attr(ctx); };
const auto set_to = [](auto& ctx) { _val(ctx).to = _attr(ctx); };
}  // namespace act

// section   := '{' 'SECTION' name count? contour* '}'
const auto section_rule_def = tok::lbrace[act::open] > kw_section_rule[act::set_keyword] >
                              section_name_rule[act::set_name] > -tok::count[act::set_section_count] >
                              *contour_rule[act::push_contour] > close_section_rule[act::close];

// contour   := '{' 'CONTOUR' name count? item* '}'
// `{ SECTION` ends the section instead: the driver reports the missing '}'.
// quick_point takes the well-formed points; point_rule has the rest.
const auto contour_rule_def = (tok::lbrace[act::open] >> !tok::section) > kw_contour_rule[act::set_keyword] >
                              contour_name_rule[act::set_name] > -tok::count[act::set_contour_count] >
                              *(tok::quick_point[act::push_point] | point_rule[act::push_point] |
                                adjacency_rule[act::push_adjacency]) >
                              close_contour_rule[act::close];

// point     := '{' number number number '}'
// Not a point when a keyword follows '{': an adjacency, or the contour is
// unclosed. Tried first, as nearly every item is a point.
const auto point_rule_def = (tok::lbrace >> !tok::any_keyword) > number_rule > number_rule >
                            number_rule > close_point_rule;

// adjacency := '{' ('ADJNEXT' | 'ADJPREV') bridge+ '}'
const auto adjacency_rule_def = (tok::lbrace[act::open] >> (tok::adjnext[act::set_next] | tok::adjprev[act::set_prev])) >
                                bridges_rule[act::set_bridges] > close_adjacency_rule[act::close];
const auto bridges_rule_def = +bridge_rule;

// bridge    := '{' name (integer integer)? '}'
// A '{' without a name after it is left to the adjacency: usually its '}'
// is what is missing.
const auto bridge_rule_def = (tok::lbrace[act::open] >> tok::name[act::set_contour]) >
                             -(tok::index[act::set_from] > second_index_rule[act::set_to]) > close_bridge_rule[act::close];

const auto kw_section_rule_def = tok::section;
const auto kw_contour_rule_def = tok::contour;
const auto section_name_rule_def = tok::name;
const auto contour_name_rule_def = tok::name;
const auto number_rule_def = tok::number;
const auto second_index_rule_def = tok::index;
const auto close_point_rule_def = tok::rbrace;
const auto close_bridge_rule_def = tok::rbrace;
const auto close_section_rule_def = tok::rbrace;
const auto close_contour_rule_def = tok::rbrace;
const auto close_adjacency_rule_def = tok::rbrace;

BOOST_SPIRIT_DEFINE(section_rule, contour_rule, adjacency_rule, point_rule, bridge_rule, bridges_rule,
                    kw_section_rule, kw_contour_rule, section_name_rule, contour_name_rule, number_rule,
                    second_index_rule, close_point_rule, close_bridge_rule, close_section_rule,
                    close_contour_rule, close_adjacency_rule)

// Defined here, not inline: this header is compiled in sdl_x3.cpp only.
const section_type& section() { return section_rule; }

}  // namespace sdl::grammar
