#include <catch2/catch.hpp>

#include "compiler/import/import.hpp"
#include "import_test_helpers.hpp"
#include "tests/support_realdata.hpp"

using namespace sdl;
using namespace sdl::import_test;

namespace {

const std::string kJser = "class_series.jser";  // under ../shared/realdata

std::string series(const std::string& sections, const std::string& extra = "") {
  return R"({"t.ser": {"sections": {"1": "t.1", "2": "t.2"}, "alignment": "default")" + extra + "},\n" + sections + "}";
}

std::string sec(const std::string& contours, const std::string& tform = "[1, 0, 0, 0, 1, 0]",
                const std::string& thickness = "0.05") {
  return R"({"thickness": )" + thickness + R"(, "tforms": {"default": )" + tform + R"(}, "contours": {)" + contours +
         "}}";
}

std::string trace(const std::string& x, const std::string& y, const std::string& closed = "true") {
  return R"({"x": [)" + x + R"(], "y": [)" + y + R"(], "closed": )" + closed + R"(, "negative": false})";
}

}  // namespace

TEST_CASE("the real PyReconstruct series: d03 on 182 sections", "[import][pyreconstruct][realdata]") {
  const auto jser = test::realdata(kJser);
  if (!jser) return;
  DiagnosticEngine diags;
  auto out = import_contours(*jser, ImportFormat::Auto, {}, diags);
  INFO(messages(diags));
  REQUIRE(out);
  CHECK_FALSE(diags.has_errors());
  const auto* d03 = find(*out, "d03");
  REQUIRE(d03);
  CHECK(d03->sections == 182);
  CHECK(d03->units == "um");
  CHECK(d03->file.sections.front().name.text == "s0003");
  CHECK(d03->file.sections.back().name.text == "s0184");
  // The accidental 1-2 point traces (sections 44, 94, 105, 141, 179) are warned about, one by one.
  CHECK(has_message(diags, DiagKind::ImportSkipped, "section 105 ('ZGBJYStudentv2.105'): trace"));
  CHECK(has_message(diags, DiagKind::ImportSkipped, "section 44 ('ZGBJYStudentv2.44'): trace"));
  for (const char* name : {"d03sp12", "d03sp13", "d03sp14", "d03p12", "d03p13", "d03p14"}) {
    const auto* s = find(*out, name);
    REQUIRE(s);
    CHECK(s->sections >= 3);
  }
  // d03sp12 splits: some section holds two of its traces.
  const auto* sp12 = find(*out, "d03sp12");
  CHECK(sp12->sections == 14);
  CHECK(sp12->contours > sp12->sections);
  // The default alignment moves section 100 by (10.109, 18.528): a point of it lies near there.
  for (const auto& s : d03->file.sections)
    if (s.name.text == "s0100") {
      const auto& p = s.contours[0].points[0];
      CHECK(p.x == Approx(5.069889 + 10.1090514));
      CHECK(p.z == Approx(100 * 0.05));
    }
}

TEST_CASE("PyReconstruct: the active transform places the traces", "[import][pyreconstruct][transform]") {
  TempDir dir;
  auto path = dir.file("t.jser", series(R"("t.1": )" + sec(R"("a": [)" + trace("0, 1, 1", "0, 0, 1") + "]",
                                                           "[2, 0, 10, 0, 3, -1]") +
                                        R"(, "t.2": )" + sec(R"("a": [)" + trace("0, 1, 1", "0, 0, 1") + ", " +
                                                             trace("5, 6", "5, 6") + ", " +
                                                             trace("0, 1, 2", "0, 1, 2") + ", " +
                                                             trace("0, 9, 9", "0, 0, 9", "false") + "]")));
  DiagnosticEngine diags;
  auto out = import_contours(path, ImportFormat::Auto, {}, diags);
  INFO(messages(diags));
  REQUIRE(out);
  REQUIRE(out->size() == 1);
  const auto& f = (*out)[0].file;
  REQUIRE(f.sections.size() == 2);
  // x' = 2x + 10, y' = 3y - 1.
  const auto& p = f.sections[0].contours[0].points;
  CHECK(p[2].x == Approx(12));
  CHECK(p[2].y == Approx(2));
  CHECK(p[2].z == Approx(0.05));
  CHECK(f.sections[1].contours[0].points[2].z == Approx(0.1));
  CHECK(has_message(diags, DiagKind::ImportSkipped, "trace 2 of 'a': a closed trace with 2 distinct points"));
  CHECK(has_message(diags, DiagKind::ImportSkipped, "trace 3 of 'a': a closed trace with no area"));
  CHECK(has_message(diags, DiagKind::ImportSkipped, "object 'a': 1 open trace skipped"));
}

TEST_CASE("malformed PyReconstruct series are errors", "[import][pyreconstruct]") {
  TempDir dir;
  DiagnosticEngine d;
  SECTION("broken JSON names its byte") {
    auto p = dir.file("t.jser", "{\"t.ser\": {\"sections\": }");
    CHECK_FALSE(import_contours(p, ImportFormat::Auto, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "byte 24: malformed JSON"));
  }
  SECTION("a missing section") {
    auto p = dir.file("t.jser", series(R"("t.1": )" + sec("")));
    CHECK_FALSE(import_contours(p, ImportFormat::Auto, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "section 2 ('t.2'): listed by the series but not in the file"));
  }
  SECTION("a bad transform") {
    auto p = dir.file("t.jser", series(R"("t.1": )" + sec("", "[1, 0, 0]") + R"(, "t.2": )" + sec("")));
    CHECK_FALSE(import_contours(p, ImportFormat::Auto, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "section 1 ('t.1'): tforms.default: expected 6 numbers"));
  }
  SECTION("x and y of different lengths") {
    auto p = dir.file("t.jser", series(R"("t.1": )" + sec(R"("a": [)" + trace("0, 1, 1", "0, 0") + "]") +
                                       R"(, "t.2": )" + sec("")));
    CHECK_FALSE(import_contours(p, ImportFormat::Auto, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "trace 1 of 'a': x has 3 values but y has 2"));
  }
  SECTION("no series object") {
    auto p = dir.file("t.jser", "{\"x\": 1}");
    CHECK_FALSE(import_contours(p, ImportFormat::PyReconstruct, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "no \"<name>.ser\" object"));
  }
}
