// A big file is parsed in pieces on worker threads; what comes out must be
// the serial parse exactly: the same tree (printed and every span), the same
// diagnostics, whatever the text does where the pieces are cut.
#include <catch2/catch.hpp>

#include <fmt/format.h>

#include "tests/grammar/test_support.hpp"

using namespace sdl;

namespace {

// Every section, contour and point span, in order.
std::string spans(const ast::File& f) {
  std::string out;
  for (const auto& s : f.sections) {
    out += fmt::format("S{}-{} ", s.span.begin, s.span.end);
    for (const auto& c : s.contours) {
      out += fmt::format("C{}-{} ", c.span.begin, c.span.end);
      for (const auto& p : c.points) out += fmt::format("{} ", p.span.begin);
    }
  }
  return out;
}

// About `megabytes` of sections; `extra(k)` is inserted before section k.
std::string big_file(double megabytes, const std::function<std::string(int)>& extra) {
  std::string text;
  for (int k = 0; text.size() < megabytes * 1e6; ++k) {
    text += extra(k);
    text += fmt::format("{{ SECTION S{} 1\n  {{ CONTOUR c 40\n", k);
    for (int i = 0; i < 40; ++i) text += fmt::format("    {{ {} {}.25 {} }}\n", i % 7, i, k);
    text += "  }\n}\n";
  }
  return text;
}

void same_either_way(const std::string& text) {
  SourceFile source("big.sdl", text);
  DiagnosticEngine one, two;
  const ast::File serial = parse_sdl(source, one, 1);
  const ast::File pieces = parse_sdl(source, two, 3);
  REQUIRE(serial.sections.size() == pieces.sections.size());
  CHECK(print_sdl(serial) == print_sdl(pieces));
  CHECK(spans(serial) == spans(pieces));
  REQUIRE(serial.comments.size() == pieces.comments.size());
  for (std::size_t i = 0; i < serial.comments.size(); ++i) {
    CHECK(serial.comments[i].text == pieces.comments[i].text);
    CHECK(serial.comments[i].span == pieces.comments[i].span);
    CHECK(serial.comments[i].own_line == pieces.comments[i].own_line);
  }
  REQUIRE(one.diagnostics().size() == two.diagnostics().size());
  for (std::size_t i = 0; i < one.diagnostics().size(); ++i) {
    CHECK(one.diagnostics()[i].message == two.diagnostics()[i].message);
    CHECK(one.diagnostics()[i].range.span.begin == two.diagnostics()[i].range.span.begin);
  }
}

}  // namespace

TEST_CASE("a clean big file parses the same in pieces as in one go", "[parser][threads]") {
  same_either_way(big_file(13, [](int) { return std::string(); }));
}

TEST_CASE("comments that look like section starts do not move the cuts", "[parser][threads]") {
  same_either_way(big_file(13, [](int k) {
    return k % 50 == 0 ? std::string("% a long comment { SECTION X 1 { CONTOUR c 3 } } that is not one\n") : "";
  }));
}

TEST_CASE("comments on their own lines and after tokens are collected as the serial parse collects them",
          "[parser][threads]") {
  const std::string text = big_file(13, [](int k) {
    switch (k % 3) {
      case 0: return std::string("% own line\n  %   indented, trailing blanks  \t\n");
      case 1: return fmt::format("{{ SECTION T{} % after a name\n}} % after a brace\n", k);
      default: return std::string();
    }
  });
  SourceFile source("big.sdl", text);
  DiagnosticEngine diags;
  parse_sdl(source, diags, 1);
  REQUIRE(diags.diagnostics().empty());  // else the pieces are not kept, and this tests nothing
  same_either_way(text);
}

TEST_CASE("errors anywhere in a big file are reported as the serial parse reports them", "[parser][threads]") {
  same_either_way(big_file(13, [](int k) { return k == 3000 ? std::string("{ SECTION bad 1 { CONTOUR c 3 { 1 2 } }\n") : ""; }));
  same_either_way(big_file(13, [](int k) { return k == 20 ? std::string("stray words\n") : ""; }));
}
