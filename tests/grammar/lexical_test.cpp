// The lexical rules of the language reference §1, one by one.
#include <catch2/catch.hpp>
#include <cmath>
#include <charconv>
#include <cstring>
#include <random>

#include "grammar/sdl_lexer.hpp"
#include "tests/grammar/test_support.hpp"

using sdl::test::parse;
namespace ast = sdl::ast;

namespace {
// The x coordinate of a one-point file, or the codes of its errors.
struct One {
  bool ok;
  double x;
  std::vector<std::string> codes;
};
One number(const std::string& n) {
  auto p = parse("{ SECTION S { CONTOUR C { " + n + " 0 0 } } }");
  if (!p->ok()) return {false, 0, p->codes()};
  return {true, p->file.sections.at(0).contours.at(0).points.at(0).x, {}};
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
std::string name_of(const std::string& n) {
  auto p = parse("{ SECTION " + n + " }");
  return p->ok() ? p->file.sections.at(0).name.text : "<error " + p->codes().at(0) + ">";
}
}  // namespace

TEST_CASE("white space is space, tab, CR and LF", "[lexical]") {
  auto p = parse("{\tSECTION\r\nS0\n\n  {CONTOUR\tC0\r\n{0\t0 0}}\r\n}\r\n");
  INFO(p->text());
  REQUIRE(p->ok());
  CHECK(p->file.sections[0].contours[0].points.size() == 1);
  // A form feed is not white space.
  CHECK_FALSE(parse("{ SECTION S0\f}")->ok());
}

TEST_CASE("% starts a comment that runs to the end of the line", "[lexical][comment]") {
  auto p = parse(
      "% own line\n"
      "{ SECTION S0 % after a header\n"
      "  %indented own line   \r\n"
      "  { CONTOUR C0 { 0 % inside a point\n 0 0 } }\n"
      "}%at the end");
  INFO(p->text());
  REQUIRE(p->ok());
  const auto& c = p->file.comments;
  REQUIRE(c.size() == 5);
  CHECK(c[0].text == " own line");
  CHECK(c[0].own_line);
  CHECK(c[1].text == " after a header");
  CHECK_FALSE(c[1].own_line);
  CHECK(c[2].text == "indented own line");  // trailing blanks and CR dropped
  CHECK(c[2].own_line);
  CHECK(c[3].text == " inside a point");
  CHECK_FALSE(c[3].own_line);
  CHECK(c[4].text == "at the end");
  CHECK_FALSE(c[4].own_line);
  CHECK(p->file.sections[0].contours[0].points.size() == 1);
}

TEST_CASE("braces and keywords inside comments are not tokens", "[lexical][comment]") {
  auto p = parse("{ SECTION S0 % } { SECTION S1\n}\n% { SECTION S2 }");
  REQUIRE(p->ok());
  CHECK(p->file.sections.size() == 1);
  CHECK(p->file.comments.size() == 2);
}

TEST_CASE("comments are collected even in sections with errors", "[lexical][comment]") {
  auto p = parse("{ SECTION S0 % kept\n { CONTOUR } }");
  CHECK_FALSE(p->ok());
  REQUIRE(p->file.comments.size() == 1);
  CHECK(p->file.comments[0].text == " kept");
}

TEST_CASE("keywords are upper case and case-sensitive", "[lexical][keyword]") {
  CHECK(parse("{ SECTION S0 }")->ok());
  CHECK_FALSE(parse("{ section S0 }")->ok());
  CHECK_FALSE(parse("{ Section S0 }")->ok());
  // A keyword followed by name characters is a name.
  CHECK(name_of("SECTIONS") == "SECTIONS");
  CHECK(name_of("CONTOUR1") == "CONTOUR1");
  CHECK(name_of("ADJNEXT_") == "ADJNEXT_");
  // Lower-case keywords are ordinary names.
  CHECK(name_of("section") == "section");
  CHECK(name_of("adjprev") == "adjprev");
}

TEST_CASE("names are [A-Za-z_][A-Za-z0-9_.:-]* and not a keyword", "[lexical][name]") {
  for (const char* n : {"S0", "_", "a", "Z9", "left.lung:upper-lobe_2", "x-", "a..b", "A:B:C", "_0.5"})
    CHECK(name_of(n) == n);
  CHECK(name_of("0S") == "<error syntax>");
  CHECK(name_of(".a") == "<error syntax>");
  CHECK(name_of("-a") == "<error syntax>");
  CHECK(name_of("a+b") == "<error syntax>");
  CHECK(name_of("a/b") == "<error syntax>");
  CHECK(name_of("\xC3\xA9t\xC3\xA9") == "<error syntax>");  // été: ASCII letters only
  for (const char* kw : {"SECTION", "CONTOUR", "ADJNEXT", "ADJPREV"})
    CHECK(name_of(kw) == "<error keyword-as-name>");
  // Names are case-sensitive: C0 and c0 are two contours.
  auto p = parse("{ SECTION S { CONTOUR C0 } { CONTOUR c0 } }");
  REQUIRE(p->ok());
  CHECK(p->file.sections[0].contours[0].name.text != p->file.sections[0].contours[1].name.text);
}

TEST_CASE("integers are [0-9]+ up to 2^32-1", "[lexical][integer]") {
  auto count = [](const std::string& n) {
    auto p = parse("{ SECTION S " + n + " }");
    return p->ok() ? std::to_string(p->file.sections.at(0).count->value) : "<error " + p->codes().at(0) + ">";
  };
  CHECK(count("0") == "0");
  CHECK(count("007") == "7");
  CHECK(count("4294967295") == "4294967295");
  CHECK(count("4294967296") == "<error integer-overflow>");
  CHECK(count("99999999999999999999999999999999") == "<error integer-overflow>");
  CHECK(count("2.5") == "<error syntax>");
  CHECK(count("1e3") == "<error syntax>");
  CHECK(count("-1") == "<error syntax>");
  CHECK(count("+1") == "<error syntax>");
  CHECK(count("12ab") == "<error syntax>");
  // Point indices follow the same rule.
  CHECK(parse("{ SECTION S { CONTOUR C { ADJNEXT { D 4294967295 0 } } } }")->ok());
  CHECK(parse("{ SECTION S { CONTOUR C { ADJNEXT { D 4294967296 0 } } } }")->codes() ==
        std::vector<std::string>{"integer-overflow"});
  CHECK(parse("{ SECTION S { CONTOUR C { ADJNEXT { D 1 -2 } } } }")->codes() ==
        std::vector<std::string>{"syntax"});
}

TEST_CASE("numbers: sign, digits, fraction, exponent", "[lexical][number]") {
  struct Case {
    const char* text;
    double value;
  };
  for (Case c : {Case{"-1", -1.0}, {"2.5", 2.5}, {".5", 0.5}, {"1e-3", 1e-3}, {"+4.0E2", 400.0},
                 {"0", 0.0}, {"-0", -0.0}, {"+0.0", 0.0}, {"-.5", -0.5}, {"1.", 1.0}, {"1.e2", 100.0},
                 {"007", 7.0}, {"1E+2", 100.0}, {"12345678901234567890", 12345678901234567890.0},
                 {"0.1", 0.1}, {"2.2250738585072014e-308", 2.2250738585072014e-308},
                 {"4.9406564584124654e-324", 4.9406564584124654e-324},
                 {"1.7976931348623157e308", 1.7976931348623157e308},
                 {"0.30000000000000004", 0.30000000000000004},
                 {"123456789012345678901.", 123456789012345678901.0}, {"1.e-5", 1e-5}}) {
    INFO(c.text);
    One r = number(c.text);
    REQUIRE(r.ok);
    CHECK(same_bits(r.x, c.value));
  }
}

TEST_CASE("numbers are read correctly rounded", "[lexical][number]") {
  // Halfway cases and long mantissas that naive digit accumulation gets wrong.
  CHECK(same_bits(number("9007199254740993").x, 9007199254740992.0));
  CHECK(same_bits(number("2.4703282292062328e-324").x, 5e-324));
  CHECK(same_bits(number("0.1000000000000000055511151231257827021181583404541015625").x, 0.1));
  CHECK(same_bits(number("1e23").x, 1e23));
  CHECK(same_bits(number("8.988465674311580536566680e307").x, 8.988465674311580536566680e307));
}

TEST_CASE("a value below the double range reads as zero", "[lexical][number]") {
  CHECK(same_bits(number("1e-400").x, 0.0));
  CHECK(same_bits(number("-1e-400").x, -0.0));
  CHECK(same_bits(number("0.000001e-320").x, 0.0));
}

TEST_CASE("malformed and non-finite numbers are errors", "[lexical][number]") {
  for (const char* bad : {"nan", "NaN", "-nan", "inf", "-inf", "+INF", "Infinity", "nan(0x7)", "1e999",
                          "-1e400", "1.e400", "1.2.3", "1e", "1e+", "--1", "+-1", "1..2", ".", "-", "+", "-.", "1x",
                          "0x10", "1,5", "1e5.5", "1_000"}) {
    INFO(bad);
    One r = number(bad);
    CHECK_FALSE(r.ok);
    CHECK(r.codes == std::vector<std::string>{"invalid-number"});
  }
  // Words that do not start like a number are "expected a number".
  for (const char* other : {"x0", "e5", "E", "_1", "n"}) {
    INFO(other);
    CHECK(number(other).codes == std::vector<std::string>{"syntax"});
  }
}

TEST_CASE("a byte-order mark at the start is skipped", "[lexical][bom]") {
  auto p = parse("\xEF\xBB\xBF{ SECTION S0 }");
  REQUIRE(p->ok());
  CHECK(p->file.sections.size() == 1);
  CHECK(p->file.sections[0].span.begin == 3);
  // A comment right after the mark is on its own line.
  auto q = parse("\xEF\xBB\xBF% hi\n");
  REQUIRE(q->file.comments.size() == 1);
  CHECK(q->file.comments[0].own_line);
  // Anywhere else it is a stray character.
  CHECK_FALSE(parse("{ SECTION S0 } \xEF\xBB\xBF")->ok());
}

TEST_CASE("columns count UTF-8 characters, not bytes", "[lexical][diagnostic]") {
  auto p = parse("% \xC3\xA9\xC3\xA9\n{ SECTION S0 }\n\xC3\xA9\xC3\xA9 x");
  REQUIRE(p->diags.diagnostics().size() == 1);
  CHECK(p->text(false) == "t.sdl:3:1: error: expected '{ SECTION', found '\xC3\xA9\xC3\xA9' [syntax]\n");
}

TEST_CASE("the number fast path agrees with from_chars", "[lexical][number][random]") {
  // The fast path must round exactly as the general path does.
  std::mt19937_64 rng(7);
  auto digit = [&] { return static_cast<char>('0' + rng() % 10); };
  for (int i = 0; i < 200000; ++i) {
    std::string s;
    if (rng() % 2) s += '-';
    int n = 1 + static_cast<int>(rng() % 20);
    int point = static_cast<int>(rng() % (n + 1));
    for (int k = 0; k < n; ++k) {
      if (k == point) s += '.';
      s += digit();
    }
    if (rng() % 3 == 0) {
      s += 'e';
      s += std::to_string(static_cast<int>(rng() % 70) - 35);
    }
    INFO(s);
    auto r = sdl::grammar::lex::scan_number(s.data(), s.data() + s.size());
    REQUIRE(r.status == sdl::grammar::lex::ScanStatus::Ok);
    REQUIRE(r.end == s.data() + s.size());
    double expected = 0;
    std::from_chars(s.data(), s.data() + s.size(), expected);
    REQUIRE(same_bits(r.value, expected));
    // With text after it (as in a file), digit runs are read a word at a time.
    const std::string padded = s + " } { 1 2 3 }\n";
    auto q = sdl::grammar::lex::scan_number(padded.data(), padded.data() + padded.size());
    REQUIRE(q.status == sdl::grammar::lex::ScanStatus::Ok);
    REQUIRE(q.end == padded.data() + s.size());
    REQUIRE(same_bits(q.value, expected));
  }
}

TEST_CASE("numbers read the same at the end of the text and before more of it", "[lexical][number][random]") {
  // Word-at-a-time reads apply only with eight bytes to spare: status, end
  // and value must not depend on that, for numbers and near-numbers alike.
  std::mt19937_64 rng(11);
  const std::string alphabet = "0123456789000.-+eE_x}{% \n";
  for (int i = 0; i < 200000; ++i) {
    std::string s;
    const int n = 1 + static_cast<int>(rng() % 20);
    for (int k = 0; k < n; ++k) s += alphabet[rng() % alphabet.size()];
    INFO(s);
    const auto r = sdl::grammar::lex::scan_number(s.data(), s.data() + s.size());
    for (const std::string tail : {"        ", " }        ", "}{%\n\n\n\n\n\n\n\n"}) {
      const std::string padded = s + tail;  // a boundary first: the token stays s's
      const auto q = sdl::grammar::lex::scan_number(padded.data(), padded.data() + padded.size());
      REQUIRE(static_cast<int>(q.status) == static_cast<int>(r.status));
      if (r.status == sdl::grammar::lex::ScanStatus::None) continue;
      REQUIRE(q.end - padded.data() == r.end - s.data());
      if (r.status == sdl::grammar::lex::ScanStatus::Ok) REQUIRE(same_bits(q.value, r.value));
    }
  }
}
