// `sdlc SERIES --all -o DIR/`: one mesh per object, the same bytes as
// compiling that object alone, a measurements table, failures reported and
// passed over, shards that merge into the whole series' table.
#include <catch2/catch.hpp>
#include <algorithm>
#include <map>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "compiler/batch.hpp"
#include "compiler/import/import.hpp"
#include "tests/support.hpp"
#include "tests/support_realdata.hpp"

using namespace sdl;
namespace fs = std::filesystem;

namespace {

// A PyReconstruct series of three sections. Objects: squares at their own
// place in sections 1-3, except "lone", traced in section 2 only, which
// makes no surface and fails. The importer lists objects by name, byte-wise:
// B_C, alpha, b/c, delta, eps, lone.
std::string square(double x0, double size) {
  auto s = [](double v) { return fmt::format("{}", v); };
  return "{\"x\": [" + s(x0) + ", " + s(x0 + size) + ", " + s(x0 + size) + ", " + s(x0) + "], \"y\": [0, 0, " +
         s(size) + ", " + s(size) + "], \"closed\": true, \"negative\": false}";
}

std::string series_jser() {
  const std::vector<std::pair<std::string, double>> objects = {
      {"alpha", 0}, {"b/c", 10}, {"B_C", 20}, {"lone", 30}, {"delta", 40}, {"eps", 50}};
  std::string text = R"({"t.ser": {"sections": {"1": "t.1", "2": "t.2", "3": "t.3"}, "alignment": "default"})";
  for (int k = 1; k <= 3; ++k) {
    std::string contours;
    for (const auto& [name, x] : objects) {
      if (name == "lone" && k != 2) continue;
      contours += (contours.empty() ? "" : ", ") + ("\"" + name + "\": [" + square(x, 4 + k) + "]");
    }
    text += fmt::format(R"(, "t.{}": {{"thickness": 0.05, "tforms": {{"default": [1, 0, 0, 0, 1, 0]}}, )"
                        R"("contours": {{{}}}}})",
                        k, contours);
  }
  return text + "}";
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> v;
  std::istringstream in(line);
  for (std::string f; std::getline(in, f, ',');) v.push_back(f);
  if (!line.empty() && line.back() == ',') v.push_back("");
  return v;
}

// Rows of a measurements table by object name, each a map column -> field.
std::map<std::string, std::map<std::string, std::string>> table(const std::string& csv) {
  auto ls = lines(csv);
  REQUIRE(!ls.empty());
  auto header = fields(ls[0]);
  std::map<std::string, std::map<std::string, std::string>> rows;
  for (std::size_t i = 1; i < ls.size(); ++i) {
    auto f = fields(ls[i]);
    REQUIRE(f.size() == header.size());
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < f.size(); ++c) row[header[c]] = f[c];
    rows[row["object"]] = row;
  }
  return rows;
}

double reported(const std::string& report, int which) {
  std::smatch m;
  std::regex re("geometry: area ([0-9.e+-]+), volume ([0-9.e+-]+)");
  REQUIRE(std::regex_search(report, m, re));
  return std::stod(m[which].str());
}

}  // namespace

TEST_CASE("file names for objects are safe and unique, in order", "[batch]") {
  CHECK(safe_file_stems({"d03", "b/c", "B_C", "..", "", "a b", "b_c"}) ==
        std::vector<std::string>{"d03", "b_c", "B_C_2", "_..", "_", "a_b", "b_c_3"});
}

TEST_CASE("--shard K/N is 1-based with K at most N", "[batch]") {
  CHECK(parse_shard("1/1") == std::pair<std::size_t, std::size_t>{1, 1});
  CHECK(parse_shard("3/4") == std::pair<std::size_t, std::size_t>{3, 4});
  for (const char* bad : {"0/4", "5/4", "1/0", "1", "a/b", "1/2/3", "-1/2", "/2", "1/"}) CHECK_FALSE(parse_shard(bad));
}

