// The iterator and context types the grammar is compiled for, so that the
// rule definitions are instantiated once, in sdl_x3.cpp.
#pragma once
#include <functional>

#include "grammar/sdl_state.hpp"
#include "grammar/sdl_tokens.hpp"

namespace sdl::grammar {

using iterator_type = const char*;
using skipper_type = blank_parser;
using phrase_context_type = x3::phrase_parse_context<skipper_type>::type;
using context_type = x3::context<state_tag, std::reference_wrapper<ParseState>, phrase_context_type>;

}  // namespace sdl::grammar
