#include <catch2/catch.hpp>

#include "compiler/import/import.hpp"
#include "import_test_helpers.hpp"
#include "tests/support_realdata.hpp"

using namespace sdl;
using namespace sdl::import_test;

namespace {

const std::string kBunny = "bezier_bunny/bezier_bunny.ser";  // under ../shared/realdata

const char* kSeries = R"(<?xml version="1.0"?>
<!DOCTYPE Series SYSTEM "series.dtd">
<Series index="1" units="microns" defaultThickness="0.1">
<Contour name="palette$+" closed="true" points="-3 1, -3 -1, 1 -3,"/>
</Series>
)";

std::string section(int index, const std::string& body, const std::string& thickness = "0.1") {
  return fmt::format(R"(<?xml version="1.0"?>
<!DOCTYPE Section SYSTEM "section.dtd">
<Section index="{}" thickness="{}" alignLocked="true">
<Transform dim="0" xcoef=" 0 1 0 0 0 0" ycoef=" 0 0 1 0 0 0">
<Image mag="0.00254" src="img{}.jpg" />
<Contour name="domain1" closed="true" points="0 0, 511 0, 511 399, 0 399,"/>
</Transform>
{}
</Section>
)",
                     index, thickness, index, body);
}

std::string trace(const std::string& name, const std::string& points, const std::string& dim = "0",
                  const std::string& xcoef = "0 1 0 0 0 0", const std::string& ycoef = "0 0 1 0 0 0",
                  const std::string& closed = "true") {
  return fmt::format(R"(<Transform dim="{}" xcoef="{}" ycoef="{}">
<Contour name="{}" type="line" closed="{}" points="{}"/>
</Transform>
)",
                     dim, xcoef, ycoef, name, closed, points);
}

}  // namespace

TEST_CASE("the real Reconstruct bunny imports with its 41 sections", "[import][reconstruct][realdata]") {
  const auto bunny = test::realdata(kBunny);
  const auto folder = test::realdata("bezier_bunny");
  const auto section7 = test::realdata("bezier_bunny/bezier_bunny.7");
  if (!bunny || !folder || !section7) return;
  DiagnosticEngine diags;
  auto out = import_contours(*bunny, ImportFormat::Auto, {}, diags);
  INFO(messages(diags));
  REQUIRE(out);
  CHECK_FALSE(diags.has_errors());
  REQUIRE(out->size() == 1);  // domain1 is the image outline, not an object
  const auto& b = (*out)[0];
  CHECK(b.name == "BezierBunny");
  CHECK(b.units == "um");
  CHECK(b.sections == 41);
  CHECK(b.contours == 46);  // 1-2 a section: two on 17, 19, 28, 29, 36
  const auto& f = b.file;
  CHECK(f.sections.front().name.text == "s0001");
  CHECK(f.sections.back().name.text == "s0041");
  int changes = 0;
  for (std::size_t i = 1; i < f.sections.size(); ++i)
    if (f.sections[i].contours.size() != f.sections[i - 1].contours.size()) ++changes;
  CHECK(changes == 8);  // README: the count changes 8 times
  // Section 19 lists the small ear first; the larger contour takes the plain name.
  const auto& s19 = f.sections[18];
  CHECK(s19.name.text == "s0019");
  REQUIRE(s19.contours.size() == 2);
  CHECK(s19.contours[0].name.text == "BezierBunny");
  CHECK(s19.contours[0].points.size() == 51);
  CHECK(s19.contours[1].name.text == "BezierBunny_2");
  CHECK(s19.contours[1].points.size() == 12);
  // Identity transforms: the points are the file's, z = 19 x 0.05.
  CHECK(s19.contours[1].points[0].x == 0.19549650826382597);
  CHECK(s19.contours[1].points[0].y == 0.7169859249777374);
  CHECK(s19.contours[1].points[0].z == Approx(0.95));
  CHECK(f.sections[0].contours[0].points[0].z == Approx(0.05));
  CHECK(b.header[0].find("bezier_bunny.ser") != std::string::npos);

  SECTION("the folder and a section file name the same series") {
    DiagnosticEngine d2, d3;
    auto byDir = import_contours(*folder, ImportFormat::Auto, {}, d2);
    auto bySec = import_contours(*section7, ImportFormat::Reconstruct, {}, d3);
    REQUIRE(byDir);
    REQUIRE(bySec);
    CHECK(ast::equivalent((*byDir)[0].file, f));
    CHECK(ast::equivalent((*bySec)[0].file, f));
  }
}

