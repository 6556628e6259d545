// Syntax errors (language reference §5): each message in the user's words,
// with its position, and recovery so that one run reports every error.
#include <catch2/catch.hpp>

#include "tests/grammar/test_support.hpp"

using sdl::test::parse;
using Strings = std::vector<std::string>;

TEST_CASE("an unclosed contour names it and where it was opened", "[errors][unclosed]") {
  auto p = parse(
      "{ SECTION S0 2\n"
      "    { CONTOUR C0 3\n"
      "      { 0 0 0 } { 1 0 0 } { 0 1 0 }\n"
      "    { CONTOUR C1 3\n"
      "      { 0 0 1 } { 1 0 1 } { 0 1 1 }\n"
      "    }\n"
      "}\n");
  CHECK(p->text() ==
        "t.sdl:4:5: error: expected '}' to close CONTOUR C0 opened at 2:5 [unclosed-block]\n"
        "    { CONTOUR C1 3\n"
        "    ^\n"
        "t.sdl:2:5: note: CONTOUR C0 opened here\n"
        "    { CONTOUR C0 3\n"
        "    ^\n");
  CHECK(p->file.sections.empty());
}

TEST_CASE("a block still open at the end of the file", "[errors][unclosed]") {
  auto p = parse("{ SECTION S0\n  { CONTOUR C0 { 0 0 0 }");
  CHECK(p->text() ==
        "t.sdl:2:25: error: expected '}' to close CONTOUR C0 opened at 2:3 [unclosed-block]\n"
        "  { CONTOUR C0 { 0 0 0 }\n"
        "                        ^\n"
        "t.sdl:2:3: note: CONTOUR C0 opened here\n"
        "  { CONTOUR C0 { 0 0 0 }\n"
        "  ^\n");
  CHECK(parse("{ SECTION S0 { CONTOUR C0 }")->messages() ==
        Strings{"expected '}' to close SECTION S0 opened at 1:1"});
  CHECK(parse("{ SECTION S0 { CONTOUR C0 { ADJPREV { C1 }")->messages() ==
        Strings{"expected '}' to close ADJPREV opened at 1:27"});
}

TEST_CASE("a new section inside a section closes nothing", "[errors][unclosed]") {
  auto p = parse("{ SECTION S0 { CONTOUR C0 }\n{ SECTION S1 }\n");
  CHECK(p->messages() == Strings{"expected '}' to close SECTION S0 opened at 1:1"});
  CHECK(p->codes() == Strings{"unclosed-block"});
  // Parsing resumed at S1.
  REQUIRE(p->file.sections.size() == 1);
  CHECK(p->file.sections[0].name.text == "S1");
}

TEST_CASE("expected a number", "[errors]") {
  auto p = parse("{ SECTION S0\n  { CONTOUR C0 { x0 0 0 } }\n}");
  CHECK(p->text() ==
        "t.sdl:2:18: error: expected a number, found 'x0' [syntax]\n"
        "  { CONTOUR C0 { x0 0 0 } }\n"
        "                 ^~\n");
  CHECK(parse("{ SECTION S0 { CONTOUR C0 { 1 2 } } }")->messages() ==
        Strings{"expected a number, found '}'"});
  CHECK(parse("{ SECTION S0 { CONTOUR C0 { 1 2 3 4 } } }")->messages() ==
        Strings{"expected '}' after the three coordinates of a point, found '4'"});
}

TEST_CASE("expected a name", "[errors][name]") {
  auto p = parse("{ SECTION S0 { CONTOUR { 0 0 0 } } }");
  CHECK(p->text() ==
        "t.sdl:1:24: error: expected a name after CONTOUR, found '{' [syntax]\n"
        "{ SECTION S0 { CONTOUR { 0 0 0 } } }\n"
        "                       ^\n");
  CHECK(parse("{ SECTION }")->messages() == Strings{"expected a name after SECTION, found '}'"});
  CHECK(parse("{ SECTION 12 }")->messages() == Strings{"expected a name after SECTION, found '12'"});
  CHECK(parse("{ SECTION S0 { CONTOUR C+1 } }")->messages() ==
        Strings{"invalid character '+' in name 'C+1'"});
}