TEST_CASE("--all compiles every object as it compiles alone, passes over a failure, and tabulates", "[batch]") {
  TempDir dir;
  const auto input = dir.write("t.jser", series_jser());
  const auto out = (dir.path / "out").string() + "/";
  auto r = run_sdlc({input, "--all", "-o", out});
  INFO(r.err);
  CHECK(r.code == 1);  // "lone" failed
  CHECK_THAT(r.err, Catch::Contains("#lone:") && Catch::Contains("nothing to mesh") &&
                        Catch::Contains("5 of 6 objects compiled; 1 failed: lone"));

  auto rows = table(test::read_file(out + "measurements.csv"));
  REQUIRE(rows.size() == 6);
  CHECK(rows["lone"]["status"] == "failed");
  CHECK(rows["lone"]["file"].empty());
  CHECK(rows["lone"]["volume"].empty());
  CHECK_FALSE(fs::exists(out + "lone.ply"));
  CHECK(rows["B_C"]["file"] == "B_C.ply");
  CHECK(rows["b/c"]["file"] == "b_c_2.ply");  // b_c is B_C on a case-insensitive file system
  for (const char* name : {"alpha", "b/c", "B_C", "delta", "eps"}) {
    INFO("object " << name);
    auto row = rows[name];
    CHECK(row["status"] == "ok");
    CHECK(row["units"] == "um");
    CHECK(row["sections"] == "3");
    CHECK(row["contours"] == "3");
    CHECK(row["points"] == "12");
    CHECK(row["genus"] == "0");
    CHECK(row["components"] == "1");
    CHECK(row["added_points"] == "0");
    // The same bytes and figures as compiling the object alone.
    const auto alone = (dir.path / "alone.ply").string();
    auto single = run_sdlc({input, "--roi", name, "-o", alone, "--stats"});
    REQUIRE(single.code == 0);
    CHECK(test::read_file(alone) == test::read_file(out + row.at("file")));
    CHECK(std::stod(row.at("area")) == Approx(reported(single.out, 1)).epsilon(1e-5));
    CHECK(std::stod(row.at("volume")) == Approx(reported(single.out, 2)).epsilon(1e-5));
  }
  // alpha's frustum: squares 5, 6, 7 wide, 0.05 apart.
  auto frustum = [](double a, double b) { return 0.05 / 3 * (a * a + a * b + b * b); };
  CHECK(std::stod(rows["alpha"]["volume"]) == Approx(frustum(5, 6) + frustum(6, 7)));
}

TEST_CASE("--all gives the same meshes and table on one thread as on several", "[batch]") {
  TempDir dir;
  const auto input = dir.write("t.jser", series_jser());
  auto a = run_sdlc({input, "--all", "-j", "1", "-o", (dir.path / "a").string()});
  auto b = run_sdlc({input, "--all", "-j", "3", "-o", (dir.path / "b").string()});
  CHECK(a.err.substr(0, a.err.rfind("measurements in")) == b.err.substr(0, b.err.rfind("measurements in")));
  for (const auto& e : fs::directory_iterator(dir.path / "a"))
    CHECK(test::read_file(e.path().string()) == test::read_file((dir.path / "b" / e.path().filename()).string()));
}

