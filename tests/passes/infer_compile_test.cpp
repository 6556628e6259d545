// The infer-correspondence pass through the driver: every inferred stack
// compiles to a mesh that passes the checker, the torus keeps its hole with
// overlap, `sdlc infer` writes annotated SDL that parses, lints and compiles
// as written, and the annotation does not depend on contour order.
#include <catch2/catch.hpp>
#include <map>
#include <regex>

#include "tests/passes/infer_shapes.hpp"
#include "tests/support.hpp"

using namespace sdl;

namespace {

std::string genus_line(const std::string& stats) {
  auto at = stats.find("genus");
  return at == std::string::npos ? "" : stats.substr(at, stats.find('\n', at) - at);
}

// Per contour, keyed by its first point: its name and the names it bridges to.
std::map<std::string, std::string> decisions(const std::string& sdl) {
  std::map<std::string, std::string> out;
  std::istringstream in(sdl);
  std::string line, name, bridges, first;
  auto flush = [&] {
    if (!name.empty()) out[first] = name + " |" + bridges;
    name.clear(), bridges.clear(), first.clear();
  };
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, std::regex(R"(\{ CONTOUR (\S+))"))) flush(), name = m[1];
    else if (line.find("ADJ") != std::string::npos && line.find('%') == std::string::npos) bridges += line;
    else if (first.empty() && std::regex_search(line, m, std::regex(R"(^\s+\{ (-?[0-9][^}]*)\})"))) first = m[1];
  }
  flush();
  return out;
}

}  // namespace

TEST_CASE("every method's inferred stack compiles to a mesh that passes the checker", "[infer][compile]") {
  for (const auto& g : test::all_shapes())
    for (std::string method : {"mst", "overlap", "cylinders", "auto"}) {
      auto r = run_sdlc({"-", "--infer=" + method, "--emit=none", "--stats"}, test::to_sdl(g));
      INFO(g.name << " by " << method << "\n" << r.err);
      CHECK(r.code == 0);
      CHECK(r.err.find("error") == std::string::npos);
    }
}

TEST_CASE("branches that swing out between sections make one closed surface by their motion, and say so",
          "[infer][compile][motion]") {
  for (std::string method : {"mst", "overlap", "auto"}) {
    auto r = run_sdlc({"-", "--infer=" + method, "--emit=none", "--stats"}, test::to_sdl(test::swing_shape()));
    INFO(method << "\n" << r.err);
    REQUIRE(r.code == 0);
    CHECK(r.err.find("remark: 12 links between contours moving clear of themselves") != std::string::npos);
    CHECK(r.err.find("[infer-motion]") != std::string::npos);
    CHECK(r.err.find("[isolated-contour]") == std::string::npos);
    CHECK(r.out.find("topology: 1 component") != std::string::npos);
    CHECK(genus_line(r.out) == "genus 0");
  }
}

TEST_CASE("the torus on its side has genus 1 with overlap, 0 with mst", "[infer][compile]") {
  const auto text = test::to_sdl(test::torus_shape());
  auto ovl = run_sdlc({"-", "--infer=overlap", "--emit=none", "--stats"}, text);
  REQUIRE(ovl.code == 0);
  CHECK(genus_line(ovl.out).find("genus 1") != std::string::npos);
  auto mst = run_sdlc({"-", "--infer=mst", "--emit=none", "--stats"}, text);
  REQUIRE(mst.code == 0);
  CHECK(genus_line(mst.out).find("genus 0") != std::string::npos);
}

TEST_CASE("contours that all share one name are inferred, not rejected", "[infer][compile]") {
  const auto text = test::to_sdl(test::y_shape(), "same");
  auto plain = run_sdlc({"-", "--emit=none"}, text);
  CHECK(plain.code == 1);
  CHECK(plain.err.find("[duplicate-contour]") != std::string::npos);
  auto r = run_sdlc({"infer", "-", "--method=overlap"}, text);
  REQUIRE(r.code == 0);
  CHECK(r.out.find("CONTOUR x.1 ") != std::string::npos);
  CHECK(r.out.find("{ ADJPREV { x.") != std::string::npos);
}

