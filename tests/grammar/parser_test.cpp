// The grammar of the language reference §2, and the tree it builds.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "tests/grammar/test_support.hpp"

using sdl::test::parse;
namespace ast = sdl::ast;

namespace {
std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
std::string slice(const sdl::test::Parsed& p, sdl::Span s) {
  return std::string(p.source->text().substr(s.begin, s.end - s.begin));
}
}  // namespace

TEST_CASE("the paper's example parses unchanged", "[parser][paper]") {
  std::string text = read_file(SDLC_SOURCE_DIR "/tests/grammar/data/paper_example.sdl");
  REQUIRE(!text.empty());
  auto p = parse(text, "paper_example.sdl");
  INFO(p->text());
  REQUIRE(p->ok());
  const ast::File& f = p->file;
  REQUIRE(f.sections.size() == 3);
  CHECK(f.sections[0].name.text == "S0");
  CHECK(f.sections[0].count->value == 2);
  CHECK(f.sections[0].contours[0].points.size() == 9);
  CHECK(f.sections[0].contours[1].points.size() == 11);
  const ast::Contour& c0 = f.sections[1].contours[0];
  CHECK(c0.points.size() == 17);
  REQUIRE(c0.adjacencies.size() == 1);
  const ast::Adjacency& adj = c0.adjacencies[0];
  CHECK(adj.kind == ast::AdjacencyKind::Next);
  CHECK(adj.position == 8);
  REQUIRE(adj.bridges.size() == 1);
  CHECK(adj.bridges[0].contour.text == "C1");
  CHECK(adj.bridges[0].from->value == 7);
  CHECK(adj.bridges[0].to->value == 8);
  CHECK(f.sections[2].contours[0].points.size() == 18);
  CHECK(f.sections[0].contours[0].points[0].x == 0.0);
  CHECK(f.sections[0].contours[1].points[0].x == 5.0);
  CHECK(f.sections[1].contours[0].points[0].z == 1.0);
  // The paper's two comments plus the file's header.
  REQUIRE(f.comments.size() == 4);
  CHECK(f.comments[2].text == " Section S0 has 2 contours");
  CHECK_FALSE(f.comments[2].own_line);
  CHECK(f.comments[3].text == " Bridge from C0-7 to C1-8");
}

TEST_CASE("an empty file is an empty stack", "[parser]") {
  for (std::string text : {"", "   \n\t\r\n", "% only a comment", "\xEF\xBB\xBF"}) {
    auto p = parse(text);
    CHECK(p->ok());
    CHECK(p->file.sections.empty());
  }
}

TEST_CASE("counts are optional", "[parser]") {
  auto p = parse("{ SECTION S0 { CONTOUR C0 { 0 0 0 } { 1 0 0 } { 0 1 0 } } }");
  REQUIRE(p->ok());
  CHECK_FALSE(p->file.sections[0].count);
  CHECK_FALSE(p->file.sections[0].contours[0].count);
  CHECK(p->file.sections[0].contours[0].points.size() == 3);
}

TEST_CASE("a wrong count is not a syntax error", "[parser]") {
  // The checker compares counts; the parser only records them.
  auto p = parse("{ SECTION S0 5 { CONTOUR C0 9 { 0 0 0 } } }");
  REQUIRE(p->ok());
  CHECK(p->file.sections[0].count->value == 5);
  CHECK(p->file.sections[0].contours[0].count->value == 9);
}

TEST_CASE("sections and contours may be empty", "[parser]") {
  auto p = parse("{ SECTION S0 0 } { SECTION S1 { CONTOUR C0 } }");
  REQUIRE(p->ok());
  REQUIRE(p->file.sections.size() == 2);
  CHECK(p->file.sections[0].contours.empty());
  CHECK(p->file.sections[1].contours[0].points.empty());
}

