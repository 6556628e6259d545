// The grammar's entry rule. The driver (parser.cpp) parses one section at a
// time with it, so that it can resynchronise between sections.
#pragma once
#include <boost/spirit/home/x3.hpp>

#include "grammar/ast.hpp"

namespace sdl::grammar {
namespace x3 = boost::spirit::x3;

struct section_class;
using section_type = x3::rule<section_class, ast::Section>;
BOOST_SPIRIT_DECLARE(section_type)

const section_type& section();

}  // namespace sdl::grammar
