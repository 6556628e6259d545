#include "runtime/mesh/cap_domes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "runtime/parallel.hpp"
#include "runtime/union_find.hpp"

namespace sdl {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr std::uint32_t kMixed = kNone - 1;

std::uint64_t key(std::uint32_t hi, std::uint32_t lo) { return static_cast<std::uint64_t>(hi) << 32 | lo; }
std::uint64_t origin_key(const TriangleOrigin& o) { return key(o.tube, o.section_pair); }

double segment_distance(Vec3 p, Vec3 a, Vec3 b) {
  const Vec3 ab = b - a;
  const double len2 = dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return norm(p - (a + t * ab));
}

// What the plan reads: the cap triangles and the bands that may border
// them, with a directed-edge index over just those.
struct Neighbourhood {
  const Mesh& mesh;
  std::vector<std::uint32_t> caps;                  // cap triangles
  std::unordered_map<std::uint64_t, std::uint32_t> edge;  // directed edge (a, b) -> its triangle
  std::uint32_t across(std::uint32_t a, std::uint32_t b) const {
    const auto it = edge.find(key(b, a));
    return it == edge.end() ? kNone : it->second;
  }
  const TriangleOrigin& origin(std::uint32_t t) const { return mesh.triangle_origins[t]; }
};

Neighbourhood gather(const Mesh& mesh) {
  Neighbourhood n{mesh, {}, {}};
  // The lower sections of the bands a cap may end, of any tube (a cap's
  // holes are other tubes).
  std::vector<std::uint8_t> bands;
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const TriangleOrigin& o = mesh.triangle_origins[t];
    if (o.pass != TrianglePass::Cap) continue;
    n.caps.push_back(t);
    if (bands.size() <= o.section_pair) bands.resize(o.section_pair + 1, 0);
    bands[o.section_pair] = 1;
    if (o.section_pair > 0) bands[o.section_pair - 1] = 1;
  }
  if (n.caps.empty()) return n;
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const TriangleOrigin& o = mesh.triangle_origins[t];
    const bool band = o.pass == TrianglePass::Tile && o.section_pair < bands.size() && bands[o.section_pair];
    if (o.pass != TrianglePass::Cap && !band) continue;
    const Triangle& tr = mesh.triangles[t];
    for (int i = 0; i < 3; ++i) n.edge.emplace(key(tr[i], tr[(i + 1) % 3]), t);
  }
  return n;
}

// One cap (a component of cap triangles of one tube and section) as a
// dome: its rim, the bands behind it, δ, Δz, D and the height. False
// when the cap is not planar, is bordered by anything but bands from one
// section, or they do not say the solid closes within one more spacing.
// Phases: the rim; the bands, flooded; the rings' sums; D; the test.
bool measure_cap(const Neighbourhood& n, const std::vector<std::uint32_t>& tris, Vec3 up, DomePlan::Cap& cap) {
  const Mesh& mesh = n.mesh;
  const auto& p = mesh.positions;
  const std::uint64_t own = origin_key(n.origin(tris.front()));
  std::vector<std::array<std::uint32_t, 2>> rim;  // directed as the cap runs
  for (auto t : tris)
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t a = mesh.triangles[t][i], b = mesh.triangles[t][(i + 1) % 3], u = n.across(a, b);
      if (u == kNone || n.origin(u).pass != TrianglePass::Cap || origin_key(n.origin(u)) != own) rim.push_back({a, b});
    }
  if (rim.empty()) return false;
  const Vec3 o = p[rim.front()[0]];
  auto height = [&](std::uint32_t v) { return dot(p[v] - o, up); };
  double extent = 0;
  for (auto t : tris)
    for (auto v : mesh.triangles[t]) extent = std::max(extent, norm(p[v] - o));
  const double tol = 1e-9 * std::max(extent, 1e-300);
  for (auto t : tris)
    for (auto v : mesh.triangles[t])
      if (std::fabs(height(v)) > tol) return false;
  // The band: the tiling triangles behind the rim, flooded within their
  // origins (an annular cap borders two tubes' bands, outer wall and hole).
  std::vector<std::uint32_t> band;
  std::unordered_set<std::uint32_t> seen;
  std::vector<std::uint64_t> keys;
  double far = 0;
  for (const auto& [a, b] : rim) {
    const std::uint32_t u = n.across(a, b);
    if (u == kNone || n.origin(u).pass != TrianglePass::Tile) return false;
    double h = 0;
    for (auto v : mesh.triangles[u])
      if (v != a && v != b) h = height(v);
    if (band.empty()) far = h;
    if (!(std::fabs(h - far) <= 1e-6 * std::fabs(far))) return false;  // all behind it in one section
    if (std::find(keys.begin(), keys.end(), origin_key(n.origin(u))) == keys.end()) keys.push_back(origin_key(n.origin(u)));
    if (seen.insert(u).second) band.push_back(u);
  }
  if (!(std::fabs(far) > tol)) return false;
  for (std::size_t i = 0; i < band.size(); ++i) {
    const Triangle& tr = mesh.triangles[band[i]];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = n.across(tr[k], tr[(k + 1) % 3]);
      if (u != kNone && n.origin(u).pass == TrianglePass::Tile &&
          std::find(keys.begin(), keys.end(), origin_key(n.origin(u))) != keys.end() && seen.insert(u).second)
        band.push_back(u);
    }
  }
  // The two rings' areas (shoelace over the band's edges in each level) and perimeters.
  double s_end = 0, s_far = 0, p_end = 0, p_far = 0;
  auto at_far = [&](std::uint32_t v) { return std::fabs(height(v) - far) < std::fabs(height(v)); };
  for (auto t : band) {
    const Triangle& tr = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tr[k], b = tr[(k + 1) % 3];
      const double s = dot(cross(p[a] - o, p[b] - o), up), len = norm(p[b] - p[a]);
      if (at_far(a) && at_far(b)) s_far += s, p_far += len;
      else if (!at_far(a) && !at_far(b)) s_end += s, p_end += len;
    }
  }
  if (!(s_end * s_far < 0) || !(p_end > 0) || !(p_far > 0)) return false;
  cap.step = (std::fabs(s_far) - std::fabs(s_end)) / (p_end + p_far);  // (A_far - A_end) / mean perimeter
  if (!(cap.step > 0)) return false;
  // D: where the region's inward offsets vanish by Steiner's formula
  // A(t) = A - P t + pi chi t² (exact for a disc and an annulus), chi the
  // cap's Euler characteristic (1 - holes).
  std::unordered_set<std::uint32_t> vertices;
  std::unordered_set<std::uint64_t> edges;
  for (auto t : tris)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      vertices.insert(a);
      edges.insert(key(std::min(a, b), std::max(a, b)));
    }
  const double chi = static_cast<double>(vertices.size()) - static_cast<double>(edges.size()) +
                     static_cast<double>(tris.size());
  const double area = 0.5 * std::fabs(s_end), pi = 3.14159265358979323846;
  cap.depth = chi == 0 ? area / p_end
                       : (p_end - std::sqrt(std::max(0.0, p_end * p_end - 4 * pi * chi * area))) / (2 * pi * chi);
  if (!(cap.depth > 0) || !std::isfinite(cap.depth)) return false;
  const double spacing = std::fabs(far), grown = (cap.depth + cap.step) * (cap.depth + cap.step) - cap.depth * cap.depth;
  const double closes_at = cap.depth * cap.depth * spacing / grown;  // H of the w² model
  if (!(closes_at <= spacing)) return false;
  cap.height = std::min(closes_at, 0.5 * spacing);
  cap.spacing = std::fabs(far);
  cap.out = far > 0 ? -1.0 * up : up;
  for (const auto& [a, b] : rim) cap.rim.push_back({p[a], p[b]});
  return true;
}

}  // namespace

