// The HTML report as a file: one page with nothing to fetch, the scene data a
// viewer needs (the mesh's arrays decode to the compiled mesh, one object a
// tube with the checker's measurements, every diagnostic with the text the
// command line prints), also for an input with errors. What a browser makes
// of it is tests/browser/.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <regex>

#include "compiler/report.hpp"
#include "tests/support.hpp"

using namespace sdl;

namespace {

std::string between(const std::string& s, const std::string& open, const std::string& close) {
  auto a = s.find(open);
  REQUIRE(a != std::string::npos);
  a += open.size();
  auto b = s.find(close, a);
  REQUIRE(b != std::string::npos);
  return s.substr(a, b - a);
}

nlohmann::json scene(const std::string& html) {
  return nlohmann::json::parse(between(html, "<script type=\"application/json\" id=\"sdlc-data\">", "</script>"));
}

std::vector<std::uint8_t> blob(const std::string& html, int id) {
  const std::string text =
      between(html, "<script type=\"application/octet-stream\" id=\"sdlc-blob-" + std::to_string(id) + "\">", "<");
  static const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<std::uint8_t> out;
  std::uint32_t bits = 0;
  int n = 0;
  for (char c : text) {
    if (c == '=') break;
    auto v = alphabet.find(c);
    REQUIRE(v != std::string::npos);
    bits = (bits << 6) | static_cast<std::uint32_t>(v);
    if ((n += 6) >= 8) out.push_back(static_cast<std::uint8_t>(bits >> (n -= 8)));
  }
  return out;
}

std::vector<std::uint32_t> varint_deltas(const std::vector<std::uint8_t>& bytes) {
  std::vector<std::uint32_t> out;
  std::uint32_t prev = 0;
  for (std::size_t at = 0; at < bytes.size();) {
    std::uint32_t z = 0;
    for (int shift = 0;; shift += 7) {
      z |= static_cast<std::uint32_t>(bytes[at] & 127) << shift;
      if (!(bytes[at++] & 128)) break;
    }
    prev += (z >> 1) ^ (0u - (z & 1));
    out.push_back(prev);
  }
  return out;
}

double stat(const std::string& stats, const std::string& re) {
  std::smatch m;
  REQUIRE(std::regex_search(stats, m, std::regex(re)));
  return std::stod(m[1].str());
}

}  // namespace

TEST_CASE("-o report.html writes one page that fetches nothing", "[report]") {
  TempDir dir;
  const auto html_path = (dir.path / "bifurcation.html").string();
  auto r = run_sdlc({test::example("bifurcation.sdl"), "-o", html_path});
  REQUIRE(r.code == 0);
  const std::string html = test::read_file(html_path);
  CHECK(html.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK_THAT(html, Catch::Contains("three.js 0.187.0"));  // the vendored library, inline
  CHECK_THAT(html, !Catch::Contains(" src=") && !Catch::Contains("<link") && !Catch::Contains("import("));
  // --emit=html says the same without the extension.
  auto piped = run_sdlc({test::example("bifurcation.sdl"), "--emit=html", "-o", "-"});
  CHECK(piped.code == 0);
  CHECK(scene(piped.out)["objects"] == scene(html)["objects"]);
}

TEST_CASE("the report's arrays are the compiled mesh and its table the checker's figures", "[report]") {
  TempDir dir;
  const auto input = dir.write("two.sdl", test::read_file(std::string(SDLC_SOURCE_DIR) + "/tests/browser/two_objects.sdl"));
  const auto html_path = (dir.path / "two.html").string(), ply_path = (dir.path / "two.ply").string();
  auto r = run_sdlc({input, "-o", html_path});
  REQUIRE(r.code == 0);
  auto stats = run_sdlc({input, "-o", ply_path, "--stats"});
  REQUIRE(stats.code == 0);
  const std::string html = test::read_file(html_path);
  const auto s = scene(html);
  CHECK(s["command"] == "sdlc " + input + " -o " + html_path);
  REQUIRE(s["units"].size() == 1);
  const auto& unit = s["units"][0];
  const std::size_t vertices = unit["vertexCount"];
  CHECK(blob(html, unit["positions"]).size() == vertices * 3 * sizeof(float));
  const auto indices = varint_deltas(blob(html, unit["indices"]));
  CHECK(indices.size() == unit["indexCount"]);
  CHECK(indices.size() == 3 * static_cast<std::size_t>(stat(stats.out, R"((\d+) triangles, \d+ edges)")));
  for (auto i : indices) REQUIRE(i < vertices);
  // One object a tube, each its own colour, with the checker's per-tube figures.
  REQUIRE(s["objects"].size() == 2);
  CHECK(s["objects"][0]["name"] == "left");
  CHECK(s["objects"][1]["name"] == "right");
  CHECK(s["objects"][0]["color"] != s["objects"][1]["color"]);
  CHECK(s["objects"][1]["triangles"] == 14);
  CHECK(s["objects"][1]["volume"].get<double>() == Approx(stat(stats.out, R"(right: 14 triangles, area [0-9.]+, volume ([0-9.]+))")));
  CHECK(s["objects"][0]["genus"] == 0);
  CHECK(s["objects"][0]["sections"] == 2);
  CHECK(s["objects"][0]["status"] == "ok");
  // The groups cover every triangle once, each in its object's colour.
  std::size_t covered = 0;
  for (const auto& g : unit["groups"]) covered += g["count"].get<std::size_t>();
  CHECK(3 * covered == indices.size());
}

TEST_CASE("an input with errors still gets its report: every diagnostic, located on its contour", "[report]") {
  TempDir dir;
  const auto html_path = (dir.path / "mistakes.html").string();
  auto r = run_sdlc({test::example("mistakes.sdl"), "-o", html_path});
  CHECK(r.code == 1);  // the errors are still errors
  const auto s = scene(test::read_file(html_path));
  CHECK(s["objects"].empty());
  CHECK(s["checks"][0]["check"] == "not run");
  std::size_t errors = 0;
  for (const auto& m : s["markers"]) {
    const std::string text = m["text"];
    CHECK_THAT(r.err, Catch::Contains(text));  // as the command line printed it
    if (m["severity"] == "error") ++errors;
  }
  CHECK(errors == 12);
  // The self-intersecting contour S0/B: its marker stands at the point the
  // error names, { 10 0 0 }, relative to the page's centre.
  bool found = false;
  const auto& c = s["center"];
  for (const auto& m : s["markers"])
    if (m["code"] == "self-intersection") {
      found = true;
      REQUIRE(!m["position"].is_null());
      CHECK(m["position"][0].get<double>() + c[0].get<double>() == Approx(10));
      CHECK(m["position"][1].get<double>() + c[1].get<double>() == Approx(0).margin(1e-9));
    }
  CHECK(found);
}

TEST_CASE("no report when the input cannot be read", "[report]") {
  TempDir dir;
  const auto html_path = (dir.path / "none.html").string();
  auto r = run_sdlc({(dir.path / "missing.sdl").string(), "-o", html_path});
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("[io-error]"));
  CHECK(!std::filesystem::exists(html_path));
}

TEST_CASE("the command line in the report is quoted for a shell", "[report]") {
  CHECK(shell_command_line("sdlc", {"a b.sdl", "-o", "x.html"}) == "sdlc 'a b.sdl' -o x.html");
  CHECK(shell_command_line("sdlc", {"it's"}) == "sdlc 'it'\\''s'");
  CHECK(shell_command_line("sdlc", {""}) == "sdlc ''");
}
