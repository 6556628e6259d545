// runtime/correspondence/correspondence.hpp on generated stacks with known correspondence:
// what each method gets right, where it is known to fall short, and that no
// decision depends on the order contours are written in.
#include <catch2/catch.hpp>
#include <map>

#include "tests/passes/infer_shapes.hpp"

using namespace sdl;
using test::GenStack;

namespace {

CorrResult run(const std::string& method, const CorrStack& s) {
  if (method == "mst") return infer_mst(s);
  if (method == "overlap") return infer_overlap(s);
  if (method == "cylinders") return infer_cylinders(s);
  return choose_method(s).overlap ? infer_overlap(s) : infer_mst(s);
}

std::set<test::TrueLink> links_of(const CorrResult& r) {
  std::set<test::TrueLink> out;
  for (const auto& l : r.links) out.insert({l.section, l.lower, l.upper});
  return out;
}

void check_exact(const GenStack& g, const std::string& method) {
  const auto r = run(method, g.stack);
  INFO(g.name << " by " << method);
  CHECK(links_of(r) == g.truth);
}

}  // namespace

TEST_CASE("mst recovers tree-like stacks exactly", "[infer][mst]") {
  for (const auto& g : {test::tree_shape(), test::forest_shape(), test::oblique_shape(), test::y_shape(),
                        test::x_shape()})
    check_exact(g, "mst");
}

TEST_CASE("mst rejects links between separate blobs as absurd", "[infer][mst]") {
  const auto g = test::forest_shape();
  const auto r = infer_mst(g.stack);
  // 30 blobs: the spanning tree joins them with 29 links, all refused.
  CHECK(r.rejected.size() == 29);
  for (const auto& l : r.rejected) CHECK(g.truth.count({l.section, l.lower, l.upper}) == 0);
}

TEST_CASE("mst cannot close a cycle: the torus loses one link", "[infer][mst]") {
  const auto g = test::torus_shape();
  const auto got = links_of(infer_mst(g.stack));
  CHECK(got.size() == g.truth.size() - 1);
  for (const auto& l : got) CHECK(g.truth.count(l) == 1);
}

TEST_CASE("overlap recovers overlapping stacks exactly, cycles included", "[infer][overlap]") {
  for (const auto& g : {test::tree_shape(), test::forest_shape(), test::torus_shape(), test::y_shape(),
                        test::x_shape()})
    check_exact(g, "overlap");
}

TEST_CASE("overlap finds nothing where consecutive contours do not overlap", "[infer][overlap]") {
  // The oblique thin tube shifts 1.25 diameters a section: a known limit.
  CHECK(infer_overlap(test::oblique_shape().stack).links.empty());
}

TEST_CASE("overlap tolerates slightly shifted sections", "[infer][overlap]") {
  GenStack g;
  auto a = g.add(0, test::blob({0, 0}, 1, 1));
  auto b = g.add(1, test::blob({2.15, 0}, 1, 1));  // a gap of 0.15 between the discs
  g.link(0, a, b);
  const auto r = infer_overlap(g.stack);
  REQUIRE(r.links.size() == 1);
  CHECK(r.links[0].why.find("growing") != std::string::npos);
}

TEST_CASE("auto picks overlap when sections overlap and mst otherwise", "[infer][auto]") {
  for (const auto& g : test::all_shapes()) {
    INFO(g.name);
    CHECK(choose_method(g.stack).overlap == (g.name != "oblique"));
    check_exact(g, "auto");
  }
}

TEST_CASE("cylinders recover the tree-like stacks", "[infer][cylinders]") {
  for (const auto& g : {test::tree_shape(), test::forest_shape(), test::y_shape(), test::x_shape(),
                        test::torus_shape()})
    check_exact(g, "cylinders");
  const auto r = infer_cylinders(test::tree_shape().stack);
  REQUIRE(r.notes.size() == 2);
  CHECK(r.notes[1].find("branch points") != std::string::npos);
}