DomePlan plan_domes(const Mesh& flat, Vec3 up) {
  DomePlan plan;
  plan.cap_of.assign(flat.triangles.size(), kNone);
  const Neighbourhood n = gather(flat);
  if (n.caps.empty()) return plan;
  // Components: cap triangles of one tube and section joined by edges.
  std::unordered_map<std::uint32_t, std::uint32_t> local;
  for (std::uint32_t i = 0; i < n.caps.size(); ++i) local[n.caps[i]] = i;
  UnionFind uf(n.caps.size());
  for (std::uint32_t i = 0; i < n.caps.size(); ++i) {
    const Triangle& tr = flat.triangles[n.caps[i]];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = n.across(tr[k], tr[(k + 1) % 3]);
      if (u != kNone && n.origin(u).pass == TrianglePass::Cap &&
          origin_key(n.origin(u)) == origin_key(n.origin(n.caps[i])))
        uf.unite(i, local.at(u));
    }
  }
  std::vector<std::vector<std::uint32_t>> components;
  std::unordered_map<std::uint32_t, std::uint32_t> component_of;
  for (std::uint32_t i = 0; i < n.caps.size(); ++i) {
    const auto [it, fresh] = component_of.emplace(uf.find(i), static_cast<std::uint32_t>(components.size()));
    if (fresh) components.emplace_back();
    components[it->second].push_back(n.caps[i]);
  }
  plan.cap_count = components.size();
  for (const auto& tris : components) {
    DomePlan::Cap cap;
    if (!measure_cap(n, tris, up, cap)) continue;
    for (auto t : tris) plan.cap_of[t] = static_cast<std::uint32_t>(plan.caps.size());
    plan.caps.push_back(std::move(cap));
  }
  return plan;
}

DomeLift lift_domes(Mesh& fitted, const DomePlan& plan, unsigned levels) {
  DomeLift lift;
  if (plan.caps.empty()) return lift;
  // Points inside a candidate cap: used by its triangles and no other.
  const unsigned shift = 2 * levels;
  std::vector<std::uint32_t> owner(fitted.positions.size(), kNone);
  for (std::size_t t = 0; t < fitted.triangles.size(); ++t) {
    std::uint32_t c = plan.cap_of[t >> shift];
    if (c == kNone) c = kMixed;
    for (auto v : fitted.triangles[t]) owner[v] = owner[v] == kNone || owner[v] == c ? c : kMixed;
  }
  std::vector<std::vector<std::uint32_t>> inner(plan.caps.size());
  for (std::uint32_t v = 0; v < owner.size(); ++v)
    if (owner[v] < kMixed) inner[owner[v]].push_back(v);
  for (std::size_t c = 0; c < plan.caps.size(); ++c) {
    const DomePlan::Cap& cap = plan.caps[c];
    const auto& pts = inner[c];
    if (pts.empty()) continue;
    std::vector<double> d(pts.size());
    parallel_for(pts.size(), threads_for(pts.size() * cap.rim.size(), 1 << 20, 0), [&](std::size_t i) {
      double best = INFINITY;
      for (const auto& [a, b] : cap.rim) best = std::min(best, segment_distance(fitted.positions[pts[i]], a, b));
      d[i] = best;
    });
    const double depth = cap.depth, top = cap.height;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double u = std::min(d[i] / depth, 1.0);
      fitted.positions[pts[i]] += (top * u * (2 - u)) * cap.out;
    }
    ++lift.domes;
    lift.points += pts.size();
    lift.highest = std::max(lift.highest, top);
  }
  return lift;
}

}  // namespace sdl
