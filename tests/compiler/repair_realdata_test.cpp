// The two real inputs issue 12 starts from (../shared/realdata), as other
// tools export them: both are refused without --repair and compile into
// checked meshes with it.
#include <catch2/catch.hpp>

#include "compiler/import/import.hpp"
#include "grammar/printer.hpp"
#include "tests/support.hpp"
#include "tests/support_realdata.hpp"

using namespace sdl;

namespace {

// The object of the real PyReconstruct series, or nullopt (skipped) when it is absent.
std::optional<ImportedStructure> object(const std::string& name) {
  const auto series = test::realdata("class_series.jser");
  if (!series) return std::nullopt;
  DiagnosticEngine diags;
  ImportOptions o;
  o.select = name;
  auto structures = import_contours(*series, ImportFormat::Auto, o, diags);
  REQUIRE(structures);
  REQUIRE(structures->size() == 1);
  return structures->front();
}

}  // namespace

TEST_CASE("d03sp12 with the doubled-back point of its z = 2.05 trace restored compiles with --repair=auto",
          "[realdata][repair]") {
  auto s = object("d03sp12");
  if (!s) return;
  // sdlc's importer drops the trace's first point and its revisit of the
  // second; other tools write all 46: p0, p1, ..., p44, p1.
  auto& sec = *std::find_if(s->file.sections.begin(), s->file.sections.end(),
                            [](const ast::Section& x) { return x.name.text == "s0041"; });
  auto& c = *std::find_if(sec.contours.begin(), sec.contours.end(),
                          [](const ast::Contour& x) { return x.points.size() == 44; });
  REQUIRE(c.points.back().x == 12.55153928);
  const double z = c.points.back().z;
  c.points.insert(c.points.begin(), {ast::Point{12.542643779999999, 23.621342999999996, z, {}},
                                     ast::Point{12.55153928, 23.6102237, z, {}}});
  c.count.reset();
  TempDir dir;
  auto in = dir.write("d03sp12.sdl", print_sdl(s->file));
  auto out = (dir.path / "mesh.ply").string();
  auto strict = run_sdlc({in, "--infer=auto", "--repair=none", "-o", out});
  CHECK(strict.code == 1);
  CHECK_THAT(strict.err, Catch::Contains("[self-intersection]"));
  auto r = run_sdlc({in, "--infer=auto", "-o", out, "--stats"});
  INFO(r.err);
  CHECK(r.code == 0);
  CHECK_THAT(r.err, Catch::Contains("contour s0041/d03sp12_2 crosses or touches itself") &&
                        Catch::Contains("[repaired-contour]"));
  CHECK_THAT(r.out, Catch::Contains("mesh check: ok"));
}

TEST_CASE("d03 and its spines in one file compile into one checked surface with --infer=auto", "[realdata][repair]") {
  // Sections of the same number merged: the spines are traced over the shaft.
  auto d03 = object("d03");
  if (!d03) return;
  for (const char* spine : {"d03sp12", "d03sp13", "d03sp14"}) {
    auto sp = object(spine);
    for (auto& s : sp->file.sections) {
      auto it = std::find_if(d03->file.sections.begin(), d03->file.sections.end(),
                             [&](const ast::Section& x) { return x.name.text == s.name.text; });
      REQUIRE(it != d03->file.sections.end());
      for (auto& c : s.contours) it->contours.push_back(c);
      it->count.reset();
    }
  }
  TempDir dir;
  auto in = dir.write("d03_spines.sdl", print_sdl(d03->file));
  auto out = (dir.path / "mesh.ply").string();
  auto strict = run_sdlc({in, "--infer=auto", "--repair=none", "-o", out});
  CHECK(strict.code == 1);
  CHECK_THAT(strict.err, Catch::Contains("[contours-overlap]"));
  auto r = run_sdlc({in, "--infer=auto", "-o", out, "--stats"});
  INFO(r.err);
  CHECK(r.code == 0);
  CHECK_THAT(r.err, Catch::Contains("[merged-contours]"));
  CHECK_THAT(r.out, Catch::Contains("mesh check: ok"));
}
