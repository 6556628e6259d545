// Fusion adaptation of the AST nodes the grammar fills by attribute
// propagation. The other nodes are filled by semantic actions: their parts
// are optional or interleaved (counts, adjacency items among points) in ways
// a flat Fusion sequence does not describe.
#pragma once
#include <boost/fusion/include/adapt_struct.hpp>

#include "grammar/ast.hpp"

BOOST_FUSION_ADAPT_STRUCT(sdl::ast::Point, x, y, z)
