// fit-surface: the paper's fourth step, fitting a smooth surface to the
// checked flat mesh. --fit=interpolating subdivides it --fit-levels times by
// the modified butterfly scheme (every data point stays bit for bit where it
// is; the saddles at composites and canyons rise between the sections),
// --fit=approximating by Loop's scheme (for noisy traces: the data points
// move too). The rim of each flat cap is a crease unless --fit-caps=smooth,
// so caps stay planar; with --fit-caps=dome (the default) a cap whose last
// band narrows toward it as a closing solid's does rises to a dome beyond
// its section (runtime/mesh/cap_domes.hpp). Canyon floors are smooth: that
// is where the fitting decides the saddle. Elsewhere new points keep to
// their layer height (runtime/mesh/subdivision.hpp), which keeps a stack
// layered for the checker's linear proof; the bands of section pairs where
// a tube branches are exempt too, so the saddle can move off the sections.
// Then the checker runs on the fitted mesh. Where it finds triangles that
// intersect, the points around every crossing pair are blended back toward
// their linear (flat) positions, halfway twice and then all the way, the
// moved triangles re-tested (runtime/mesh/moving_check.hpp) until none
// cross, and the checker has the last word; if rounds run out, every point
// goes back (the flat mesh, subdivided) and a warning says so. Reads: the
// mesh, its triangle origins, verify-mesh's report. Writes: the mesh
// (vertices added, flagged), its normals with --normals, mesh_report
// (fitted) and flat_report.
#include <algorithm>
#include <limits>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "passes/pass.hpp"
#include "runtime/mesh/cap_domes.hpp"
#include "runtime/mesh/moving_check.hpp"
#include "runtime/mesh/subdivision.hpp"

namespace sdl {
namespace {

// Rounds of local blending before giving up. Each round settles every
// crossing pair the checker names (it names them all), and from the third
// round on a point near a crossing goes all the way back, so the rounds end
// when the crossings do; the bound only guards against a checker surprise.
constexpr int kLocalRounds = 32;
constexpr int kHalvingRounds = 2; // the first rounds halve the displacement, later ones remove it

// Per triangle: its patch (each crease-rimmed cap its own) and whether it
// is exempt from keeping layers (canyon floors; caps when smooth).
struct Classes {
  std::vector<std::uint32_t> patch;
  std::vector<std::uint8_t> free;
};

Classes classify(const ir::Stack& st, const FitOptions& fit) {
  const Mesh& mesh = st.mesh;
  // Section pairs where a tube branches (a side of several contours): there
  // the saddle between the branches must be free to leave the section plane.
  std::set<std::pair<std::uint32_t, std::uint32_t>> branching;
  for (const ir::Link& l : st.links)
    if (l.lower.size() > 1 || l.upper.size() > 1) branching.insert({l.tube, l.lower_section});
  Classes c{std::vector<std::uint32_t>(mesh.triangles.size(), 0), std::vector<std::uint8_t>(mesh.triangles.size(), 0)};
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const TriangleOrigin& o = mesh.triangle_origins[t];
    if (o.pass == TrianglePass::Canyon) c.free[t] = 1;
    if (o.pass == TrianglePass::Tile && !branching.empty() && branching.count({o.tube, o.section_pair})) c.free[t] = 1;
    if (o.pass != TrianglePass::Cap) continue;
    if (fit.caps != FitCaps::Smooth) c.patch[t] = 1 + o.section_pair;
    else c.free[t] = 1;  // a smooth cap bulges off its plane
  }
  return c;
}

SubdivisionSurface subdivide_levels(const Mesh& flat, const Classes& c, unsigned levels, const SubdivisionOptions& so) {
  SubdivisionSurface s = subdivide(flat, c.patch, c.free, so);
  for (unsigned level = 1; level < levels; ++level) s = subdivide(s, so);
  return s;
}

// The normal of the section planes, exactly a coordinate axis when it is
// one to rounding (sections written at constant z): the layers to keep.
Vec3 layer_normal(const ir::Stack& st) {
  Vec3 n = st.up;
  for (const auto& sec : st.sections)
    if (!sec.contours.empty()) {
      n = sec.plane.normal;
      break;
    }
  if (dot(n, st.up) < 0) n = -n;
  for (Vec3 axis : {Vec3{0, 0, 1}, Vec3{0, 1, 0}, Vec3{1, 0, 0}})
    for (double sign : {1.0, -1.0})
      if (dot(n, sign * axis) > 1 - 1e-9) return sign * axis;
  return n;
}

// The blending rounds: `s` holds the fitted positions on entry and the
// accepted ones on return; `report` is the last check. `linear` gives the
// flat mesh's points, subdivided by midpoints, when first needed.
struct Blend {
  std::size_t moved = 0;  // points not at their fitted position
  int rounds = 0;
  bool undone = false;    // every point went back to the flat mesh
  std::size_t crossings = 0;  // intersecting pairs in the last fitted mesh checked
};

bool settled(const MeshReport& r) { return r.self_intersections == 0 || r.intersecting_pairs.empty(); }

// The triangles at each vertex, in two flat arrays: a vector per vertex
// cost the fitted vessel tree's 5.4 M vertices an allocation each.
class VertexFans {
 public:
  explicit VertexFans(const Mesh& mesh) : start_(mesh.positions.size() + 1, 0) {
    for (const Triangle& t : mesh.triangles)
      for (auto v : t) ++start_[v + 1];
    for (std::size_t v = 0; v + 1 < start_.size(); ++v) start_[v + 1] += start_[v];
    tris_.resize(start_.back());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t)
      for (auto v : mesh.triangles[t]) tris_[fill[v]++] = t;
  }
  std::span<const std::uint32_t> operator[](std::uint32_t v) const {
    return {tris_.data() + start_[v], tris_.data() + start_[v + 1]};
  }

