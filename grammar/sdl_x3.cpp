// The one translation unit that compiles the grammar.
#include "grammar/sdl_config.hpp"
#include "grammar/sdl_def.hpp"

namespace sdl::grammar {
BOOST_SPIRIT_INSTANTIATE(section_type, iterator_type, context_type)
}  // namespace sdl::grammar