TEST_CASE("adjacency items stand anywhere among the points", "[parser][adjacency]") {
  auto p = parse(
      "{ SECTION S0 { CONTOUR C0\n"
      "  { ADJPREV { C1 } }\n"
      "  { 0 0 0 } { 1 0 0 }\n"
      "  { ADJNEXT { C1 1 2 } { C2 0 0 } }\n"
      "  { 0 1 0 }\n"
      "  { ADJNEXT { C3 4294967295 0 } }\n"
      "} }");
  INFO(p->text());
  REQUIRE(p->ok());
  const ast::Contour& c = p->file.sections[0].contours[0];
  REQUIRE(c.adjacencies.size() == 3);
  CHECK(c.adjacencies[0].kind == ast::AdjacencyKind::Prev);
  CHECK(c.adjacencies[0].position == 0);
  CHECK_FALSE(c.adjacencies[0].bridges[0].from);
  CHECK_FALSE(c.adjacencies[0].bridges[0].to);
  CHECK(c.adjacencies[1].position == 2);
  CHECK(c.adjacencies[1].bridges.size() == 2);
  CHECK(c.adjacencies[1].bridges[1].contour.text == "C2");
  CHECK(c.adjacencies[2].position == 3);
  CHECK(c.adjacencies[2].bridges[0].from->value == 4294967295u);
}

TEST_CASE("every node records the bytes it came from", "[parser][span]") {
  auto p = parse(
      "% head\n"
      "{ SECTION S0 1\n"
      "  { CONTOUR C0 3 { 0 0 0 } { ADJNEXT { C1 7 8 } } }\n"
      "}\n");
  REQUIRE(p->ok());
  const ast::Section& s = p->file.sections[0];
  CHECK(slice(*p, s.span).front() == '{');
  CHECK(slice(*p, s.span).back() == '}');
  CHECK(slice(*p, s.span).size() == p->source->text().size() - 8);
  CHECK(slice(*p, s.keyword) == "SECTION");
  CHECK(slice(*p, s.name.span) == "S0");
  CHECK(slice(*p, s.count->span) == "1");
  const ast::Contour& c = s.contours[0];
  CHECK(slice(*p, c.span) == "{ CONTOUR C0 3 { 0 0 0 } { ADJNEXT { C1 7 8 } } }");
  CHECK(slice(*p, c.keyword) == "CONTOUR");
  CHECK(slice(*p, c.name.span) == "C0");
  CHECK(slice(*p, c.count->span) == "3");
  CHECK(slice(*p, c.points[0].span) == "{ 0 0 0 }");
  const ast::Adjacency& a = c.adjacencies[0];
  CHECK(slice(*p, a.span) == "{ ADJNEXT { C1 7 8 } }");
  CHECK(slice(*p, a.keyword) == "ADJNEXT");
  CHECK(slice(*p, a.bridges[0].span) == "{ C1 7 8 }");
  CHECK(slice(*p, a.bridges[0].contour.span) == "C1");
  CHECK(slice(*p, a.bridges[0].from->span) == "7");
  CHECK(slice(*p, a.bridges[0].to->span) == "8");
  CHECK(slice(*p, p->file.comments[0].span) == "% head");
}

TEST_CASE("tokens need no white space around braces", "[parser]") {
  auto p = parse("{SECTION S0{CONTOUR C0{0 0 0}{1 0 0}{0 1 0}{ADJNEXT{C1 1 2}}}}");
  INFO(p->text());
  REQUIRE(p->ok());
  CHECK(p->file.sections[0].contours[0].points.size() == 3);
  CHECK(p->file.sections[0].contours[0].adjacencies.size() == 1);
}

TEST_CASE("huge declared counts are only a hint", "[parser][limits]") {
  // Reserving 4 billion points would exhaust memory; the count must not be trusted.
  auto p = parse("{ SECTION S0 4294967295 { CONTOUR C0 4294967295 { 0 0 0 } } }");
  REQUIRE(p->ok());
  const ast::Contour& c = p->file.sections[0].contours[0];
  CHECK(c.count->value == 4294967295u);
  CHECK(c.points.size() == 1);
  CHECK(c.points.capacity() < 1000);
}

TEST_CASE("many sections with declared counts", "[parser][limits]") {
  std::string text;
  for (int s = 0; s < 200; ++s) {
    text += "{ SECTION S" + std::to_string(s) + " 1 { CONTOUR C0 3000000000 ";
    for (int i = 0; i < 3; ++i) text += "{ 1 2 3 } ";
    text += "} }\n";
  }
  auto p = parse(text);
  REQUIRE(p->ok());
  CHECK(p->file.sections.size() == 200);
  for (const auto& s : p->file.sections) CHECK(s.contours[0].points.capacity() < 100);
}
