#include "runtime/source.hpp"

#include <catch2/catch.hpp>
#include <thread>
#include <vector>

using sdl::SourceFile;

TEST_CASE("line and column are found when first asked, from any thread", "[source]") {
  const SourceFile f("t.sdl", "ab\n\xC3\xA9x\r\nlast");
  std::vector<std::thread> pool;
  std::vector<sdl::LineCol> at(4);
  for (int t = 0; t < 4; ++t) pool.emplace_back([&, t] { at[t] = f.line_col(6); });
  for (auto& th : pool) th.join();
  for (const auto& lc : at) {
    CHECK(lc.line == 2);
    CHECK(lc.column == 3);  // é is one character
  }
  CHECK(f.line_count() == 3);
  CHECK(f.line_text(2) == "\xC3\xA9x");
  CHECK(f.line_text(3) == "last");
}

TEST_CASE("a copied or reassigned source indexes its own text", "[source]") {
  SourceFile a("a.sdl", "one\ntwo\n");
  CHECK(a.line_col(5).line == 2);
  SourceFile b = a;
  CHECK(b.line_col(5).line == 2);
  CHECK(b.line_text(2) == "two");
  b = SourceFile("c.sdl", "x\ny\nz\nw");
  CHECK(b.line_count() == 4);
  CHECK(b.line_text(4) == "w");
  CHECK(a.line_count() == 3);
}