 private:
  std::vector<std::uint32_t> start_, tris_;
};

template <typename Linear>
Blend settle(Mesh& mesh, MeshCheckOptions check, MeshReport& report, Linear&& linear_positions) {
  check.pairs_kept = std::numeric_limits<std::size_t>::max();
  Blend b;
  Mesh storage;
  report = check_mesh(compacted(mesh, storage), check);
  if (settled(report)) return b;
  // The first failure: what blending needs. Between full checks, a round
  // re-tests only the triangles it moved (runtime/mesh/moving_check.hpp).
  const std::vector<Vec3> fitted = mesh.positions;
  std::vector<Vec3> linear = linear_positions();
  std::vector<float> weight(fitted.size(), 1.0f);
  const VertexFans fans(mesh);
  const MovingCheck moving(mesh.triangles, fitted, linear);
  std::vector<std::array<std::uint32_t, 2>> pairs = std::move(report.intersecting_pairs);
  b.crossings = report.self_intersections;
  while (b.rounds < kLocalRounds) {
    // The offending triangles' points and their neighbours.
    std::vector<std::uint32_t> near, moved;
    for (const auto& pair : pairs)
      for (auto t : pair)
        for (auto v : mesh.triangles[t])
          for (auto u : fans[v])
            for (auto w : mesh.triangles[u]) near.push_back(w);
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    const float factor = b.rounds < kHalvingRounds ? 0.5f : 0.0f;
    for (auto v : near) {
      if (weight[v] == 1.0f && !(fitted[v] == linear[v])) ++b.moved;
      weight[v] *= factor;
      const Vec3 p = weight[v] == 0 ? linear[v] : linear[v] + static_cast<double>(weight[v]) * (fitted[v] - linear[v]);
      if (p == mesh.positions[v]) continue;
      mesh.positions[v] = p;
      moved.insert(moved.end(), fans[v].begin(), fans[v].end());
    }
    std::sort(moved.begin(), moved.end());
    moved.erase(std::unique(moved.begin(), moved.end()), moved.end());
    ++b.rounds;
    pairs = moving.crossings(mesh.positions, moved);
    b.crossings = pairs.size();
    if (!pairs.empty()) continue;
    report = check_mesh(compacted(mesh, storage), check);  // the last word
    if (settled(report)) return b;
    pairs = std::move(report.intersecting_pairs);
    b.crossings = report.self_intersections;
  }
  mesh.positions = std::move(linear);
  b.undone = true;
  report = check_mesh(compacted(mesh, storage), check);
  return b;
}