TEST_CASE("cylinders extend through elliptical sub-contours of a complex contour", "[infer][cylinders]") {
  // Two tubes that touch in one section: there they are one peanut contour.
  GenStack g;
  std::uint32_t l = 0, r = 0;
  for (std::uint32_t k = 0; k < 3; ++k) {
    auto nl = g.add(k, test::blob({-1.6, 0}, 1, 1)), nr = g.add(k, test::blob({1.6, 0}, 1, 1));
    if (k) g.link(k - 1, l, nl), g.link(k - 1, r, nr);
    l = nl, r = nr;
  }
  std::vector<Vec2> peanut;
  for (int i = 0; i < 64; ++i) {
    const double t = 2 * std::numbers::pi * i / 64, rad = 1.6 + 1.0 * std::cos(2 * t);
    peanut.push_back({rad * std::cos(t), 0.75 * rad * std::sin(t)});
  }
  auto p = g.add(3, peanut);
  g.link(2, l, p), g.link(2, r, p);
  for (std::uint32_t k = 4; k < 7; ++k) {
    auto nl = g.add(k, test::blob({-1.6, 0}, 1, 1)), nr = g.add(k, test::blob({1.6, 0}, 1, 1));
    if (k == 4) g.link(3, p, nl), g.link(3, p, nr);
    else g.link(k - 1, l, nl), g.link(k - 1, r, nr);
    l = nl, r = nr;
  }
  REQUIRE_FALSE(fit_ellipse(peanut).elliptical());
  const auto res = infer_cylinders(g.stack);
  CHECK(links_of(res) == g.truth);
  CHECK(res.notes[0].find("1 complex contours, 2 split") != std::string::npos);
}

TEST_CASE("no method depends on the order contours are written in", "[infer][shuffle]") {
  for (const auto& g : test::all_shapes())
    for (std::string method : {"mst", "overlap", "cylinders", "auto"}) {
      const auto base = links_of(run(method, g.stack));
      for (std::uint32_t seed = 1; seed <= 3; ++seed) {
        std::vector<std::vector<std::uint32_t>> perm;
        const auto s = test::shuffled(g, seed, perm);
        std::set<test::TrueLink> back;
        for (const auto& l : run(method, s.stack).links)
          back.insert({l.section, perm[l.section][l.lower], perm[l.section + 1][l.upper]});
        INFO(g.name << " by " << method << ", seed " << seed);
        CHECK(back == base);
      }
    }
}

TEST_CASE("a branch that overlaps its parent substantially is kept beside a far neighbour", "[infer][branches]") {
  // Issue 12, item 3: a parent splits into a branch mostly over it and one
  // half over it; a separate blob goes on beside them. Neither branch is
  // dropped by drop_untouching_branches or drop_loose_branches (they drop
  // only links whose contours overlap less than kMinOverlap), and the blob
  // is never joined into the junction.
  GenStack g;
  g.name = "overlapping branches";
  const auto parent = g.add(0, test::blob({0, 0}, 2, 1.6));
  const auto far0 = g.add(0, test::blob({7, 0}, 1, 1));
  const auto a = g.add(1, test::blob({-0.9, 0}, 1.2, 1.1));
  const auto b = g.add(1, test::blob({1.6, 0}, 1.0, 0.9));
  const auto far1 = g.add(1, test::blob({7.2, 0}, 1, 1));
  g.link(0, parent, a), g.link(0, parent, b), g.link(0, far0, far1);
  for (const char* method : {"mst", "auto"}) {
    const auto r = run(method, g.stack);
    INFO(method);
    for (const auto& l : r.links)
      if (l.lower == parent) CHECK(l.overlap >= kMinOverlap);
    CHECK(links_of(r) == g.truth);
  }
}

TEST_CASE("every link says why, also after links were dropped, and without explain none does", "[infer]") {
  for (const auto& g : test::all_shapes())
    for (const std::string method : {"mst", "overlap", "cylinders", "auto"}) {
      INFO(g.name << " by " << method);
      const auto r = run(method, g.stack);
      for (const auto& l : r.links) CHECK(!l.why.empty());
      for (const auto& l : r.rejected) CHECK(!l.why.empty());
    }
  for (const auto& g : test::all_shapes()) {
    INFO(g.name);
    const auto geometry = analyse(g.stack);
    auto quiet = infer_mst(g.stack, geometry, false), told = infer_mst(g.stack, geometry);
    CHECK(links_of(quiet) == links_of(told));
    for (const auto& l : quiet.links) CHECK(l.why.empty());
    explain_mst(quiet, geometry);
    for (std::size_t i = 0; i < quiet.links.size(); ++i) CHECK(quiet.links[i].why == told.links[i].why);
    CHECK(links_of(infer_overlap(g.stack, geometry, false)) == links_of(infer_overlap(g.stack, geometry)));
  }
}

