// The SDL syntax tree. Every node carries its source span (byte offsets into
// the SourceFile it was parsed from) so later passes point at the user's
// tokens. equivalent() ignores spans, declared counts and comment placement.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "runtime/pool.hpp"
#include "runtime/source.hpp"

namespace sdl::ast {

struct Name {
  std::string text;
  Span span;
};

struct Count {
  std::uint64_t value = 0;
  Span span;
};

struct Point {
  double x = 0, y = 0, z = 0;
  Span span;  // from '{' to '}'
};

// `{ C1 7 8 }`: bridge to contour C1, from point 7 of this contour to point 8 of C1.
// `{ C1 }` (ext): the compiler chooses the points.
struct Bridge {
  Name contour;
  std::optional<Count> from;
  std::optional<Count> to;
  Span span;
};

enum class AdjacencyKind : std::uint8_t { Next, Prev };

struct Adjacency {
  AdjacencyKind kind = AdjacencyKind::Next;
  std::vector<Bridge> bridges;
  // Number of points of the contour written before this item: it stands
  // between point position-1 and point position. Carries no meaning, kept so
  // that printing preserves the author's layout and comments.
  std::uint32_t position = 0;
  Span keyword;  // ADJNEXT / ADJPREV
  Span span;
};

struct Contour {
  Name name;
  std::optional<Count> count;
  PooledVector<Point> points;  // from File::pool when parsed (runtime/pool.hpp)
  std::vector<Adjacency> adjacencies;  // in file order, positions non-decreasing
  Span keyword;  // CONTOUR
  Span span;     // from '{' to '}'
};

struct Section {
  Name name;
  std::optional<Count> count;
  std::vector<Contour> contours;
  Span keyword;  // SECTION
  Span span;
};

// A `%` comment, text without the '%' and without the line end.
struct Comment {
  std::string text;
  Span span;
  bool own_line = true;  // nothing but white space before it on its line
};

struct File {
  // The parser's pool for the contours' points: first, so that it goes last.
  std::shared_ptr<BlockPool> pool;
  std::vector<Section> sections;
  std::vector<Comment> comments;  // in file order
};

// Structural equality ignoring spans, declared counts and comment placement
// (what the printer normalises): the round-trip law is equivalent(parse(print(f)), f).
bool equivalent(const File& a, const File& b);

}  // namespace sdl::ast
