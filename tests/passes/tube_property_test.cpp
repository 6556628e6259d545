// Property tests over generated tubes, compiled from SDL text by the real
// driver and by the pass pipeline: for every shape, orientation, scale,
// metric and search, the mesh is closed, manifold, outward, free of
// self-intersections, genus 0, made of exactly the data points, with
// Σ(m + n) tiling triangles plus n - 2 per cap; and volumes match geometry.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <tuple>

#include "compiler/pipeline.hpp"
#include "grammar/parser.hpp"
#include "runtime/mesh/mesh_io.hpp"
#include "support.hpp"
#include "support_pipeline.hpp"
#include "support_shapes.hpp"

using namespace sdl;
using test::Shape;

namespace {

bool less(Vec3 a, Vec3 b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); }

std::vector<Vec3> sorted(std::vector<Vec3> v) {
  std::sort(v.begin(), v.end(), less);
  return v;
}

// Shoelace area of a ring in its z plane.
double area_xy(const std::vector<Vec3>& ring) {
  double a = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec3 p = ring[i], q = ring[(i + 1) % ring.size()];
    a += p.x * q.y - q.x * p.y;
  }
  return std::abs(a) / 2;
}

// The driver's binary PLY read back: checked and returned.
Mesh compile_with_driver(const Shape& shape, const std::vector<std::string>& extra) {
  std::vector<std::string> args{"-", "-o", "-", "--emit=ply"};
  args.insert(args.end(), extra.begin(), extra.end());
  const RunResult r = run_sdlc(args, test::to_sdl(shape));
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.err.empty());  // no warning: these tubes tile without folds
  std::string error;
  auto mesh = read_ply(r.out, error);
  INFO(error);
  REQUIRE(mesh);
  return *mesh;
}

// The same input through the pass pipeline, for the vertex origins.
void check_origins(const Shape& shape, const CompileOptions& options) {
  PipelineOptions pipeline;
  pipeline.verify_each = true;
  const test::Compiled c = test::compile_in_process(test::to_sdl(shape), options, pipeline);
  INFO(c.diagnostics);
  REQUIRE(c.ok);
  const Mesh mesh = compact_mesh(c.unit.stack.mesh);
  CHECK(mesh.added_vertex_count() == 0);
  REQUIRE(mesh.positions.size() == shape.points());
  std::size_t mismatched = 0;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const VertexOrigin o = mesh.origins[v];
    if (o.section >= shape.sections.size() || o.contour != 0 || o.point >= shape.sections[o.section].size() ||
        !(shape.sections[o.section][o.point] == mesh.positions[v]))
      ++mismatched;
  }
  CHECK(mismatched == 0);
}

void check_tube(const Shape& shape, const std::vector<std::string>& extra, const CompileOptions& options) {
  const Mesh mesh = compile_with_driver(shape, extra);
  const MeshReport report = check_mesh(mesh);
  INFO(format_report(report));
  CHECK(report.ok());
  CHECK(report.self_intersections_checked);
  CHECK(report.self_intersections == 0);
  CHECK(report.boundary_edges == 0);
  CHECK(report.components == 1);
  CHECK(report.genus == 0);
  CHECK(report.volume > 0);
  CHECK(mesh.positions.size() == shape.points());
  CHECK(mesh.triangles.size() == shape.expected_triangles());
  // Every vertex is a data point, each once.
  std::vector<Vec3> data;
  for (const auto& ring : shape.sections) data.insert(data.end(), ring.begin(), ring.end());
  CHECK(sorted(mesh.positions) == sorted(data));
  check_origins(shape, options);
}

std::vector<Shape> shapes() {
  return {
      test::cylinder(24, 6, 2, 5),
      test::sliced_ellipsoid(20, 9, 3, 2, 4),
      test::twisted(16, 8, 0.25),
      test::bent(16, 9, 6),
      test::oblique(16, 6, 8),  // centres 4 radii apart per section, sections 0.5 apart
      test::small_over_large(40, 6),
      test::mixed_counts(8, 200, 4),
  };
}

}  // namespace

TEST_CASE("generated tubes compile to valid closed meshes of their data points", "[tube][property]") {
  const std::pair<const char*, TilingMetric> metrics[] = {
      {"area", TilingMetric::Area}, {"span", TilingMetric::SpanLength}, {"volume", TilingMetric::Volume}};
  const std::pair<const char*, TilingSearch> searches[] = {{"exact", TilingSearch::Exact},
                                                           {"fixed-start", TilingSearch::FixedStart}};
  for (const Shape& base : shapes())
    for (double scale : {1e-6, 1.0, 1e6})
      for (bool clockwise : {false, true}) {
        const Shape shape = clockwise ? test::reversed(test::scaled(base, scale)) : test::scaled(base, scale);
        for (const auto& [metric_arg, metric] : metrics)
          for (const auto& [search_arg, search] : searches) {
            INFO(fmt::format("{} at scale {}{}, --metric={} --search={}", base.name, scale,
                             clockwise ? ", clockwise" : "", metric_arg, search_arg));
            CompileOptions options;
            options.tiling.metric = metric;
            options.tiling.search = search;
            check_tube(shape, {fmt::format("--metric={}", metric_arg), fmt::format("--search={}", search_arg)},
                       options);
          }
      }
}

TEST_CASE("a finely sampled cylinder encloses pi r^2 h", "[tube][property]") {
  for (double scale : {1e-6, 1.0, 1e6}) {
    const double r = 3 * scale, h = 10 * scale;
    const Shape shape = test::cylinder(256, 20, r, h);
    const MeshReport report = check_mesh(compile_with_driver(shape, {}));
    REQUIRE(report.ok());
    const double exact = std::numbers::pi * r * r * h;
    INFO(fmt::format("scale {}: volume {} vs pi r^2 h {}", scale, report.volume, exact));
    CHECK(std::abs(report.volume - exact) <= 0.005 * exact);
  }
}

TEST_CASE("a sliced ellipsoid's volume is close to the trapezoid estimate", "[tube][property]") {
  for (double scale : {1e-6, 1.0, 1e6}) {
    const Shape shape = test::scaled(test::sliced_ellipsoid(64, 16, 3, 2, 4), scale);
    const MeshReport report = check_mesh(compile_with_driver(shape, {}));
    REQUIRE(report.ok());
    double trapezoid = 0, frustum = 0;
    for (std::size_t k = 0; k + 1 < shape.sections.size(); ++k) {
      const double a = area_xy(shape.sections[k]), b = area_xy(shape.sections[k + 1]);
      const double h = shape.sections[k + 1][0].z - shape.sections[k][0].z;
      trapezoid += h * (a + b) / 2;
      frustum += h * (a + b + std::sqrt(a * b)) / 3;
    }
    INFO(fmt::format("scale {}: volume {} vs trapezoid estimate {}, frustums {}", scale, report.volume, trapezoid,
                     frustum));
    CHECK(std::abs(report.volume - trapezoid) <= 0.01 * trapezoid);
    // Similar concentric ellipses with as many points: the optimal band
    // joins point i to point i, a polyhedral frustum, exactly.
    CHECK(std::abs(report.volume - frustum) <= 1e-9 * frustum);
  }
}
