#include <catch2/catch.hpp>
#include <cmath>

#include "compiler/import/detail.hpp"

using namespace sdl;
using namespace sdl::import_detail;

namespace {

std::vector<ast::Point> poly(std::initializer_list<std::pair<double, double>> xy) {
  std::vector<ast::Point> p;
  for (auto [x, y] : xy) p.push_back(ast::Point{x, y, 5, {}});
  return p;
}

bool same_loop(const std::vector<ast::Point>& got, const std::vector<ast::Point>& want) {
  if (got.size() != want.size()) return false;
  for (std::size_t shift = 0; shift < got.size(); ++shift) {
    bool ok = true;
    for (std::size_t k = 0; k < got.size() && ok; ++k) {
      const auto& g = got[(k + shift) % got.size()];
      ok = g.x == want[k].x && g.y == want[k].y && g.z == want[k].z;
    }
    if (ok) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("import names follow the SDL name rule", "[import]") {
  CHECK(sdl_name("BODY") == "BODY");
  CHECK(sdl_name("Femoral Head Lt") == "Femoral_Head_Lt");
  CHECK(sdl_name("3D view") == "_3D_view");
  CHECK(sdl_name("-x") == "_-x");
  CHECK(sdl_name("") == "_");
  CHECK(sdl_name("SECTION") == "SECTION_");
  CHECK(sdl_name("a$+") == "a__");
  CHECK(section_name_z(-12.5) == "z-12.5");
  CHECK(section_name_z(2.5) == "z2.5");
  CHECK(section_name_z(-1e-9) == "z0");
  CHECK(section_name_z(1e21) == "z1e21");
  CHECK(section_name_index(19) == "s0019");
  CHECK(section_name_index(12345) == "s12345");
}

TEST_CASE("clean_polygon drops repeats and the closing point", "[import]") {
  auto p = poly({{0, 0}, {1, 0}, {1, 0}, {1, 1}, {0, 0}});
  CHECK(clean_polygon(p) == 2);
  CHECK(same_loop(p, poly({{0, 0}, {1, 0}, {1, 1}})));
  CHECK(signed_area_xy(p) == Approx(0.5));
}

TEST_CASE("clean_polygon drops a trace's overshoot spike", "[import]") {
  // As on PyReconstruct's d03sp12, section 41: the trace ends by revisiting
  // its second point, so the first point is a spike out and back.
  auto p = poly({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 0}});
  CHECK(clean_polygon(p) == 2);
  CHECK(same_loop(p, poly({{1, 0}, {2, 0}, {2, 1}, {1, 1}})));
  auto square = poly({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  CHECK(clean_polygon(square) == 0);
}

TEST_CASE("a keyhole contour splits into outer contour and hole", "[import][keyhole]") {
  // Outer square, channel from (0,5) to the hole at (3,5), hole 3..7 drawn the other way, back along the channel.
  auto keyhole = poly({{0, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 5}, {3, 5}, {3, 7}, {7, 7}, {7, 3}, {3, 3},
                       {3, 5}, {0, 5}});
  auto loops = split_keyholes(keyhole, 1e-9);
  REQUIRE(loops.size() == 2);
  auto outer = poly({{0, 5}, {0, 0}, {10, 0}, {10, 10}, {0, 10}});
  auto hole = poly({{3, 5}, {3, 7}, {7, 7}, {7, 3}, {3, 3}});
  bool a = same_loop(loops[0], hole) && same_loop(loops[1], outer);
  bool b = same_loop(loops[0], outer) && same_loop(loops[1], hole);
  CHECK((a || b));
  CHECK(std::abs(signed_area_xy(loops[0])) + std::abs(signed_area_xy(loops[1])) == Approx(100 + 16));

  SECTION("a channel of several segments, with noise below the tolerance") {
    auto k2 = poly({{0, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 5}, {1.5, 5}, {3, 5}, {3, 7}, {7, 7}, {7, 3},
                    {3, 3}, {3, 5.0000001}, {1.5, 5}, {0, 5}});
    auto l2 = split_keyholes(k2, 1e-6);
    REQUIRE(l2.size() == 2);
    std::vector<double> areas{std::abs(signed_area_xy(l2[0])), std::abs(signed_area_xy(l2[1]))};
    std::sort(areas.begin(), areas.end());
    CHECK(areas[0] == Approx(16).epsilon(1e-6));
    CHECK(areas[1] == Approx(100));
  }
  SECTION("two holes on two channels") {
    auto k3 = poly({{0, 0}, {10, 0}, {10, 1}, {12, 1}, {12, 2}, {11, 2}, {11, 1.5}, {10, 1.5}, {10, 10},
                    {0, 10}, {0, 5}, {3, 5}, {3, 7}, {7, 7}, {7, 3}, {3, 3}, {3, 5}, {0, 5}});
    // The first "hole" sits outside here (an island on a zero-width bridge); the split does not care.
    auto l3 = split_keyholes(k3, 1e-9);
    CHECK(l3.size() == 2);
  }
  SECTION("a simple polygon is left alone") {
    auto sq = poly({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    auto l4 = split_keyholes(sq, 1e-9);
    REQUIRE(l4.size() == 1);
    CHECK(same_loop(l4[0], sq));
  }
  SECTION("a bare spike is dropped") {
    auto spike = poly({{0, 0}, {1, 0}, {0, 0}});
    CHECK(split_keyholes(spike, 1e-9).empty());
  }
}

TEST_CASE("Reconstruct's transform and its inverse", "[import][transform]") {
  PolyTransform t;
  t.dim = 3;
  t.a = {1, 2, 0.5, 0, 0, 0};  // u = 1 + 2x + 0.5y
  t.b = {3, 0, 4, 0, 0, 0};    // v = 3 + 4y
  auto f = t.forward(2, 1);
  CHECK(f[0] == Approx(5.5));
  CHECK(f[1] == Approx(7));
  // By hand: y = (7 - 3) / 4 = 1, x = (5.5 - 1 - 0.5) / 2 = 2.
  auto inv = t.inverse(5.5, 7);
  REQUIRE(inv);
  CHECK((*inv)[0] == Approx(2));
  CHECK((*inv)[1] == Approx(1));

  SECTION("dim 2 scales y by b1") {
    PolyTransform s;
    s.dim = 2;
    s.a = {1, 2, 0, 0, 0, 0};
    s.b = {-1, 3, 0, 0, 0, 0};
    auto g = s.forward(1, 1);
    CHECK(g[0] == Approx(3));
    CHECK(g[1] == Approx(2));
    auto h = s.inverse(3, 2);
    REQUIRE(h);
    CHECK((*h)[0] == Approx(1));
    CHECK((*h)[1] == Approx(1));
  }
  SECTION("dim 6 is inverted by Newton's method") {
    PolyTransform p;
    p.dim = 6;
    p.a = {0.1, 1.01, 0.02, 0.001, 0.002, -0.001};
    p.b = {-0.2, -0.03, 0.99, 0.002, -0.001, 0.003};
    for (auto [x, y] : {std::pair{0.0, 0.0}, {1.5, -2.0}, {10.0, 7.0}}) {
      auto u = p.forward(x, y);
      auto back = p.inverse(u[0], u[1]);
      REQUIRE(back);
      CHECK((*back)[0] == Approx(x).margin(1e-9));
      CHECK((*back)[1] == Approx(y).margin(1e-9));
    }
  }
  SECTION("a singular transform has no inverse") {
    PolyTransform z;
    z.dim = 3;
    z.a = {0, 1, 1, 0, 0, 0};
    z.b = {0, 1, 1, 0, 0, 0};
    CHECK_FALSE(z.inverse(1, 1));
  }
}

TEST_CASE("the stack builder orders sections and names contours by area", "[import]") {
  DiagnosticEngine diags;
  Reporter rep(diags, "test");
  StackBuilder b("");
  b.declare("A");
  b.declare("Empty");
  b.add("A", 2.0, "z2", poly({{0, 0}, {1, 0}, {1, 1}}));
  b.add("A", 1.0, "z1", poly({{0, 0}, {1, 0}, {1, 1}}));
  b.add("A", 1.0, "z1", poly({{0, 0}, {5, 0}, {5, 5}}));
  auto out = b.build(rep, "ROI", "mm");
  REQUIRE(out.size() == 1);
  const auto& f = out[0].file;
  REQUIRE(f.sections.size() == 2);
  CHECK(f.sections[0].name.text == "z1");
  REQUIRE(f.sections[0].contours.size() == 2);
  CHECK(f.sections[0].contours[0].name.text == "A");
  CHECK(f.sections[0].contours[0].points[1].x == 5);
  CHECK(f.sections[0].contours[1].name.text == "A_2");
  CHECK(f.sections[0].count->value == 2);
  CHECK(f.sections[0].contours[0].count->value == 3);
  CHECK(out[0].sections == 2);
  CHECK(out[0].contours == 3);
  CHECK(out[0].points == 9);
  CHECK(diags.warning_count() == 1);  // "Empty"
  CHECK_FALSE(diags.has_errors());

  SECTION("an unknown selection is an error that lists the names") {
    DiagnosticEngine d2;
    Reporter r2(d2, "test");
    StackBuilder s("Nope");
    s.declare("A");
    CHECK(s.build(r2, "ROI", "mm").empty());
    REQUIRE(d2.has_errors());
    CHECK(d2.diagnostics()[0].message == "test: no ROI named 'Nope'; the file holds A");
  }
}