void warn_added(const Mesh& flat, const Mesh& fitted, const FitOptions& fit, DiagnosticEngine& diags) {
  const std::size_t data = flat.positions.size() - flat.added_vertex_count();
  const std::size_t added = fitted.positions.size() - flat.positions.size();
  if (fit.mode == FitMode::Interpolating) {
    diags.report(DiagKind::FitAddedPoints, SourceRange{},
                 "--fit=interpolating added {} points in {} levels; the {} data points stay where they are", added,
                 fit.levels, data);
    return;
  }
  std::size_t moved = 0;
  for (std::size_t v = 0; v < flat.positions.size(); ++v) moved += !(flat.positions[v] == fitted.positions[v]);
  diags.report(DiagKind::FitAddedPoints, SourceRange{},
               "--fit=approximating added {} points in {} levels and moved {} of the {} data points off the data "
               "(Loop subdivision approximates them)",
               added, fit.levels, moved, data);
}

}  // namespace

void run_fit_surface(Unit& unit, const CompileOptions& options, DiagnosticEngine& diags) {
  const FitOptions& fit = options.fit;
  Mesh& mesh = unit.stack.mesh;
  if (fit.mode == FitMode::None || fit.levels == 0 || mesh.triangles.empty() || !unit.mesh_report.ok()) return;
  unit.flat_report = unit.mesh_report;

  SubdivisionOptions so;
  so.scheme = fit.mode == FitMode::Interpolating ? SubdivisionScheme::Butterfly : SubdivisionScheme::Loop;
  so.keep_layers = fit.keep_layers;
  so.up = layer_normal(unit.stack);
  so.threads = options.threads;
  const Classes classes = classify(unit.stack, fit);
  SubdivisionSurface s = subdivide_levels(mesh, classes, fit.levels, so);
  if (fit.caps == FitCaps::Dome) {
    const DomePlan plan = plan_domes(mesh, so.up);
    const DomeLift lift = lift_domes(s.mesh, plan, fit.levels);
    if (lift.domes > 0)
      diags.report(DiagKind::FitDomedCaps, SourceRange{},
                   "{} of the {} end caps close beyond their section (the last band narrows toward them): their {} "
                   "inner points rise to domes up to {:.4g} high (at most half a section spacing); the other caps "
                   "stay planar",
                   lift.domes, plan.cap_count, lift.points, lift.highest);
  }
  auto linear = [&] {
    SubdivisionOptions lo = so;
    lo.scheme = SubdivisionScheme::Linear;
    return std::move(subdivide_levels(mesh, classes, fit.levels, lo).mesh.positions);
  };
  const Blend blend = settle(s.mesh, unit_check_options(unit, options), unit.mesh_report, linear);
  if (blend.undone)
    diags.report(DiagKind::FitReduced, SourceRange{},
                 "the fitted surface intersects itself ({} crossing triangle pairs after {} rounds of moving points "
                 "back): the fit is undone (the flat mesh, subdivided)",
                 blend.crossings, blend.rounds);
  else if (blend.rounds > 0)
    diags.report(DiagKind::FitReduced, SourceRange{},
                 "the fitted surface intersected itself; {} new points near the crossings were moved back toward the "
                 "flat mesh ({} rounds of the checker)",
                 blend.moved, blend.rounds);
  warn_added(mesh, s.mesh, fit, diags);
  if (fit.normals) s.mesh.normals = limit_normals(s, so.scheme);
  mesh = std::move(s.mesh);
  report_mesh_check(unit, diags, "the fitted mesh");
}

}  // namespace sdl
