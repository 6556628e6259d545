// What the X3 grammar needs besides the text: the source, the diagnostics
// and the error reporters. The reporters live in parse_errors.cpp so that
// message wording stays out of the heavy template code.
#pragma once
#include <cstdint>
#include <string_view>

#include "runtime/diagnostics.hpp"
#include "runtime/pool.hpp"
#include "runtime/source.hpp"

namespace sdl::grammar {

struct ParseState {
  const SourceFile& source;
  DiagnosticEngine& diags;
  const char* base;  // source.text().data(): spans are offsets from here
  const char* end;
  BlockPool* pool = nullptr;  // where the contours' points are kept, or the heap

  std::uint32_t offset(const char* p) const { return static_cast<std::uint32_t>(p - base); }
  Span span(const char* b, const char* e) const { return {offset(b), offset(e)}; }
};

// Key of the ParseState in the X3 context.
struct state_tag;

// Thrown once an error has been reported; the driver resynchronises from
// `where`. Not an expectation_failure, so no rule handler catches it again.
struct reported_error {
  const char* where;
};

// The blocks whose on_error handlers give the user's words for a failure.
enum class Block : std::uint8_t { Section, Contour, Adjacency };

// What the expectation operators say they wanted (x3 `which()`); the
// handlers tell a block's own closing brace from the others by these.
inline constexpr std::string_view close_section_what = "'}' to close the SECTION";
inline constexpr std::string_view close_contour_what = "'}' to close the CONTOUR";
inline constexpr std::string_view close_adjacency_what = "'}' to close the adjacency";

// An expectation failed inside `block`, whose text begins at rule_first
// (white space before its '{' allowed), at `where` wanting `which`.
[[noreturn]] void fail_expectation(ParseState& state, Block block, const char* rule_first,
                                   const char* where, std::string_view which);

// Token errors found by the token parsers themselves.
[[noreturn]] void fail_number(ParseState& state, const char* begin, const char* end,
                              std::uint8_t status);
[[noreturn]] void fail_integer(ParseState& state, const char* begin, const char* end,
                               std::uint8_t status, bool is_index);
[[noreturn]] void fail_name(ParseState& state, const char* begin, const char* bad);

// Text at the top level that is not a section.
void report_not_a_section(ParseState& state, const char* where);

}  // namespace sdl::grammar
