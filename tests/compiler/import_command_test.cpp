#include <catch2/catch.hpp>
#include <sstream>

#include "compiler/import/import.hpp"
#include "import_test_helpers.hpp"
#include "tests/support_realdata.hpp"

using namespace sdl;
using namespace sdl::import_test;
namespace fs = std::filesystem;

namespace {

// Under ../shared/realdata.
const std::string kBunnyRel = "bezier_bunny/bezier_bunny.ser";
const std::string kJserRel = "class_series.jser";

// Stands in for print_sdl, which lives on another branch.
std::string fake_print(const ast::File& f) {
  std::string s;
  for (const auto& sec : f.sections) s += fmt::format("SECTION {} {}\n", sec.name.text, sec.contours.size());
  return s;
}

struct Run {
  int status;
  std::string out, err;
};

Run run(std::vector<std::string> args) {
  std::istringstream in;
  std::ostringstream out, err;
  int st = run_import_command(std::move(args), in, out, err, fake_print);
  return {st, out.str(), err.str()};
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::size_t files_in(const fs::path& dir) {
  std::size_t n = 0;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator(); ++it)
    if (it->is_regular_file()) ++n;
  return n;
}

const char* kCsv = "x,y,z,contour_id\n0,0,0,a\n1,0,0,a\n1,1,0,a\n0,0,1,a\n1,0,1,a\n1,1,1,a\n";

}  // namespace

TEST_CASE("sdlc import --list says what a file holds", "[import][command][realdata]") {
  const auto bunny = test::realdata(kBunnyRel), jser = test::realdata(kJserRel);
  if (!bunny || !jser) return;
  auto r = run({*bunny, "--list"});
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(r.out.find("1 structure\n") != std::string::npos);
  CHECK(r.out.find("BezierBunny") != std::string::npos);
  CHECK(r.out.find("41        46") != std::string::npos);
  auto j = run({*jser, "--list"});
  CHECK(j.status == 0);
  CHECK(j.out.find("d03 ") != std::string::npos);
  CHECK(j.out.find("182") != std::string::npos);
  CHECK(j.err.find("warning:") != std::string::npos);  // the accidental short traces
}

TEST_CASE("sdlc import writes one file per structure", "[import][command][realdata]") {
  const auto jser = test::realdata(kJserRel);
  if (!jser) return;
  TempDir dir;
  SECTION("into a folder") {
    auto r = run({*jser, "-o", (dir.path / "out/").string()});
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(r.out.empty());
    CHECK(files_in(dir.path) == 8);  // d03, 3 spines, 3 protrusions, Test1DenShaft
    std::string d03 = slurp(dir / "out/d03.sdl");
    CHECK(d03.rfind("% imported by sdlc from class_series.jser", 0) == 0);
    CHECK(d03.find("% 182 sections") != std::string::npos);
    CHECK(d03.find("SECTION s0003 1\n") != std::string::npos);
  }
  SECTION("by a pattern") {
    auto r = run({*jser, "-o", (dir.path / "cell-{}.sdl").string(), "--format=pyreconstruct"});
    REQUIRE(r.status == 0);
    CHECK(fs::exists(dir / "cell-d03sp12.sdl"));
  }
  SECTION("one structure to standard output") {
    auto r = run({*jser, "--object", "d03p13"});
    REQUIRE(r.status == 0);
    CHECK(r.out.find("% object 'd03p13'") != std::string::npos);
    CHECK(r.out.find("SECTION s0048 1") != std::string::npos);
  }
}

TEST_CASE("sdlc import writes one structure to a file", "[import][command]") {
  TempDir dir;
  auto csv = dir.file("c.csv", kCsv);
  auto r = run({csv, "-o", dir / "c.sdl"});
  REQUIRE(r.status == 0);
  CHECK(slurp(dir / "c.sdl").find("SECTION z1 1\n") != std::string::npos);
}

TEST_CASE("sdlc import writes nothing on error", "[import][command]") {
  TempDir dir;
  SECTION("a malformed file") {
    auto csv = dir.file("c.csv", "x,y,z,contour_id\n0,0,0\n");
    auto r = run({csv, "-o", (dir.path / "out/").string()});
    CHECK(r.status == 1);
    CHECK(r.err.find("c.csv: line 2: expected 4 fields, found 3 [import-error]") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out"));
  }
  SECTION("bad command lines") {
    CHECK(run({}).status == 2);
    CHECK(run({"series.ser", "--format=pdf"}).status == 2);
    CHECK(run({"series.ser", "--roi", "a", "--object", "b"}).status == 2);
    CHECK(run({"--help"}).status == 0);
  }
}

TEST_CASE("sdlc import writes nothing on error: real series", "[import][command][realdata]") {
  const auto bunny = test::realdata(kBunnyRel), jser = test::realdata(kJserRel);
  if (!bunny || !jser) return;
  TempDir dir;
  SECTION("one file for many structures") {
    auto r = run({*jser, "-o", dir / "all.sdl"});
    CHECK(r.status == 1);
    CHECK(r.err.find("holds 8 structures") != std::string::npos);
    CHECK(files_in(dir.path) == 0);
  }
  SECTION("a write that fails halfway leaves no file") {
    fs::create_directories(dir.path / "d03");  // the other objects' folders do not exist
    auto r = run({*jser, "-o", (dir.path / "{}/x.sdl").string()});
    CHECK(r.status == 1);
    CHECK(r.err.find("cannot write") != std::string::npos);
    CHECK(files_in(dir.path) == 0);
  }
  SECTION("an unknown selection") {
    auto r = run({*bunny, "--object", "Carrot"});
    CHECK(r.status == 1);
    CHECK(r.err.find("no object named 'Carrot'; the file holds") != std::string::npos);
  }
}
