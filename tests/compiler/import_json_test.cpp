#include <catch2/catch.hpp>

#include "compiler/import/import.hpp"
#include "import_test_helpers.hpp"

using namespace sdl;
using namespace sdl::import_test;

TEST_CASE("plain JSON contours", "[import][json]") {
  TempDir dir;
  auto path = dir.file("liver.json", R"({"units": "mm", "sections": [
    {"name": "top", "z": 2, "contours": [{"name": "L", "points": [[0,0],[1,0],[1,1]]}]},
    {"contours": [{"points": [[0,0,1],[4,0,1],[4,4,1]]}, {"points": [[9,9,1],[10,9,1],[10,10,1],[9,9,1]]}]}
  ]})");
  DiagnosticEngine diags;
  auto out = import_contours(path, ImportFormat::Auto, {}, diags);
  INFO(messages(diags));
  REQUIRE(out);
  REQUIRE(out->size() == 1);
  const auto& s = (*out)[0];
  CHECK(s.name == "liver");
  CHECK(s.units == "mm");
  REQUIRE(s.file.sections.size() == 2);
  // Sorted by z: the unnamed section (mean z 1) comes first.
  CHECK(s.file.sections[0].name.text == "z1");
  CHECK(s.file.sections[0].contours[0].name.text == "liver");
  CHECK(s.file.sections[0].contours[1].name.text == "liver_2");
  CHECK(s.file.sections[0].contours[1].points.size() == 3);  // closing point dropped
  CHECK(s.file.sections[1].name.text == "top");
  CHECK(s.file.sections[1].contours[0].name.text == "L");
  CHECK(s.file.sections[1].contours[0].points[2].z == 2);
  CHECK(s.points == 9);
}

TEST_CASE("malformed JSON contours are errors", "[import][json]") {
  TempDir dir;
  DiagnosticEngine d;
  SECTION("syntax") {
    auto p = dir.file("a.json", "{\"sections\": [1,]}");
    CHECK_FALSE(import_contours(p, ImportFormat::Json, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "byte 17: malformed JSON"));
  }
  SECTION("a point with a string in it") {
    auto p = dir.file("a.json", R"({"sections": [{"contours": [{"points": [[0,0,0],[1,"y",0],[1,1,0]]}]}]})");
    CHECK_FALSE(import_contours(p, ImportFormat::Json, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "sections[0].contours[0].points[1]: expected [x, y, z]"));
  }
  SECTION("a name that SDL cannot hold") {
    auto p = dir.file("a.json", R"({"sections": [{"name": "9 lives", "contours": []}]})");
    CHECK_FALSE(import_contours(p, ImportFormat::Json, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "sections[0].name: '9 lives' is not an SDL name"));
  }
  SECTION("two sections on one plane") {
    auto p = dir.file("a.json", R"({"sections": [{"z": 1, "contours": [{"points": [[0,0],[1,0],[1,1]]}]},
                                                  {"z": 1, "contours": [{"points": [[0,0],[2,0],[2,2]]}]}]})");
    CHECK_FALSE(import_contours(p, ImportFormat::Json, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "sections[1] lies at the same z (1) as sections[0]"));
  }
  SECTION("nothing usable") {
    auto p = dir.file("a.json", R"({"sections": [{"z": 0, "contours": [{"points": [[0,0],[1,1]]}]}]})");
    CHECK_FALSE(import_contours(p, ImportFormat::Json, {}, d));
    CHECK(has_message(d, DiagKind::ImportSkipped, "sections[0].contours[0]: a contour with 2 distinct points"));
    CHECK(has_message(d, DiagKind::ImportError, "no structure with a usable contour"));
  }
}

TEST_CASE("CSV contours", "[import][csv]") {
  TempDir dir;
  auto path = dir.file("cells.csv",
                       "# units: um\r\n"
                       "x, y, z, contour_id, note\r\n"
                       "0,0,0,a,\r\n1,0,0,a,\r\n1,1,0,a,\r\n"
                       "\r\n"
                       "0,0,0.5,a,x\r\n2,0,0.5,a,\r\n2,2,0.5,a,\r\n"
                       "5,5,0.5,7,\r\n6,5,0.5,7,\r\n6,6,0.5,7,\r\n");
  DiagnosticEngine diags;
  auto out = import_contours(path, ImportFormat::Auto, {}, diags);
  INFO(messages(diags));
  REQUIRE(out);
  REQUIRE(out->size() == 1);
  const auto& s = (*out)[0];
  CHECK(s.name == "cells");
  CHECK(s.units == "um");
  REQUIRE(s.file.sections.size() == 2);
  CHECK(s.file.sections[0].name.text == "z0");
  CHECK(s.file.sections[1].name.text == "z0.5");
  REQUIRE(s.file.sections[1].contours.size() == 2);
  CHECK(s.file.sections[1].contours[0].name.text == "a");
  CHECK(s.file.sections[1].contours[1].name.text == "_7");
  CHECK(s.file.sections[1].contours[0].points[1].x == 2);
}

TEST_CASE("malformed CSV files are errors that name the line", "[import][csv]") {
  TempDir dir;
  DiagnosticEngine d;
  SECTION("a short row") {
    auto p = dir.file("a.csv", "x,y,z,contour_id\n0,0,0,a\n1,0,0,a\n\n1,1,0\n");
    CHECK_FALSE(import_contours(p, ImportFormat::Auto, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "a.csv: line 5: expected 4 fields, found 3"));
  }
  SECTION("not a number") {
    auto p = dir.file("a.csv", "x,y,z,contour_id\n0,0,0,a\n1,nan,0,a\n1,1,zz,a\n");
    CHECK_FALSE(import_contours(p, ImportFormat::Csv, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "line 3: y 'nan' is not a finite number"));
    CHECK(has_message(d, DiagKind::ImportError, "line 4: z 'zz' is not a finite number"));
  }
  SECTION("a header without contour_id") {
    auto p = dir.file("a.csv", "x,y,z\n0,0,0\n");
    CHECK_FALSE(import_contours(p, ImportFormat::Csv, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "line 1: the header line must name the columns"));
  }
  SECTION("an empty file") {
    auto p = dir.file("a.csv", "");
    CHECK_FALSE(import_contours(p, ImportFormat::Csv, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "no header line"));
  }
  SECTION("an unknown format") {
    auto p = dir.file("a.dat", "hello\n");
    CHECK_FALSE(import_contours(p, ImportFormat::Auto, {}, d));
    CHECK(has_message(d, DiagKind::UnknownFormat, "cannot tell the format"));
  }
}