TEST_CASE("sdlc infer writes annotated SDL that lints clean and compiles as written", "[infer][annotate]") {
  TempDir dir;
  for (const auto& g : test::all_shapes()) {
    const auto in = dir.write(g.name + ".sdl", test::to_sdl(g));
    const auto out = (dir.path / (g.name + ".inferred.sdl")).string();
    auto r = run_sdlc({"infer", in, "-o", out});
    INFO(g.name << "\n" << r.err);
    REQUIRE(r.code == 0);
    CHECK(r.err.find("[infer-method]") != std::string::npos);
    const auto text = test::read_file(out);
    CHECK(text.find("% infer ") != std::string::npos);
    auto lint = run_sdlc({"lint", out});
    CHECK(lint.code == 0);
    CHECK(lint.err.find("error") == std::string::npos);
    auto compiled = run_sdlc({out, "--emit=none", "--stats"});
    CHECK(compiled.code == 0);
    // Canonical: formatting changes nothing.
    auto fmt = run_sdlc({"fmt", "--check", out});
    CHECK(fmt.code == 0);
    // The same decisions as compiling with inference directly.
    auto direct = run_sdlc({in, "--infer=auto", "--emit=none", "--stats"});
    CHECK(genus_line(direct.out) == genus_line(compiled.out));
  }
}

TEST_CASE("the annotation does not depend on the order contours are written in", "[infer][shuffle]") {
  for (const auto& g : {test::tree_shape(), test::torus_shape(), test::x_shape()})
    for (std::string method : {"mst", "overlap", "cylinders"}) {
      auto base = run_sdlc({"infer", "-", "--method=" + method}, test::to_sdl(g, "same"));
      REQUIRE(base.code == 0);
      std::vector<std::vector<std::uint32_t>> perm;
      auto shuffled = run_sdlc({"infer", "-", "--method=" + method}, test::to_sdl(test::shuffled(g, 7, perm), "same"));
      REQUIRE(shuffled.code == 0);
      INFO(g.name << " by " << method);
      CHECK(decisions(base.out) == decisions(shuffled.out));
    }
}

TEST_CASE("inference diagnostics", "[infer][diagnostics]") {
  SECTION("mst says where it refused absurd links") {
    auto r = run_sdlc({"-", "--infer=mst", "--emit=none"}, test::to_sdl(test::forest_shape()));
    CHECK(r.code == 0);
    CHECK(r.err.find("mst left out 29 links between contours more than 2 diameters apart") != std::string::npos);
    CHECK(r.err.find("[infer-far-link]") != std::string::npos);
  }
  SECTION("auto says what it chose") {
    auto r = run_sdlc({"-", "--infer=auto", "--emit=none"}, test::to_sdl(test::oblique_shape()));
    CHECK(r.code == 0);
    CHECK(r.err.find("--infer=auto chose mst") != std::string::npos);
    CHECK(r.err.find("[infer-method]") != std::string::npos);
  }
  SECTION("bridges written in the input are replaced") {
    auto r = run_sdlc({test::example("bifurcation.sdl"), "--infer=overlap", "--emit=none"});
    CHECK(r.err.find("[infer-replaces-bridges]") != std::string::npos);
  }
  SECTION("name inference is the default and changes nothing") {
    auto a = run_sdlc({"fmt", test::example("bifurcation.sdl")});
    auto b = run_sdlc({test::example("bifurcation.sdl"), "--emit=sdl", "-o", "-"});
    CHECK(a.out == b.out);
  }
  SECTION("an unknown method is a usage error") {
    auto r = run_sdlc({"infer", "-", "--method=guess"}, "");
    CHECK(r.code == 2);
  }
}
