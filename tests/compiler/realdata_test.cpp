// Real contours drawn by other people's tools (../shared/realdata): every
// structure of the RT structure set compiles straight from the DICOM file
// into a mesh that passes the checker, and its enclosed volume agrees with
// the trapezoid estimate over its sections.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <regex>

#include "compiler/import/import.hpp"
#include "runtime/geometry/polygon.hpp"
#include "tests/support.hpp"
#include "tests/support_realdata.hpp"

using namespace sdl;

namespace {

const std::string kRtStruct = "RS.1.2.246.352.71.4.2088656855.2404649.20110920153449.dcm";

// Sum over consecutive sections of the mean of their contour areas times
// their spacing (holes subtracted by nesting depth).
double trapezoid_volume(const ast::File& f) {
  std::vector<std::pair<double, double>> z_area;
  for (const auto& s : f.sections) {
    std::vector<std::vector<Vec3>> rings;
    std::vector<Vec3> all;
    for (const auto& c : s.contours) {
      std::vector<Vec3> r;
      for (const auto& p : c.points) r.push_back({p.x, p.y, p.z});
      all.insert(all.end(), r.begin(), r.end());
      rings.push_back(std::move(r));
    }
    auto plane = fit_plane(all).plane;
    double area = 0;
    std::vector<std::vector<Vec2>> flat;
    for (auto& r : rings) flat.push_back(project(plane, r));
    for (std::size_t i = 0; i < flat.size(); ++i) {
      int depth = 0;
      for (std::size_t j = 0; j < flat.size(); ++j)
        if (i != j && ring_inside(flat[i], flat[j])) ++depth;
      area += (depth % 2 ? -1 : 1) * std::fabs(signed_area(flat[i]));
    }
    z_area.push_back({all.front().z, area});
  }
  double v = 0;
  for (std::size_t k = 0; k + 1 < z_area.size(); ++k)
    v += 0.5 * (z_area[k].second + z_area[k + 1].second) * std::fabs(z_area[k + 1].first - z_area[k].first);
  return v;
}

double reported(const std::string& report, const std::string& what) {
  std::smatch m;
  std::regex re("geometry: area ([0-9.e+-]+), volume ([0-9.e+-]+)");
  REQUIRE(std::regex_search(report, m, re));
  return std::stod(m[what == "area" ? 1 : 2].str());
}

}  // namespace

TEST_CASE("every RTSTRUCT structure compiles from the DICOM file into a checked mesh", "[realdata][rtstruct]") {
  const auto real = test::realdata(kRtStruct);
  if (!real) return;
  const std::string path = *real;
  DiagnosticEngine diags;
  auto structures = import_contours(path, ImportFormat::Auto, {}, diags);
  REQUIRE(structures);
  REQUIRE(structures->size() == 6);
  TempDir dir;
  for (const auto& s : *structures) {
    INFO("structure " << s.name);
    auto out = (dir.path / "mesh.ply").string();
    auto r = run_sdlc({path, "--roi", s.name, "-o", out, "--stats"});
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("mesh check: ok"));
    CHECK_THAT(r.out, Catch::Contains("genus 0"));
    if (s.sections >= 5) {
      double expected = trapezoid_volume(s.file);
      double got = reported(r.out, "volume");
      CHECK(std::fabs(got - expected) <= 0.05 * expected);
    }
  }
}

