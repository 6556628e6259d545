// The canonical form (language reference §4) and the two printing laws:
// print(parse(print(f))) == print(f) and equivalent(parse(print(f)), f).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "tests/grammar/random_ast.hpp"
#include "tests/grammar/test_support.hpp"

using sdl::print_sdl;
using sdl::test::parse;
namespace ast = sdl::ast;

namespace {
std::string canonical(const std::string& text) {
  auto p = parse(text);
  INFO(p->text());
  REQUIRE(p->ok());
  return print_sdl(p->file);
}

// Both laws for a tree; returns the printed text.
std::string check_laws(const ast::File& f) {
  std::string once = print_sdl(f);
  auto p = parse(once);
  INFO(once);
  INFO(p->text());
  REQUIRE(p->ok());
  CHECK(ast::equivalent(p->file, f));
  CHECK(print_sdl(p->file) == once);
  return once;
}
}  // namespace

TEST_CASE("canonical layout: one header or point per line, two spaces a level", "[printer]") {
  CHECK(canonical("{SECTION S0{CONTOUR C0{0 0 1}{1 0 1}{ADJNEXT{C1 7 8}}{0 1 1}}{CONTOUR C1}}") ==
        "{ SECTION S0 2\n"
        "  { CONTOUR C0 3\n"
        "    { 0 0 1 }\n"
        "    { 1 0 1 }\n"
        "    { ADJNEXT { C1 7 8 } }\n"
        "    { 0 1 1 }\n"
        "  }\n"
        "  { CONTOUR C1 0\n"
        "  }\n"
        "}\n");
}

TEST_CASE("counts are always the real numbers", "[printer]") {
  CHECK(canonical("{ SECTION S0 7 { CONTOUR C0 99 { 1 2 3 } } }") ==
        "{ SECTION S0 1\n  { CONTOUR C0 1\n    { 1 2 3 }\n  }\n}\n");
}

TEST_CASE("several bridges and bridges without points", "[printer][adjacency]") {
  CHECK(canonical("{ SECTION S { CONTOUR C { ADJPREV { A } { B 1 2 } } } }") ==
        "{ SECTION S 1\n  { CONTOUR C 0\n    { ADJPREV { A } { B 1 2 } }\n  }\n}\n");
}

TEST_CASE("numbers print in the shortest form that reads back", "[printer][number]") {
  CHECK(canonical("{ SECTION S { CONTOUR C { 1.50 -0.0 +4.0E2 } { .5 1e-3 100000000000000000000 } "
                  "{ 0.1 1e-7 2.5e-320 } } }") ==
        "{ SECTION S 1\n  { CONTOUR C 3\n"
        "    { 1.5 -0 400 }\n"
        "    { 0.5 0.001 1e+20 }\n"
        "    { 0.1 1e-07 2.5e-320 }\n"
        "  }\n}\n");
}

TEST_CASE("comments stay where they were", "[printer][comment]") {
  std::string text =
      "% file header\n"
      "{ SECTION S0 2 % two contours\n"
      "  % about C0\n"
      "  { CONTOUR C0 3\n"
      "    { 0 0 0 } % first\n"
      "      % before the second\n"
      "    { 1 0 0 }\n"
      "    { 0 1 0 } % last\n"
      "    % end of C0\n"
      "  }\n"
      "  { CONTOUR C1 { 0 0 0 }   % one\n"
      "  }\n"
      "} % end of S0\n"
      "% trailer\n";
  CHECK(canonical(text) ==
        "% file header\n"
        "{ SECTION S0 2 % two contours\n"
        "  % about C0\n"
        "  { CONTOUR C0 3\n"
        "    { 0 0 0 } % first\n"
        "    % before the second\n"
        "    { 1 0 0 }\n"
        "    { 0 1 0 } % last\n"
        "    % end of C0\n"
        "  }\n"
        "  { CONTOUR C1 1\n"
        "    { 0 0 0 } % one\n"
        "  }\n"
        "} % end of S0\n"
        "% trailer\n");
}

TEST_CASE("comments inside tokens' lines move to the end of the item's line", "[printer][comment]") {
  // The point is one line in canonical form; the comment that split it ends it.
  CHECK(canonical("{ SECTION S { CONTOUR C { 1 % why\n 2 3 } } }") ==
        "{ SECTION S 1\n  { CONTOUR C 1\n    { 1 2 3 } % why\n  }\n}\n");
  // Two trailing comments cannot share a line: the second gets its own.
  CHECK(canonical("{ SECTION S { CONTOUR C { 1 % a\n 2 % b\n 3 } } }") ==
        "{ SECTION S 1\n  { CONTOUR C 1\n    { 1 2 3 } % a\n    % b\n  }\n}\n");
}