TEST_CASE("motion links the open ends of branches that swing out faster than any method links", "[infer][motion]") {
  const auto g = test::swing_shape();
  const CorrGeometry geo = analyse(g.stack);
  for (const std::string method : {"mst", "overlap"}) {
    INFO(method);
    CorrResult r = method == "mst" ? infer_mst(g.stack, geo) : infer_overlap(g.stack, geo);
    const auto before = links_of(r);
    CHECK(before.size() < g.truth.size());  // the swinging steps are missing
    const auto runs = link_moving(geo, r);
    CHECK(links_of(r) == g.truth);
    // Both branches, from the trunk's top through the swing to the first straight section.
    REQUIRE(runs.size() == 2);
    for (const auto& run : runs) {
      CHECK(run.contours.size() == 7);
      CHECK(run.step == Approx(4.0).margin(0.4));
    }
    for (const auto& l : r.links)
      if (!before.count({l.section, l.lower, l.upper})) CHECK(l.why.find("moving") == 0);
    if (method == "mst") CHECK(r.rejected.empty());  // the far links it refused are made
  }
}

TEST_CASE("motion leaves one far pair, a zig-zag and a run of two alone", "[infer][motion]") {
  auto open_ends_linked = [](const GenStack& g) {
    const CorrGeometry geo = analyse(g.stack);
    CorrResult r = infer_overlap(g.stack, geo);
    const std::size_t before = r.links.size();
    link_moving(geo, r);
    return r.links.size() - before;
  };
  SECTION("a blob ends and another starts three diameters away") {
    GenStack g;
    test::tube(g, 0, 4, {0, 0}, {0, 0}, 1, 1);
    test::tube(g, 5, 9, {6, 0}, {0, 0}, 1, 1);
    CHECK(open_ends_linked(g) == 0);
  }
  SECTION("steps that turn back each section") {
    GenStack g;
    for (std::uint32_t k = 0; k < 8; ++k) g.add(k, test::blob({k % 2 ? 5.0 : 0.0, 0.5 * k}, 1, 1));
    CHECK(open_ends_linked(g) == 0);
  }
  SECTION("two far steps alike, then the contour ends") {
    GenStack g;
    test::tube(g, 0, 3, {0, 0}, {0, 0}, 1, 1);
    for (std::uint32_t k = 4; k <= 5; ++k) g.add(k, test::blob({5.0 * (k - 3), 0}, 1, 1));
    CHECK(open_ends_linked(g) == 0);
  }
  SECTION("the same, one section longer, is a run") {
    GenStack g;
    test::tube(g, 0, 3, {0, 0}, {0, 0}, 1, 1);
    for (std::uint32_t k = 4; k <= 6; ++k) g.add(k, test::blob({5.0 * (k - 3), 0}, 1, 1));
    CHECK(open_ends_linked(g) == 3);
  }
  SECTION("a contour twice the size is not the same object") {
    GenStack g;
    test::tube(g, 0, 3, {0, 0}, {0, 0}, 1, 1);
    for (std::uint32_t k = 4; k <= 7; ++k) g.add(k, test::blob({5.0 * (k - 3), 0}, k == 5 ? 2.2 : 1, k == 5 ? 2.2 : 1));
    CHECK(open_ends_linked(g) == 0);
  }
}

TEST_CASE("motion does not depend on the order contours are written in", "[infer][motion][shuffle]") {
  const auto g = test::swing_shape();
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    std::vector<std::vector<std::uint32_t>> perm;
    const auto s = test::shuffled(g, seed, perm);
    const CorrGeometry geo = analyse(s.stack);
    CorrResult r = infer_overlap(s.stack, geo);
    const auto runs = link_moving(geo, r);
    std::set<test::TrueLink> back;
    for (const auto& l : r.links) back.insert({l.section, perm[l.section][l.lower], perm[l.section + 1][l.upper]});
    INFO("seed " << seed);
    CHECK(back == g.truth);
    // The runs in canonical order: the branch at negative x first (the lower rank).
    REQUIRE(runs.size() == 2);
    CHECK(s.stack.rings[runs[0].section][runs[0].contours[0]][0].x < 0);
  }
}

TEST_CASE("motion recovers the oblique thin tube that overlap alone cannot", "[infer][motion]") {
  const auto g = test::oblique_shape();
  const CorrGeometry geo = analyse(g.stack);
  CorrResult r = infer_overlap(g.stack, geo);
  REQUIRE(r.links.empty());
  link_moving(geo, r);
  CHECK(links_of(r) == g.truth);
}
