// Contract of passes/surface/cap_ends.cpp on hand-built stacks: which contours get
// caps, which way each cap faces, what the triangles record, and that a
// contour that cannot be triangulated is reported and skipped.
#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "passes/pass.hpp"
#include "runtime/geometry/polygon.hpp"

using namespace sdl;

namespace {

Vec3 rotate_x(Vec3 p, double a) {
  return {p.x, std::cos(a) * p.y - std::sin(a) * p.z, std::sin(a) * p.y + std::cos(a) * p.z};
}

// A wobbly 2D ring (simple, counter-clockwise), lifted to height z and tilted.
std::vector<Vec3> ring3(std::size_t n, double z, double tilt, double scale = 1) {
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    const double r = scale * (1 + 0.3 * std::cos(3 * t));
    pts.push_back(rotate_x({r * std::cos(t), r * std::sin(t), scale * z}, tilt));
  }
  return pts;
}

// Appends a section with one contour per ring, following the contract of
// the passes before cap-ends: unit normal toward up, contours CCW in (u, v),
// points are mesh vertices first_vertex + i.
void add_section(Unit& unit, const std::string& name, const std::vector<std::vector<Vec3>>& rings,
                 std::uint32_t tube = 0) {
  ir::Stack& st = unit.stack;
  ir::Section s;
  s.name = name;
  std::vector<Vec3> all;
  for (const auto& r : rings) all.insert(all.end(), r.begin(), r.end());
  s.plane = fit_plane(all).plane;
  if (dot(s.plane.normal, st.up) < 0) {
    s.plane.normal = -s.plane.normal;
    s.plane.v = -s.plane.v;  // keep cross(u, v) == normal
  }
  const auto k = static_cast<std::uint32_t>(st.sections.size());
  for (std::size_t c = 0; c < rings.size(); ++c) {
    ir::Contour contour;
    contour.name = fmt::format("C{}", c);  // not "C" + to_string: GCC 12 -Wrestrict false positive
    contour.points.assign(rings[c].begin(), rings[c].end());
    if (signed_area(project(s.plane, contour.points)) < 0)
      std::reverse(contour.points.begin(), contour.points.end());
    contour.first_vertex = static_cast<std::uint32_t>(st.mesh.positions.size());
    contour.tube = tube + static_cast<std::uint32_t>(c);
    for (std::uint32_t i = 0; i < contour.points.size(); ++i)
      st.mesh.add_vertex(contour.points[i], {k, static_cast<std::uint32_t>(c), i});
    s.contours.push_back(std::move(contour));
  }
  st.sections.push_back(std::move(s));
}

Vec3 face_normal(const Mesh& m, const Triangle& t) {
  return cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
}

double face_area(const Mesh& m, const Triangle& t) { return 0.5 * norm(face_normal(m, t)); }

struct CapCount {
  std::size_t up = 0, down = 0;
};

// Cap triangles of one contour, by facing relative to its section normal.
CapCount caps_of(const Unit& u, std::uint32_t section, std::uint32_t contour) {
  const Mesh& m = u.stack.mesh;
  const ir::Section& s = u.stack.sections[section];
  const ir::Contour& c = s.contours[contour];
  CapCount n;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const Triangle& t = m.triangles[i];
    if (t[0] < c.first_vertex || t[0] >= c.first_vertex + c.points.size()) continue;
    const TriangleOrigin& o = m.triangle_origins[i];
    CHECK(o.pass == TrianglePass::Cap);
    CHECK(o.tube == c.tube);
    CHECK(o.section_pair == section);
    const double d = dot(face_normal(m, t), s.plane.normal);
    (d > 0 ? n.up : n.down) += 1;
  }
  return n;
}

}  // namespace

TEST_CASE("cap-ends closes a lone contour on both sides", "[passes][cap]") {
  for (double scale : {1e-6, 1.0, 1e6}) {
    INFO("scale " << scale);
    Unit unit;
    add_section(unit, "S0", {ring3(40, 0.5, 0.4, scale)}, 3);
    const std::size_t vertices = unit.stack.mesh.positions.size();
    DiagnosticEngine diags;
    run_cap_ends(unit, CompileOptions{}, diags);
    const Mesh& m = unit.stack.mesh;
    CHECK(diags.diagnostics().empty());
    CHECK(m.positions.size() == vertices);  // never adds a vertex
    CHECK(m.added_vertex_count() == 0);
    REQUIRE(m.triangles.size() == 2 * (40 - 2));
    const CapCount n = caps_of(unit, 0, 0);
    CHECK(n.up == 38);
    CHECK(n.down == 38);
    // The two caps together are a closed two-sided disk: every directed edge
    // is used as often as its reverse, and each side's area is the polygon's.
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    double up_area = 0, down_area = 0;
    for (const Triangle& t : m.triangles) {
      for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
      const bool up = dot(face_normal(m, t), unit.stack.sections[0].plane.normal) > 0;
      (up ? up_area : down_area) += face_area(m, t);
    }
    for (const auto& [e, k] : edges) {
      const bool boundary = (e.second + 40 - e.first) % 40 == 1 || (e.first + 40 - e.second) % 40 == 1;
      CHECK(k == (boundary ? 1 : 2));
      const auto back = edges.find({e.second, e.first});
      CHECK((back != edges.end() && back->second == k));
    }
    const ir::Section& s = unit.stack.sections[0];
    const double area = signed_area(project(s.plane, s.contours[0].points));
    CHECK(area > 0);
    CHECK(up_area == Approx(area).epsilon(1e-9));
    CHECK(down_area == Approx(area).epsilon(1e-9));
  }
}