TEST_CASE("shards take every N-th object and their tables merge into the whole series'", "[batch]") {
  TempDir dir;
  const auto input = dir.write("t.jser", series_jser());
  const auto out = (dir.path / "out").string() + "/";
  run_sdlc({input, "--all", "-o", (dir.path / "whole").string() + "/"});
  const auto whole = lines(test::read_file((dir.path / "whole" / "measurements.csv").string()));
  std::vector<std::string> merged;
  for (int k = 1; k <= 4; ++k) {
    auto r = run_sdlc({input, "--all", "--shard", fmt::format("{}/4", k), "-o", out});
    INFO(r.err);
    auto shard = lines(test::read_file(out + fmt::format("measurements-{}-of-4.csv", k)));
    REQUIRE(!shard.empty());
    CHECK(shard[0] == whole[0]);  // every shard writes the header
    // Objects k-1, k-1+4 (0-based): B_C and eps, alpha and lone (which fails), b/c, delta.
    CHECK(shard.size() == (k <= 2 ? 3u : 2u));
    CHECK(r.code == (k == 2 ? 1 : 0));
    merged.insert(merged.end(), shard.begin() + 1, shard.end());
  }
  // Sorted by index (the first column), the rows are the whole series' rows.
  std::sort(merged.begin(), merged.end(),
            [](const std::string& a, const std::string& b) { return std::stoul(a) < std::stoul(b); });
  CHECK(merged == std::vector<std::string>(whole.begin() + 1, whole.end()));
  // Meshes land under the same names as in the whole run.
  for (const auto& e : fs::directory_iterator(dir.path / "whole"))
    if (e.path().extension() == ".ply") CHECK(fs::exists(out + e.path().filename().string()));
}

TEST_CASE("--stats-format=json prints the table on standard output", "[batch]") {
  TempDir dir;
  const auto input = dir.write("t.jser", series_jser());
  auto r = run_sdlc({input, "--all", "--emit=none", "--stats-format=json", "-o", (dir.path / "o").string()});
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Catch::StartsWith("[\n {\"index\":0,\"object\":\"B_C\",\"file\":\"\",\"units\":\"um\","
                                      "\"sections\":3,\"contours\":3,\"points\":12,\"triangles\":"));
  CHECK_THAT(r.out, Catch::Contains("{\"index\":5,\"object\":\"lone\",\"file\":\"\",\"units\":\"um\",\"sections\":1,"
                                    "\"contours\":1,\"points\":4,\"triangles\":null,\"area\":null,\"volume\":null,"
                                    "\"components\":null,\"genus\":null,\"repairs\":0,\"added_points\":null,"
                                    "\"ends\":\"contour\",\"status\":\"failed\"}"));
  // --emit=none: the table only.
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path / "o")) ++files;
  CHECK(files == 1);
  // With --lone=slab every object compiles, and the slab's added points are counted.
  auto slab = run_sdlc({input, "--all", "--lone=slab", "--stats", "-o", (dir.path / "s").string()});
  CHECK(slab.code == 0);
  auto rows = table(slab.out);
  CHECK(rows["lone"]["status"] == "ok");
  CHECK(rows["lone"]["added_points"] == "4");
  CHECK(rows["lone"]["repairs"] == "1");  // the lone-slab remark
  CHECK(std::stod(rows["lone"]["volume"]) == Approx(6 * 6 * 0.05));
}

TEST_CASE("--all and --shard refuse what they cannot do", "[batch]") {
  TempDir dir;
  const auto input = dir.write("t.jser", series_jser());
  const auto sdl = test::example("tube.sdl");
  auto refused = [](const RunResult& r, const std::string& what) {
    INFO(r.err);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains(what));
  };
  refused(run_sdlc({sdl, "--all", "-o", "x/"}), "'" + sdl + "' is SDL, one object: compile it without --all");
  refused(run_sdlc({input, "--all"}), "give a folder, -o DIR/");
  refused(run_sdlc({input, "--all", "-o", "-"}), "give a folder, -o DIR/");
  refused(run_sdlc({input, "--all", "--roi", "alpha", "-o", "x/"}), "give one of them");
  refused(run_sdlc({input, "--all", "--emit=sdl", "-o", "x/"}), "--all writes meshes");
  refused(run_sdlc({input, "--all", "--stop-after=normalize", "-o", "x/"}), "not --all");
  refused(run_sdlc({input, "--all", "--shard", "5/4", "-o", "x/"}), "--shard 5/4: expected K/N");
  refused(run_sdlc({input, "--shard", "1/4", "-o", "x.ply"}), "add --all");
  refused(run_sdlc({input, "--stats-format=json", "-o", "x.ply"}), "add --all");
  CHECK_FALSE(fs::exists("x"));
}