// Serial-section EM traces (Reconstruct, PyReconstruct) carry no
// correspondence worth trusting: names are per object, several traces per
// section. With --infer=auto every object of at least two sections compiles
// into a checked mesh; with five or more, its volume is within 5% of the
// trapezoid estimate unless sdlc warns of a missing trace. A one-section
// object becomes a slab of the series' section thickness (--lone=auto under
// --infer, with a warning); with --lone=skip it makes no surface and says so.
TEST_CASE("every Reconstruct and PyReconstruct object compiles with --infer=auto", "[realdata][infer]") {
  TempDir dir;
  for (const std::string rel : {"bezier_bunny/bezier_bunny.ser", "class_series.jser"}) {
    const auto real = test::realdata(rel);
    if (!real) continue;
    const std::string path = *real;
    DiagnosticEngine diags;
    auto structures = import_contours(path, ImportFormat::Auto, {}, diags);
    REQUIRE(structures);
    for (const auto& s : *structures) {
      INFO(rel << " object " << s.name << " (" << s.sections << " sections)");
      auto out = (dir.path / "mesh.ply").string();
      auto r = run_sdlc({path, "--roi", s.name, "--infer=auto", "-o", out, "--stats"});
      if (s.sections < 2) {
        // Under --infer the default --lone=auto makes it a slab of the
        // series' section thickness, with a warning; --lone=skip leaves it
        // out, and then there is nothing to mesh.
        auto skip = run_sdlc({path, "--roi", s.name, "--infer=auto", "--lone=skip", "-o", out, "--stats"});
        CHECK(skip.code == 1);
        CHECK_THAT(skip.err, Catch::Contains("nothing to mesh") && Catch::Contains("[nothing-to-mesh]"));
        CHECK_THAT(r.err, Catch::Contains("[auto-slab]"));
        const auto& slab = r;
        CHECK(slab.code == 0);
        CHECK_THAT(slab.out, Catch::Contains("mesh check: ok") && Catch::Contains("genus 0"));
        REQUIRE(s.sections == 1);
        REQUIRE(s.file.sections.front().contours.size() == 1);
        std::vector<Vec3> ring;
        for (const auto& p : s.file.sections.front().contours.front().points) ring.push_back({p.x, p.y, p.z});
        const double area = std::fabs(signed_area(project(fit_plane(ring).plane, ring)));
        CHECK(reported(slab.out, "volume") == Approx(area * 0.05).epsilon(1e-5));  // printed to 6 digits
        continue;
      }
      CHECK(r.code == 0);
      CHECK_THAT(r.out, Catch::Contains("mesh check: ok"));
      if (s.sections >= 5) {
        double expected = trapezoid_volume(s.file);
        double got = reported(r.out, "volume");
        INFO("mesh volume " << got << ", trapezoid estimate " << expected);
        // Where sdlc finds a trace missing (d03sp12: its body is traced in
        // s0041 and s0043 but not in s0042), the mesh closes both ends flat
        // while the estimate tapers them over the missing section: 10% there.
        const bool gap = r.err.find("[infer-gap]") != std::string::npos;
        CHECK(std::fabs(got - expected) <= (gap ? 0.10 : 0.05) * expected);
        CHECK(gap == (s.name == "d03sp12"));
      }
    }
  }
}

// The phantom was planned in Varian Eclipse; SlicerRT's public test data
// holds the volumes Eclipse, SlicerRT and CERR report for its structures.
// CERR gives each end contour half a slice of thickness: with
// --ends=half-slab sdlc lands within 0.5% of CERR on every structure.
TEST_CASE("--ends=half-slab volumes of the RT phantom agree with CERR's", "[realdata][rtstruct][half_slab]") {
  const auto real = test::realdata(kRtStruct);
  if (!real) return;
  const std::map<std::string, double> cerr_cc = {{"BODY", 10698.04},          {"Bladder", 117.671},
                                                 {"Femoral Head Lt", 49.376}, {"Femoral Head RT", 50.361},
                                                 {"PTV", 49.214},             {"Rectum", 30.663}};
  TempDir dir;
  const std::string out = (dir.path / "mesh.ply").string();
  for (const auto& [roi, cc] : cerr_cc) {
    INFO(roi << ": CERR " << cc << " cc");
    auto contour = run_sdlc({*real, "--roi", roi, "-o", out, "--stats"});
    auto half = run_sdlc({*real, "--roi", roi, "-o", out, "--stats", "--ends=half-slab"});
    REQUIRE(contour.code == 0);
    REQUIRE(half.code == 0);
    CHECK_THAT(half.out, Catch::Contains("mesh check: ok") && Catch::Contains("ends: half-slab"));
    CHECK_THAT(half.err, Catch::Contains("[half-slab-ends]"));
    const double v0 = reported(contour.out, "volume") / 1000, v1 = reported(half.out, "volume") / 1000;  // mm3 to cc
    INFO("sdlc: contour " << v0 << " cc, half-slab " << v1 << " cc");
    CHECK(std::fabs(v1 - cc) <= 0.005 * cc);
    CHECK(v0 < v1);
  }
}