TEST_CASE("cap-ends caps only the ends that links leave open", "[passes][cap]") {
  // S0: C0 (linked up), C1 (alone). S1: C0 (linked down). S2: C0 (linked down
  // from S1 too, through a second link).
  Unit unit;
  add_section(unit, "S0", {ring3(20, 0, 0.1), ring3(16, 0, 0.1, 0.2)});
  // Keep C1 apart from C0 so the test data stays sensible.
  for (Vec3& p : unit.stack.sections[0].contours[1].points) p = p + Vec3{5, 0, 0};
  for (std::uint32_t i = 0; i < 16; ++i)
    unit.stack.mesh.positions[unit.stack.sections[0].contours[1].first_vertex + i] =
        unit.stack.sections[0].contours[1].points[i];
  add_section(unit, "S1", {ring3(24, 1, 0.1)});
  add_section(unit, "S2", {ring3(18, 2, 0.1)});
  unit.stack.links.push_back({0, {0}, {0}, 0, {}, {}});
  unit.stack.links.push_back({1, {0}, {0}, 0, {}, {}});
  DiagnosticEngine diags;
  run_cap_ends(unit, CompileOptions{}, diags);
  CHECK(diags.diagnostics().empty());
  const CapCount s0c0 = caps_of(unit, 0, 0), s0c1 = caps_of(unit, 0, 1);
  const CapCount s1c0 = caps_of(unit, 1, 0), s2c0 = caps_of(unit, 2, 0);
  CHECK((s0c0.up == 0 && s0c0.down == 18));   // bottom of the tube faces down
  CHECK((s0c1.up == 14 && s0c1.down == 14));  // a contour in no link: both ends
  CHECK((s1c0.up == 0 && s1c0.down == 0));    // the middle of a tube
  CHECK((s2c0.up == 16 && s2c0.down == 0));   // top of the tube faces up
  CHECK(unit.stack.mesh.triangles.size() == 18 + 28 + 16);
}

TEST_CASE("cap-ends adds nothing with --caps=none", "[passes][cap]") {
  Unit unit;
  add_section(unit, "S0", {ring3(12, 0, 0)});
  CompileOptions options;
  options.caps = CapMode::None;
  DiagnosticEngine diags;
  run_cap_ends(unit, options, diags);
  CHECK(unit.stack.mesh.triangles.empty());
  CHECK(diags.diagnostics().empty());
}

TEST_CASE("cap-ends reports a contour it cannot triangulate and skips it", "[passes][cap]") {
  SourceFile file("bow.sdl", "{ SECTION S1 2\n  { CONTOUR C0 4 {0 0 0} {1 1 0} {1 0 0} {0 1 0} }\n  ...\n}\n");
  Unit unit;
  unit.source = &file;
  unit.stack.source = &file;
  add_section(unit, "S1", {ring3(10, 0, 0), {{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}}});
  unit.stack.sections[0].contours[0].name = "Good";
  ir::Contour& bow = unit.stack.sections[0].contours[1];
  bow.name = "C0";  // the name the message must carry
  bow.range = {&file, {17, 66}};
  bow.points = {{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}};  // keep the file's order
  bow.point_offsets = {31, 39, 47, 55};
  bow.file_index = {0, 1, 2, 3};
  for (std::uint32_t i = 0; i < 4; ++i) unit.stack.mesh.positions[bow.first_vertex + i] = bow.points[i];
  DiagnosticEngine diags;
  run_cap_ends(unit, CompileOptions{}, diags);
  REQUIRE(diags.diagnostics().size() == 1);
  const Diagnostic& d = diags.diagnostics()[0];
  CHECK(d.kind == DiagKind::MeshInvalid);
  CHECK(d.severity == Severity::Error);
  CHECK(d.message.find("S1/C0") != std::string::npos);
  CHECK(d.range.span == Span{17, 66});
  REQUIRE(d.notes.size() == 1);
  CHECK(d.notes[0].message ==
        "the edge from point 0 to point 1 meets the edge from point 2 to point 3");
  CHECK(d.notes[0].range.span.begin == 47);
  // The good contour is still capped; the bow tie gets nothing.
  CHECK(unit.stack.mesh.triangles.size() == 2 * (10 - 2));
  for (const Triangle& t : unit.stack.mesh.triangles)
    for (std::uint32_t v : t) CHECK(v < bow.first_vertex);
}