TEST_CASE("Reconstruct traces are placed by the inverse of their transform", "[import][reconstruct][transform]") {
  TempDir dir;
  dir.file("s.ser", kSeries);
  // Stored u = 1 + 2x + 0.5y, v = 3 + 4y (dim 3). The trace's stored point (5.5, 7) is, by hand,
  // y = (7 - 3) / 4 = 1 and x = (5.5 - 1 - 0.5 * 1) / 2 = 2 on the section.
  dir.file("s.1", section(1, trace("cell", "5.5 7, 11 7, 11 15,", "3", "1 2 0.5 0 0 0", "3 0 4 0 0 0")));
  dir.file("s.2", section(2, trace("cell", "0 0, 2 0, 2 2,", "1", "-1 0 0 0 0 0", "0.5 0 0 0 0 0")));
  dir.file("s.4", section(4, trace("cell", "0 0, 2 0, 2 2,"), "0.2"));
  DiagnosticEngine diags;
  auto out = import_contours(dir / "s.ser", ImportFormat::Auto, {}, diags);
  INFO(messages(diags));
  REQUIRE(out);
  REQUIRE(out->size() == 1);
  const auto& f = (*out)[0].file;
  REQUIRE(f.sections.size() == 3);
  const auto& p = f.sections[0].contours[0].points;
  CHECK(p[0].x == Approx(2));
  CHECK(p[0].y == Approx(1));
  CHECK(p[0].z == Approx(0.1));
  CHECK(p[2].x == Approx((11 - 1 - 0.5 * 3) / 2.0));
  CHECK(p[2].y == Approx(3));
  // dim 1: x = u - a0, y = v - b0.
  CHECK(f.sections[1].contours[0].points[1].x == Approx(3));
  CHECK(f.sections[1].contours[0].points[1].y == Approx(-0.5));
  CHECK(f.sections[1].contours[0].points[1].z == Approx(0.2));
  // Section 3 is missing: 4 is two steps of its own thickness 0.2 above 2.
  CHECK(f.sections[2].name.text == "s0004");
  CHECK(f.sections[2].contours[0].points[0].z == Approx(0.6));
  CHECK((*out)[0].header[4].find("inverse") != std::string::npos);
}

TEST_CASE("Reconstruct: open and tiny traces are skipped, objects selected", "[import][reconstruct]") {
  TempDir dir;
  dir.file("s.ser", kSeries);
  dir.file("s.1", section(1, trace("a", "0 0, 1 0, 1 1,") + trace("b", "0 0, 4 0, 4 4,") +
                                 trace("a", "5 5, 6 6,") + trace("line", "0 0, 1 1, 2 0,", "0", "0 1 0", "0 0 1", "false")));
  dir.file("s.2", section(2, trace("a", "0 0, 1 0, 1 1,")));
  DiagnosticEngine diags;
  auto out = import_contours(dir / "s.ser", ImportFormat::Auto, {}, diags);
  INFO(messages(diags));
  REQUIRE(out);
  CHECK(out->size() == 2);
  CHECK(has_message(diags, DiagKind::ImportSkipped, "<Transform> 4, <Contour name=\"a\"> 1: a closed trace with 2 distinct points"));
  CHECK(has_message(diags, DiagKind::ImportSkipped, "object 'line': 1 open trace skipped"));
  CHECK(has_message(diags, DiagKind::ImportSkipped, "object 'line' has no usable contour"));

  DiagnosticEngine d2;
  auto one = import_contours(dir / "s.ser", ImportFormat::Reconstruct, {"b"}, d2);
  REQUIRE(one);
  REQUIRE(one->size() == 1);
  CHECK((*one)[0].sections == 1);
  CHECK(d2.warning_count() == 0);
}

TEST_CASE("malformed Reconstruct series are errors", "[import][reconstruct]") {
  TempDir dir;
  dir.file("s.ser", kSeries);
  SECTION("bad points") {
    dir.file("s.1", section(1, trace("a", "0 0, 1 zero, 1 1,")));
    DiagnosticEngine d;
    CHECK_FALSE(import_contours(dir / "s.ser", ImportFormat::Auto, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "s.1: <Transform> 2, <Contour name=\"a\"> 1: point 2 '1 zero' is not a pair of numbers"));
  }
  SECTION("broken XML names its line") {
    dir.file("s.1", "<?xml version=\"1.0\"?>\n<Section index=\"1\">\n<Transform dim=\"0\"\n</Section>\n");
    DiagnosticEngine d;
    CHECK_FALSE(import_contours(dir / "s.ser", ImportFormat::Auto, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "s.1: line"));
  }
  SECTION("a bad dim") {
    dir.file("s.1", section(1, trace("a", "0 0, 1 0, 1 1,", "9")));
    DiagnosticEngine d;
    CHECK_FALSE(import_contours(dir / "s.ser", ImportFormat::Auto, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "dim=\"9\": expected an integer from 0 to 6"));
  }
  SECTION("no section files") {
    DiagnosticEngine d;
    CHECK_FALSE(import_contours(dir / "s.ser", ImportFormat::Auto, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "no section files 's.<n>'"));
  }
  SECTION("not a series") {
    auto p = dir.file("t.ser", "<?xml version=\"1.0\"?>\n<Other/>\n");
    DiagnosticEngine d;
    CHECK_FALSE(import_contours(p, ImportFormat::Reconstruct, {}, d));
    CHECK(has_message(d, DiagKind::ImportError, "the root element is <Other>"));
  }
}
