#include "runtime/source.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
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

namespace {
struct TempFile {
  std::filesystem::path path = std::filesystem::temp_directory_path() /
                               ("sdlc-source-" + std::to_string(std::random_device{}()) + ".sdl");
  explicit TempFile(const std::string& text) { std::ofstream(path, std::ios::binary) << text; }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
};
}  // namespace

TEST_CASE("a released text is read back from its file when a location is asked for", "[source]") {
  const std::string text = "one\ntw\xC3\xA9o\nthree";
  TempFile file(text);
  auto stamp = SourceFile::stamp(file.path.string());
  REQUIRE(stamp);
  SourceFile f("t.sdl", text);
  f.read_from(*stamp);
  CHECK(f.line_col(8).column == 4);
  f.release_text();
  CHECK(f.text_released());
  CHECK(f.line_col(8).line == 2);
  CHECK(f.line_col(8).column == 4);  // é is one character
  CHECK(f.line_text(2) == "tw\xC3\xA9o");
  CHECK(!f.text_released());
  f.release_text();
  CHECK(f.text() == text);
}

TEST_CASE("a text from no file, or not all of it, is kept", "[source]") {
  SourceFile piped("<stdin>", "a\nb");
  piped.release_text();
  CHECK(!piped.text_released());
  CHECK(piped.line_text(2) == "b");
  TempFile file("a\nb\nc");
  SourceFile part("t.sdl", "a\nb");  // what was read is not the file as stamped
  part.read_from(*SourceFile::stamp(file.path.string()));
  part.release_text();
  CHECK(!part.text_released());
  CHECK(!SourceFile::stamp(file.path.parent_path().string()));  // a folder is no regular file
}

TEST_CASE("a released text whose file changed gives no line, column or source line", "[source]") {
  TempFile file("a\nb\nc");
  SourceFile f("t.sdl", "a\nb\nc");
  f.read_from(*SourceFile::stamp(file.path.string()));
  f.release_text();
  std::ofstream(file.path, std::ios::binary) << "a\nB\nc\nd";
  CHECK(f.line_col(2).line == 0);
  CHECK(f.line_text(2).empty());
}

namespace {
// Lines of `lines` numbered rows: a file of a few MiB whose size is not a
// whole number of pages unless padded to one.
std::string numbered_text(std::size_t lines) {
  std::string t;
  for (std::size_t i = 0; i < lines; ++i) t += "{ " + std::to_string(i) + " 0.5 -2 }\n";
  return t;
}
}  // namespace

TEST_CASE("a large file is mapped, reads as written, and is released and read back like a read one", "[source]") {
  std::string text = numbered_text(150000);
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  if (text.size() % page == 0) text += "\n";
  REQUIRE(text.size() >= sdl::MappedText::kMinSize);
  TempFile file(text);
  auto stamp = SourceFile::stamp(file.path.string());
  REQUIRE(stamp);
  std::shared_ptr<const sdl::MappedText> mapped = sdl::MappedText::map(file.path.string(), stamp->size);
  REQUIRE(mapped);
  CHECK(mapped->view() == text);
  CHECK(mapped->view().data()[text.size()] == '\0');  // the NUL a std::string has
  SourceFile f("t.sdl", mapped);
  f.read_from(*stamp);
  SourceFile copy = f;  // shares the mapping
  mapped.reset();
  CHECK(f.line_text(100001) == "{ 100000 0.5 -2 }");
  CHECK(f.line_col(static_cast<std::uint32_t>(text.find("{ 7 "))).line == 8);
  f.release_text();
  CHECK(f.text_released());
  CHECK(copy.text() == text);
  CHECK(f.text() == text);  // read back from the file
  CHECK(!f.text_released());
}

TEST_CASE("small files, and files a whole number of pages long, are read, not mapped", "[source]") {
  TempFile small("{ 1 2 3 }\n");
  CHECK(!sdl::MappedText::map(small.path.string(), 10));
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  const std::size_t whole = (sdl::MappedText::kMinSize / page + 1) * page;
  TempFile paged(std::string(whole, ' '));
  CHECK(!sdl::MappedText::map(paged.path.string(), whole));  // no byte after the end to be the NUL
  TempFile grown(std::string(whole + 1, ' '));
  CHECK(!sdl::MappedText::map(grown.path.string(), whole - 1));  // not the size stat() said
  CHECK(sdl::MappedText::map(grown.path.string(), whole + 1));
}

TEST_CASE("a mapped file cut short while it is read ends the process with a diagnostic, not a crash", "[source]") {
  std::string text = numbered_text(150000);
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  if (text.size() % page == 0) text += "\n";
  TempFile file(text);
  int err[2];
  REQUIRE(::pipe(err) == 0);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    ::dup2(err[1], STDERR_FILENO);
    auto mapped = sdl::MappedText::map(file.path.string(), text.size());
    if (!mapped) ::_exit(3);
    std::filesystem::resize_file(file.path, 100);
    std::size_t sum = 0;
    for (char c : mapped->view()) sum += static_cast<unsigned char>(c);  // SIGBUS past the first page
    ::_exit(sum > 0 ? 4 : 5);
  }
  ::close(err[1]);
  std::string said;
  char buf[512];
  for (ssize_t got; (got = ::read(err[0], buf, sizeof buf)) > 0;) said.append(buf, static_cast<std::size_t>(got));
  ::close(err[0]);
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 1);
  CHECK(said.find("sdlc: error: '" + file.path.string() + "' was cut short") == 0);
  CHECK(said.find("[io-error]") != std::string::npos);
}

