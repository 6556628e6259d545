// Every diagnostic kind in runtime/diagnostics.def must be exercised by a
// test: its `[code]` must appear in a golden expectation or a C++ test's
// expected text, or a C++ test must name `DiagKind::Id` (tests that check the
// engine's diagnostics by kind). A new kind without a test fails here.
#include <catch2/catch.hpp>
#include <filesystem>
#include <cctype>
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
    std::string code = "[" + std::string(k.code) + "]";
    std::string id = "DiagKind::" + std::string(k.id);
    bool used = corpus.find(code) != std::string::npos;
    for (std::size_t at = corpus.find(id); !used && at != std::string::npos; at = corpus.find(id, at + 1)) {
      char next = at + id.size() < corpus.size() ? corpus[at + id.size()] : ' ';
      used = !std::isalnum(static_cast<unsigned char>(next));  // not a longer name
    }
    if (!used) untested.push_back(std::string(k.code));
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
