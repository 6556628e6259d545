// Every diagnostic kind in runtime/diagnostics.def must be exercised by a
// test: its `[code]` must appear in a golden expectation or in an assertion
// of a C++ test. A new kind without a test fails here.
#include <catch2/catch.hpp>
#include <filesystem>
#include <set>

#include "runtime/diagnostics.hpp"
#include "tests/support.hpp"

using namespace sdl;
namespace fs = std::filesystem;

TEST_CASE("every diagnostic kind is exercised by some test", "[diagnostics]") {
  std::string corpus;
  for (const auto& e : fs::recursive_directory_iterator(std::string(SDLC_SOURCE_DIR) + "/tests")) {
    if (!e.is_regular_file()) continue;
    auto ext = e.path().extension().string();
    auto name = e.path().filename().string();
    if (ext == ".expected" || (ext == ".cpp" && name != "diagnostic_coverage_test.cpp")) corpus += test::read_file(e.path().string());
  }
  std::vector<std::string> untested;
  for (const auto& k : all_diag_kinds()) {
    std::string needle = "[" + std::string(k.code) + "]";
    if (corpus.find(needle) == std::string::npos) untested.push_back(std::string(k.code));
  }
  INFO("kinds exercised by no test: " << [&] {
    std::string s;
    for (auto& u : untested) s += u + " ";
    return s;
  }());
  CHECK(untested.empty());
}

TEST_CASE("diagnostic codes are unique and well-formed", "[diagnostics]") {
  std::set<std::string_view> codes;
  for (const auto& k : all_diag_kinds()) {
    CHECK(codes.insert(k.code).second);
    CHECK(diag_kind_from_code(k.code) == k.kind);
    for (char c : k.code) CHECK(((c >= 'a' && c <= 'z') || c == '-'));
  }
}
