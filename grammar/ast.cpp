#include "grammar/ast.hpp"

#include <algorithm>
#include <cstring>

namespace sdl::ast {
namespace {

// Numbers compare by bit pattern so that -0.0 and 0.0 are told apart: the
// printer must round-trip both.
bool same_number(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same(const std::optional<Count>& a, const std::optional<Count>& b) {
  return a.has_value() == b.has_value() && (!a || a->value == b->value);
}

bool same(const Bridge& a, const Bridge& b) {
  return a.contour.text == b.contour.text && same(a.from, b.from) && same(a.to, b.to);
}

bool same(const Adjacency& a, const Adjacency& b) {
  return a.kind == b.kind && a.position == b.position &&
         std::equal(a.bridges.begin(), a.bridges.end(), b.bridges.begin(), b.bridges.end(),
                    [](const Bridge& x, const Bridge& y) { return same(x, y); });
}

// Declared counts are not compared: the canonical printer writes the real
// numbers, and a wrong declaration is the checker's error, not a tree difference.
bool same(const Contour& a, const Contour& b) {
  return a.name.text == b.name.text &&
         std::equal(a.points.begin(), a.points.end(), b.points.begin(), b.points.end(),
                    [](const Point& p, const Point& q) {
                      return same_number(p.x, q.x) && same_number(p.y, q.y) && same_number(p.z, q.z);
                    }) &&
         std::equal(a.adjacencies.begin(), a.adjacencies.end(), b.adjacencies.begin(),
                    b.adjacencies.end(), [](const Adjacency& x, const Adjacency& y) { return same(x, y); });
}

bool same(const Section& a, const Section& b) {
  return a.name.text == b.name.text &&
         std::equal(a.contours.begin(), a.contours.end(), b.contours.begin(), b.contours.end(),
                    [](const Contour& x, const Contour& y) { return same(x, y); });
}

}  // namespace

bool equivalent(const File& a, const File& b) {
  return std::equal(a.sections.begin(), a.sections.end(), b.sections.begin(), b.sections.end(),
                    [](const Section& x, const Section& y) { return same(x, y); }) &&
         std::equal(a.comments.begin(), a.comments.end(), b.comments.begin(), b.comments.end(),
                    [](const Comment& x, const Comment& y) { return x.text == y.text; });
}

}  // namespace sdl::ast