TEST_CASE("a keyword where a name belongs", "[errors][name]") {
  auto p = parse("{ SECTION CONTOUR }");
  CHECK(p->text() ==
        "t.sdl:1:11: error: expected a name after SECTION, found keyword 'CONTOUR' [keyword-as-name]\n"
        "{ SECTION CONTOUR }\n"
        "          ^~~~~~~\n");
  CHECK(parse("{ SECTION S { CONTOUR ADJNEXT } }")->codes() == Strings{"keyword-as-name"});
}

TEST_CASE("invalid numbers", "[errors][number]") {
  CHECK(parse("{ SECTION S { CONTOUR C { nan 0 0 } } }")->messages() ==
        Strings{"'nan' is not a number in SDL; coordinates must be finite"});
  CHECK(parse("{ SECTION S { CONTOUR C { 0 -inf 0 } } }")->messages() ==
        Strings{"'-inf' is not a number in SDL; coordinates must be finite"});
  CHECK(parse("{ SECTION S { CONTOUR C { 0 0 1e400 } } }")->messages() ==
        Strings{"number '1e400' is too large for a double"});
  auto p = parse("{ SECTION S { CONTOUR C { 1.2.3 0 0 } } }");
  CHECK(p->text() ==
        "t.sdl:1:27: error: malformed number '1.2.3' [invalid-number]\n"
        "{ SECTION S { CONTOUR C { 1.2.3 0 0 } } }\n"
        "                          ^~~~~\n");
}

TEST_CASE("counts and indices that do not fit in 32 bits", "[errors][limits]") {
  auto p = parse("{ SECTION S 4294967296 }");
  CHECK(p->text() ==
        "t.sdl:1:13: error: count '4294967296' is too large (the largest is 4294967295) [integer-overflow]\n"
        "{ SECTION S 4294967296 }\n"
        "            ^~~~~~~~~~\n");
  CHECK(parse("{ SECTION S { CONTOUR C { ADJNEXT { D 1 99999999999 } } } }")->messages() ==
        Strings{"point index '99999999999' is too large (the largest is 4294967295)"});
  CHECK(parse("{ SECTION S { CONTOUR C 1.5 } }")->messages() ==
        Strings{"expected a count (a whole number), found '1.5'"});
}

TEST_CASE("adjacency and bridge errors", "[errors][adjacency]") {
  CHECK(parse("{ SECTION S { CONTOUR C { ADJNEXT } } }")->messages() ==
        Strings{"expected a bridge such as '{ C1 7 8 }', found '}'"});
  CHECK(parse("{ SECTION S { CONTOUR C { ADJNEXT { C1 7 } } } }")->messages() ==
        Strings{"expected a second point index (a bridge gives both points or none), found '}'"});
  CHECK(parse("{ SECTION S { CONTOUR C { ADJNEXT { C1 7 8 9 } } } }")->messages() ==
        Strings{"expected '}' to end the bridge, found '9'"});
  CHECK(parse("{ SECTION S { CONTOUR C { ADJNEXT { C1 7 8 } x } } }")->messages() ==
        Strings{"expected a bridge or '}' in ADJNEXT, found 'x'"});
  // A point after the bridges: the adjacency's '}' is what is missing.
  auto p = parse("{ SECTION S { CONTOUR C\n  { ADJPREV { C1 7 8 }\n  { 0 0 0 } } } }");
  CHECK(p->codes() == Strings{"unclosed-block"});
  CHECK(p->messages() == Strings{"expected '}' to close ADJPREV opened at 2:3"});
}

TEST_CASE("what does not belong in a block", "[errors]") {
  CHECK(parse("{ SECTION S0 { 0 0 0 } }")->messages() == Strings{"expected CONTOUR after '{', found '0'"});
  CHECK(parse("{ SECTION S0 junk }")->messages() ==
        Strings{"expected '{ CONTOUR' or '}' in SECTION S0, found 'junk'"});
  CHECK(parse("{ SECTION S0 { CONTOUR C0 0 0 0 } }")->messages() ==
        Strings{"expected a point '{ x y z }', an adjacency or '}' in CONTOUR C0, found '0'"});
  CHECK(parse("{ SECTION S0 { CONTOUR C0 { CONTOUR C1 } } }")->codes() == Strings{"unclosed-block"});
}