TEST_CASE("a file of comments only", "[printer][comment]") {
  CHECK(canonical("  % a\n% b\n") == "% a\n% b\n");
  CHECK(canonical("") == "");
}

TEST_CASE("printing without comments", "[printer][comment]") {
  auto p = parse("% x\n{ SECTION S % y\n}\n");
  CHECK(print_sdl(p->file, {.keep_comments = false}) == "{ SECTION S 0\n}\n");
}

TEST_CASE("printing is idempotent on the paper's example", "[printer][paper]") {
  auto p = parse(R"({ SECTION S0 2                  % Section S0 has 2 contours
  { CONTOUR C0 3  { 0 0 0 } { 1 0 0 } { 0 1 0 } }
  { CONTOUR C1 3 { 5 0 0 } { 6 0 0 } { 5 1 0 } }
}
{ SECTION S1 2
  { CONTOUR C0 3
    { 0 0 1 } { 1 0 1 }
    { ADJNEXT { C1 7 8 } }       % Bridge from C0-7 to C1-8
    { 0 1 1 }
  }
  { CONTOUR C1 3 { 5 0 1 } { 6 0 1 } { 5 1 1 } }
}
)");
  REQUIRE(p->ok());
  std::string once = check_laws(p->file);
  CHECK(once.find("    { ADJNEXT { C1 7 8 } } % Bridge from C0-7 to C1-8\n") != std::string::npos);
  CHECK(once.find("{ SECTION S0 2 % Section S0 has 2 contours\n") == 0);
}

TEST_CASE("hand-written trees obey both laws", "[printer][roundtrip]") {
  ast::File f;
  CHECK(check_laws(f).empty());
  ast::Section s;
  s.name.text = "S:0.a-b";
  ast::Contour c;
  c.name.text = "_";
  c.points.push_back({-0.0, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(), {}});
  c.points.push_back({1e300, -1e-300, 0.1 + 0.2, {}});
  ast::Adjacency a;
  a.kind = ast::AdjacencyKind::Prev;
  a.position = 1;
  a.bridges.push_back({{"X", {}}, ast::Count{0xFFFFFFFFu, {}}, ast::Count{0, {}}, {}});
  c.adjacencies.push_back(a);
  s.contours.push_back(c);
  f.sections.push_back(s);
  f.sections.push_back(s);
  check_laws(f);
}

TEST_CASE("a tree from a pass, without spans, still prints its comments", "[printer][comment]") {
  ast::File f;
  f.sections.emplace_back();
  f.sections[0].name.text = "S";
  f.comments.push_back({"added by a pass", {}, true});
  std::string out = print_sdl(f);
  CHECK(out == "{ SECTION S 0\n}\n%added by a pass\n");
  auto p = parse(out);
  CHECK(ast::equivalent(p->file, f));
}

TEST_CASE("randomly generated trees obey both laws", "[printer][roundtrip][random]") {
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    INFO("seed " << seed);
    sdl::test::RandomAst gen(seed);
    check_laws(gen.file());
  }
}

TEST_CASE("awkward doubles print and read back bit for bit", "[printer][number][random]") {
  sdl::test::RandomAst gen(2024);
  for (int i = 0; i < 20000; ++i) {
    double d = gen.awkward_double();
    ast::Contour c;
    c.name = ast::Name{"C", {}};
    c.points.push_back({d, -d, d / 3, {}});
    ast::Section s;
    s.name = ast::Name{"S", {}};
    s.contours.push_back(std::move(c));
    ast::File f;
    f.sections.push_back(std::move(s));
    std::string text = print_sdl(f);
    auto p = parse(text);
    INFO(text);
    REQUIRE(p->ok());
    REQUIRE(ast::equivalent(p->file, f));
  }
}

TEST_CASE("every shipped example and golden case obeys both laws", "[printer][roundtrip][examples]") {
  namespace fs = std::filesystem;
  std::size_t files = 0;
  for (const char* dir : {"/examples", "/tests/golden", "/fuzz/corpus"}) {
    for (const auto& e : fs::recursive_directory_iterator(std::string(SDLC_SOURCE_DIR) + dir)) {
      if (!e.is_regular_file() || e.path().extension() != ".sdl") continue;
      std::ifstream in(e.path(), std::ios::binary);
      std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      auto p = parse(text);
      if (!p->ok()) continue;  // the syntax-error cases
      INFO(e.path().string());
      check_laws(p->file);
      ++files;
    }
  }
  CHECK(files >= 20);
}