TEST_CASE("sdlc import FILE --all is the whole-series compile", "[batch]") {
  TempDir dir;
  const auto input = dir.write("t.jser", series_jser());
  auto r = run_sdlc({"import", input, "--all", "--lone=slab", "-o", (dir.path / "m").string() + "/"});
  INFO(r.err);
  CHECK(r.code == 0);
  CHECK(fs::exists(dir.path / "m" / "alpha.ply"));
  CHECK(fs::exists(dir.path / "m" / "measurements.csv"));
}

TEST_CASE("a series that cannot be read fails before anything is written", "[batch]") {
  TempDir dir;
  const auto input = dir.write("bad.jser", "{\"t.ser\": ");
  auto r = run_sdlc({input, "--all", "-o", (dir.path / "o").string()});
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("[import-error]"));
  CHECK_FALSE(fs::exists(dir.path / "o"));
}

// The whole PyReconstruct series of ../shared/realdata: every object's mesh
// is the one its single compile writes, and the table's volumes and areas
// are its --stats figures.
TEST_CASE("the real PyReconstruct series compiles whole with --all", "[batch][realdata]") {
  const auto series = test::realdata("class_series.jser");
  if (!series) return;
  const std::string input = *series;
  TempDir dir;
  const auto out = (dir.path / "out").string() + "/";
  auto r = run_sdlc({input, "--all", "-o", out});
  INFO(r.err);
  // Test1DenShaft is traced in one section: no surface without --lone=slab.
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("7 of 8 objects compiled; 1 failed: Test1DenShaft"));
  auto rows = table(test::read_file(out + "measurements.csv"));
  DiagnosticEngine diags;
  auto structures = import_contours(input, ImportFormat::Auto, {}, diags);
  REQUIRE(structures);
  REQUIRE(rows.size() == structures->size());
  for (const auto& s : *structures) {
    INFO("object " << s.name);
    const auto& row = rows.at(s.name);
    const auto alone = (dir.path / "alone.ply").string();
    auto single = run_sdlc({input, "--roi", s.name, "-o", alone, "--stats"});
    CHECK(row.at("status") == (single.code == 0 ? "ok" : "failed"));
    if (single.code != 0) continue;
    CHECK(test::read_file(alone) == test::read_file(out + row.at("file")));
    CHECK(std::stod(row.at("area")) == Approx(reported(single.out, 1)).epsilon(1e-5));
    CHECK(std::stod(row.at("volume")) == Approx(reported(single.out, 2)).epsilon(1e-5));
  }
}

TEST_CASE("--all with --diagnostics-format=json prints every object's diagnostics as one array", "[batch]") {
  TempDir dir;
  const auto input = dir.write("t.jser", series_jser());
  auto r = run_sdlc({input, "--all", "--diagnostics-format=json", "-o", (dir.path / "o").string()});
  CHECK(r.code == 1);
  auto diags = nlohmann::json::parse(r.err);
  REQUIRE(diags.is_array());
  std::size_t errors = 0;
  for (const auto& d : diags)
    if (d["severity"] == "error") {
      ++errors;
      CHECK(d["code"] == "nothing-to-mesh");
      CHECK_THAT(d["message"].get<std::string>(), Catch::Contains("t.jser#lone"));
    }
  CHECK(errors == 1);
  // The importer's warnings come first, in the same array.
  TempDir bad;
  auto text = series_jser();
  text.replace(text.find("\"closed\": true"), 14, "\"closed\": false");  // B_C's first trace is open
  const auto open_input = bad.write("t.jser", text);
  auto w = run_sdlc({open_input, "--all", "--diagnostics-format=json", "-o", (bad.path / "o").string()});
  auto wd = nlohmann::json::parse(w.err);
  REQUIRE(!wd.empty());
  CHECK(wd[0]["code"] == "import-skipped");
}