TEST_CASE("text outside sections", "[errors]") {
  auto p = parse("{ SECTION S0 }\n}\n");
  CHECK(p->text() ==
        "t.sdl:2:1: error: unmatched '}' [syntax]\n"
        "}\n"
        "^\n");
  CHECK(p->file.sections.size() == 1);
  CHECK(parse("{ SECTION S0 } trailing words")->messages() ==
        Strings{"expected '{ SECTION', found 'trailing'"});
  CHECK(parse("{ CONTOUR C0 }")->messages() == Strings{"expected SECTION after '{', found 'CONTOUR'"});
  CHECK(parse("SECTION S0 }")->messages() == Strings{"expected '{ SECTION', found 'SECTION'"});
  CHECK(parse("{")->messages() == Strings{"expected SECTION after '{', found end of file"});
}

TEST_CASE("long and binary tokens are shown shortened and escaped", "[errors]") {
  CHECK(parse("{ SECTION S { CONTOUR C { " + std::string(100, 'x') + " 0 0 } } }")->messages() ==
        Strings{"expected a number, found '" + std::string(32, 'x') + "...'"});
  CHECK(parse(std::string("\x01\x7f", 2))->messages() == Strings{"expected '{ SECTION', found '\\x01\\x7f'"});
  CHECK(parse(std::string("a\0b", 3))->messages() == Strings{"expected '{ SECTION', found 'a\\x00b'"});
}

TEST_CASE("recovery reports every broken section and keeps the good ones", "[errors][recovery]") {
  auto p = parse(
      "{ SECTION S0 { CONTOUR C0 { 0 0 0 } } }\n"    // good
      "{ SECTION S1 { CONTOUR C0 { x 0 0 } } }\n"    // bad number
      "{ SECTION S2 { CONTOUR C0 { 0 0 0 } } }\n"    // good
      "{ SECTION S3 { CONTOUR { 0 0 0 } } }\n"       // missing name
      "% { SECTION S4 } inside a comment is not a place to resume\n"
      "{ SECTION S5 { CONTOUR C0 { nan 0 0 }\n"      // non-finite, unclosed
      "{ SECTION S6 { CONTOUR C0\n"                  // unclosed contour
      "{ SECTION S7 }\n"                             // good
      "stray\n");                                     // not a section
  CHECK(p->text(false) ==
        "t.sdl:2:29: error: expected a number, found 'x' [syntax]\n"
        "t.sdl:4:24: error: expected a name after CONTOUR, found '{' [syntax]\n"
        "t.sdl:6:29: error: 'nan' is not a number in SDL; coordinates must be finite [invalid-number]\n"
        "t.sdl:8:1: error: expected '}' to close CONTOUR C0 opened at 7:14 [unclosed-block]\n"
        "t.sdl:7:14: note: CONTOUR C0 opened here\n"
        "t.sdl:9:1: error: expected '{ SECTION', found 'stray' [syntax]\n");
  std::vector<std::string> names;
  for (const auto& s : p->file.sections) names.push_back(s.name.text);
  CHECK(names == Strings{"S0", "S2", "S7"});
}

TEST_CASE("recovery stops at the error limit", "[errors][recovery]") {
  std::string text;
  for (int i = 0; i < 50; ++i) text += "{ SECTION S" + std::to_string(i) + " { CONTOUR } }\n";
  sdl::DiagnosticOptions options;
  options.error_limit = 5;
  auto p = parse(text, "t.sdl", options);
  CHECK(p->diags.error_count() == 5);
  CHECK(p->diags.limit_reached());
  CHECK(p->codes().back() == "too-many-errors");
}

TEST_CASE("deep or odd input never breaks the parser", "[errors][robust]") {
  // Unbalanced braces in bulk: iteration, not recursion, between sections.
  CHECK_FALSE(parse(std::string(100000, '{'))->ok());
  CHECK_FALSE(parse(std::string(100000, '}'))->ok());
  std::string nested;
  for (int i = 0; i < 10000; ++i) nested += "{ SECTION S { CONTOUR C ";
  CHECK_FALSE(parse(nested)->ok());
  CHECK_FALSE(parse("{ SECTION S { CONTOUR C { 1 ")->ok());
  CHECK_FALSE(parse("{ SECTION S { CONTOUR C { ADJNEXT { C1 7")->ok());
  CHECK_FALSE(parse("{ SECTION S %")->ok());
  CHECK(parse("%")->ok());
}
