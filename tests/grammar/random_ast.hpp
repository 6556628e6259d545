// A seeded generator of SDL syntax trees for the round-trip laws. It makes
// what a parser could have produced: valid names, finite doubles (with the
// awkward ones over-represented), bridges with and without points, and
// comments whose offsets fall between the items' offsets, own-line or
// trailing, so that the printer's placement rules are exercised.
#pragma once
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include "grammar/ast.hpp"

namespace sdl::test {

class RandomAst {
 public:
  explicit RandomAst(std::uint64_t seed) : rng_(seed) {}

  ast::File file() {
    ast::File f;
    offset_ = 0;
    comments_ = &f.comments;
    maybe_comments();
    for (int i = 0, n = below(5); i < n; ++i) f.sections.push_back(section());
    maybe_comments();
    return f;
  }

  double awkward_double() {
    static const double specials[] = {0.0,
                                      -0.0,
                                      1.0,
                                      -1.0,
                                      0.1,
                                      1.0 / 3.0,
                                      1e16,
                                      1e15,
                                      123456789012345678.0,
                                      1e-7,
                                      5e-324,
                                      -5e-324,
                                      2.2250738585072014e-308,
                                      std::numeric_limits<double>::max(),
                                      -std::numeric_limits<double>::max(),
                                      std::numeric_limits<double>::min(),
                                      9007199254740993.0,
                                      0.30000000000000004,
                                      1e22,
                                      1e23,
                                      -2.5e-5};
    switch (below(4)) {
      case 0: return specials[below(static_cast<int>(std::size(specials)))];
      case 1: {
        // Any finite bit pattern.
        for (;;) {
          double d = std::bit_cast<double>(std::uniform_int_distribution<std::uint64_t>()(rng_));
          if (std::isfinite(d)) return d;
        }
      }
      case 2: return std::round(std::uniform_real_distribution<double>(-1e4, 1e4)(rng_) * 1e6) / 1e6;
      default: return static_cast<double>(below(2001) - 1000);
    }
  }

 private:
  int below(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  bool chance(int percent) { return below(100) < percent; }
  Span tick() {
    Span s{offset_, offset_ + 1};
    offset_ += 2;
    return s;
  }

  std::string name() {
    static const char start[] = "ABCXYZabcz_";
    static const char rest[] = "ABCabc019_.:-";
    for (;;) {
      std::string s(1, start[below(sizeof start - 1)]);
      for (int i = 0, n = below(12); i < n; ++i) s += rest[below(sizeof rest - 1)];
      if (s != "SECTION" && s != "CONTOUR" && s != "ADJNEXT" && s != "ADJPREV") return s;
    }
  }

  std::string comment_text() {
    static const char* pieces[] = {" note", "%", "{ SECTION S9 }", " ", "\t", "x", "é", "}", " 1e5 ", "a\rb"};
    std::string s;
    for (int i = 0, n = below(5); i < n; ++i) s += pieces[below(10)];
    // The parser drops trailing blanks; the generator makes what it reads.
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.pop_back();
    return s;
  }

  void maybe_comments() {
    while (chance(15)) {
      ast::Comment c;
      c.text = comment_text();
      c.span = tick();
      c.own_line = chance(50);
      comments_->push_back(std::move(c));
    }
  }

  std::optional<ast::Count> count(std::size_t real) {
    if (chance(30)) return std::nullopt;
    // Mostly right; a wrong count is legal syntax and must survive printing.
    return ast::Count{chance(90) ? real : static_cast<std::uint64_t>(below(1000)), {}};
  }

  ast::Section section() {
    ast::Section s;
    s.span.begin = tick().begin;
    s.name.text = name();
    maybe_comments();
    for (int i = 0, n = below(4); i < n; ++i) s.contours.push_back(contour());
    s.count = count(s.contours.size());
    maybe_comments();
    s.span.end = tick().end;
    maybe_comments();
    return s;
  }

  ast::Contour contour() {
    ast::Contour c;
    c.span.begin = tick().begin;
    c.name.text = name();
    maybe_comments();
    int n = below(4) == 0 ? below(40) : below(6);
    for (int i = 0; i <= n; ++i) {
      while (chance(15)) {
        ast::Adjacency a;
        a.kind = chance(50) ? ast::AdjacencyKind::Next : ast::AdjacencyKind::Prev;
        a.position = static_cast<std::uint32_t>(c.points.size());
        a.span = tick();
        for (int b = 0, nb = 1 + below(3); b < nb; ++b) {
          ast::Bridge br;
          br.contour.text = name();
          if (chance(70)) {
            auto index = [&] {
              return chance(10) ? std::uint64_t{0xFFFFFFFFu} : static_cast<std::uint64_t>(below(50));
            };
            br.from = ast::Count{index(), {}};
            br.to = ast::Count{index(), {}};
          }
          a.bridges.push_back(std::move(br));
        }
        c.adjacencies.push_back(std::move(a));
        maybe_comments();
      }
      if (i == n) break;
      ast::Point p{awkward_double(), awkward_double(), awkward_double(), tick()};
      c.points.push_back(p);
      maybe_comments();
    }
    c.count = count(c.points.size());
    c.span.end = tick().end;
    maybe_comments();
    return c;
  }

  std::mt19937_64 rng_;
  std::uint32_t offset_ = 0;
  std::vector<ast::Comment>* comments_ = nullptr;
};

}  // namespace sdl::test