TEST_CASE("locations asked for in any order, before the whole text is indexed, are those a scan finds", "[source]") {
  // Over 1 MB, so that the index is built in several steps; each step
  // scans only as far as the location asked for.
  std::mt19937 rng(5);
  std::string text;
  std::vector<std::uint32_t> line_of;        // per byte
  std::vector<std::uint32_t> starts{0, 0};  // per line, from 1
  std::uint32_t line = 1;
  while (text.size() < (1u << 20) + 12345) {
    const int length = static_cast<int>(rng() % 60);
    for (int c = 0; c < length; ++c) text += static_cast<char>('a' + c % 26), line_of.push_back(line);
    text += '\n', line_of.push_back(line++);
    starts.push_back(static_cast<std::uint32_t>(text.size()));
  }
  const SourceFile f("t.sdl", text);
  std::vector<std::uint32_t> asked;
  for (int k = 0; k < 2000; ++k) asked.push_back(static_cast<std::uint32_t>(rng() % text.size()));
  std::sort(asked.begin(), asked.begin() + 1000);  // in file order, then at random
  for (std::uint32_t at : asked) {
    INFO("offset " << at);
    const std::uint32_t l = line_of[at];
    REQUIRE(f.line_col(at).line == l);
    CHECK(f.line_col(at).column == at - starts[l] + 1);
    CHECK(f.line_text(l) == text.substr(starts[l], starts[l + 1] - 1 - starts[l]));
  }
  CHECK(f.line_count() == line);  // the text ends in a newline: an empty last line
  CHECK(f.line_text(line).empty());
  CHECK(f.line_text(line + 1).empty());
}

TEST_CASE("lines far past the index's stride, in the text and read back, are those a scan finds", "[source]") {
  // Lines of 0 to 40 characters, some CRLF, some with a two-byte character,
  // over several strides of the sparse index, and no newline at the end.
  std::mt19937 rng(11);
  std::string text;
  std::vector<std::uint32_t> starts{0};
  for (int line = 0; line < 1000; ++line) {
    const int length = static_cast<int>(rng() % 41);
    for (int c = 0; c < length; ++c) text += rng() % 9 == 0 ? std::string("\xC3\xA9") : std::string(1, 'a' + c % 26);
    if (line == 999) break;
    text += rng() % 4 == 0 ? "\r\n" : "\n";
    starts.push_back(static_cast<std::uint32_t>(text.size()));
  }
  TempFile file(text);
  SourceFile f("t.sdl", text);
  f.read_from(*SourceFile::stamp(file.path.string()));
  auto check_all = [&] {
    REQUIRE(f.line_count() == starts.size());
    for (std::uint32_t l = 0; l < starts.size(); ++l) {
      const std::uint32_t end = l + 1 < starts.size() ? starts[l + 1] - 1 : static_cast<std::uint32_t>(text.size());
      std::string expected = text.substr(starts[l], end - starts[l]);
      if (!expected.empty() && expected.back() == '\r') expected.pop_back();
      CHECK(f.line_text(l + 1) == expected);
      for (std::uint32_t at = starts[l]; at <= end; at += 7) {
        const auto lc = f.line_col(at);
        CHECK(lc.line == l + 1);
        std::uint32_t column = 1;
        for (std::uint32_t i = starts[l]; i < at; ++i) column += (static_cast<unsigned char>(text[i]) & 0xC0) != 0x80;
        CHECK(lc.column == column);
      }
    }
    CHECK(f.line_text(static_cast<std::uint32_t>(starts.size()) + 1).empty());
  };
  check_all();
  f.release_text();
  REQUIRE(f.text_released());
  check_all();  // read back from the file
  CHECK(f.text() == text);
  SourceFile copy = f;
  f = SourceFile("x.sdl", "x");
  CHECK(copy.text() == text);
  CHECK(copy.line_text(1000) == text.substr(starts.back()));
  CHECK(f.line_text(1) == "x");
}

TEST_CASE("a large released text whose file was rewritten is not mapped back", "[source]") {
  std::string text = numbered_text(150000);
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  if (text.size() % page == 0) text += "\n";
  TempFile file(text);
  SourceFile f("t.sdl", text);
  f.read_from(*SourceFile::stamp(file.path.string()));
  f.release_text();
  REQUIRE(f.text_released());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a later modification time
  std::string other = text;
  other[3] = '9';  // same size, other text
  std::ofstream(file.path, std::ios::binary | std::ios::trunc) << other;
  CHECK(f.line_col(5).line == 0);
  CHECK(f.line_text(1).empty());
}
