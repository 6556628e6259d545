// mend-bands: the bands no tiling gets right are rebuilt by a construction
// that cannot fail (runtime/tiling/mid_band.hpp): walls straight up from the
// lower contours to mid-height, down from the upper ones, and flat faces at
// mid-height where only one side has material. A band needs it when
//   - check-tiling found no metric or search whose tiling does not cross
//     itself (unit.crossing_links);
//   - a composite band still uses a mesh edge twice (an edge in more than
//     two triangles at a junction, which tile-contours could not avoid);
//   - it crosses another band of its section pair (two tubes that drift
//     through each other's place, say);
//   - it joins two holes whose contours are not tiled to each other
//     (link-contours: a hole that moves from one branch to another).
// The bands rebuilt together are those, plus every band of the section pair
// whose rings' box meets theirs (a hole's band lies inside its parent's),
// so that the new faces meet no band left as it was. Their canyons go too:
// the walls rise from the contours themselves. Points are added only in
// those bands; a warning names each group and says how many, and under
// --no-added-points it is an error instead. Bands that need none of this
// are untouched, so meshes that compiled before stay byte for byte.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "passes/pass.hpp"
#include "runtime/geometry/box_pairs.hpp"
#include "runtime/geometry/tri_intersect.hpp"
#include "runtime/tiling/mid_band.hpp"
#include "runtime/union_find.hpp"

namespace sdl {
namespace {

struct Band {
  std::size_t link = 0;
  std::vector<std::uint32_t> triangles;  // indices into mesh.triangles, ascending; only of bands gathered
  Box2 box{{INFINITY, INFINITY}, {-INFINITY, -INFINITY}};  // rings, in the lower plane's (u, v)
};

void add_to(Box2& box, const Box2& b) {
  box = {{std::min(box.lo.x, b.lo.x), std::min(box.lo.y, b.lo.y)},
         {std::max(box.hi.x, b.hi.x), std::max(box.hi.y, b.hi.y)}};
}

// The triangles of the bands marked in `wanted`: each tiled triangle through
// a vertex of its pair's lower section belongs to the band on whose lower
// ring that vertex lies (as check-tiling finds them). Only the bands a test
// reads are gathered: every band's list was 4 bytes a triangle of the whole
// mesh, a fifth of the bundle's peak with its allocation slack.
void gather_triangles(const Mesh& mesh, const std::vector<std::uint32_t>& band_of_lower, const std::vector<char>& wanted,
                      std::vector<Band>& bands) {
  constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const TriangleOrigin& o = mesh.triangle_origins[t];
    if (o.pass != TrianglePass::Tile) continue;
    for (std::uint32_t v : mesh.triangles[t])
      if (mesh.origins[v].section == o.section_pair && band_of_lower[v] != kNone) {
        if (wanted[band_of_lower[v]]) bands[band_of_lower[v]].triangles.push_back(static_cast<std::uint32_t>(t));
        break;
      }
  }
}

// Two bands' triangles meet other than at shared vertices (a screen by 3D
// boxes: the x-y boxes' pairs from a grid, then z; then the exact test).
// Near-linear in the two bands' triangles while they are of comparable size.
bool bands_cross(const Mesh& mesh, const Band& a, const Band& b) {
  auto boxes = [&](const Band& band, std::vector<Box2>& xy, std::vector<std::array<double, 2>>& z) {
    for (std::size_t t : band.triangles) {
      const Triangle& tri = mesh.triangles[t];
      Vec3 lo = mesh.positions[tri[0]], hi = lo;
      for (auto v : tri) {
        const Vec3 p = mesh.positions[v];
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
      }
      xy.push_back({{lo.x, lo.y}, {hi.x, hi.y}});
      z.push_back({lo.z, hi.z});
    }
  };
  std::vector<Box2> xa, xb;
  std::vector<std::array<double, 2>> za, zb;
  boxes(a, xa, za);
  boxes(b, xb, zb);
  auto points = [&](std::size_t t) {
    const Triangle& tri = mesh.triangles[t];
    return detail::TrianglePoints{mesh.positions[tri[0]], mesh.positions[tri[1]], mesh.positions[tri[2]]};
  };
  for (auto [i, j] : overlapping_boxes(xa, xb)) {
    if (za[i][1] < zb[j][0] || zb[j][1] < za[i][0]) continue;
    const std::size_t ta = a.triangles[i], tb = b.triangles[j];
    const auto pa = points(ta), pb = points(tb);
    if (detail::is_collinear(pa) || detail::is_collinear(pb)) continue;
    if (detail::triangles_intersect_improperly(pa, mesh.triangles[ta], pb, mesh.triangles[tb])) return true;
  }
  return false;
}

std::string side_name(const ir::Section& s, const std::vector<std::uint32_t>& group) {
  std::string names;
  for (std::uint32_t c : group) names += (names.empty() ? "" : "+") + s.contours[c].name;
  return s.name + "/" + names;
}

// The pass's phases and what they hand on, in the order they run.
struct Mending {
  Mending(Unit& u, const CompileOptions& o, DiagnosticEngine& d)
      : unit(u), options(o), diags(d), stack(u.stack), mesh(u.stack.mesh) {}

  // One band per section pair, none composite, none flagged (any single
  // tube): nothing to look at, and no pass over the mesh at all.
  bool nothing_to_look_at() const;
  // The bands, one per link with both rings, and which lower ring each vertex is on.
  void make_bands();
  // The bands the tests read, with their triangles: flagged by check-tiling,
  // composite, or with a box that meets another band's of its pair. False
  // when there are none.
  bool gather_tested();
  // Which bands need rebuilding; false when none does.
  bool find_bad();
  // Each group grown by the bands of its pair whose box meets the group's.
  void grow_groups();
  // Each group rebuilt, its new triangles and points set aside.
  void rebuild_groups();
  void rebuild_group(const std::vector<std::size_t>& group);
  // The rebuilt bands' triangles replaced by the new ones, their canyons dropped.
  void replace_triangles();

  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  Unit& unit;
  const CompileOptions& options;
  DiagnosticEngine& diags;
  ir::Stack& stack;
  Mesh& mesh;
  std::vector<Band> bands;
  std::vector<std::uint32_t> band_of_link, band_of_lower;
  std::map<std::uint32_t, std::vector<std::size_t>> by_pair;  // bands per lower section
  std::vector<char> bad, tested, in_group;
  std::vector<std::pair<std::size_t, std::size_t>> near;  // bands of one pair whose boxes meet
  UnionFind groups{0};
  std::vector<char> drop_triangle;
  std::set<std::size_t> rebuilt_links;
  std::vector<Triangle> new_triangles;
  std::vector<TriangleOrigin> new_origins;
};

bool Mending::nothing_to_look_at() const {
  bool any = !unit.crossing_links.empty();
  std::map<std::uint32_t, int> per_pair;
  for (const ir::Link& l : stack.links)
    any = any || l.lower.size() > 1 || l.upper.size() > 1 || ++per_pair[l.lower_section] > 1;
  return !any;
}

void Mending::make_bands() {
  band_of_link.assign(stack.links.size(), kNone);
  band_of_lower.assign(mesh.positions.size(), kNone);
  for (std::size_t i = 0; i < stack.links.size(); ++i) {
    const ir::Link& link = stack.links[i];
    const std::vector<std::uint32_t> lower = ir::side_ring(stack, link, false), upper = ir::side_ring(stack, link, true);
    if (lower.empty() || upper.empty()) continue;
    Band b;
    b.link = i;
    const ir::Plane& plane = stack.sections[link.lower_section].plane;
    for (const auto* ring : {&lower, &upper})
      for (auto v : *ring) {
        const Vec2 p = plane.project(mesh.positions[v]);
        add_to(b.box, {p, p});
      }
    for (auto v : lower) band_of_lower[v] = static_cast<std::uint32_t>(bands.size());
    band_of_link[i] = static_cast<std::uint32_t>(bands.size());
    bands.push_back(std::move(b));
  }
  for (std::size_t bi = 0; bi < bands.size(); ++bi) by_pair[stack.links[bands[bi].link].lower_section].push_back(bi);
}

bool Mending::gather_tested() {
  bad.assign(bands.size(), 0);
  tested.assign(bands.size(), 0);
  for (auto li : unit.crossing_links)
    if (li < band_of_link.size() && band_of_link[li] != kNone) bad[band_of_link[li]] = tested[band_of_link[li]] = 1;
  for (std::size_t bi = 0; bi < bands.size(); ++bi) {
    const ir::Link& link = stack.links[bands[bi].link];
    if (link.lower.size() > 1 || link.upper.size() > 1) tested[bi] = 1;
  }
  for (const auto& [k, in_pair] : by_pair) {
    std::vector<Box2> boxes;
    for (auto bi : in_pair) boxes.push_back(bands[bi].box);
    for (auto [x, y] : overlapping_boxes(boxes, boxes))
      if (x < y) near.push_back({in_pair[x], in_pair[y]});
  }
  for (auto [x, y] : near) tested[x] = tested[y] = 1;
  if (std::find(tested.begin(), tested.end(), 1) == tested.end()) return false;
  gather_triangles(mesh, band_of_lower, tested, bands);
  return true;
}

bool Mending::find_bad() {
  groups = UnionFind(bands.size());
  for (std::size_t bi = 0; bi < bands.size(); ++bi) {
    const ir::Link& link = stack.links[bands[bi].link];
    if (link.lower.size() == 1 && link.upper.size() == 1) continue;
    // A directed mesh edge in two triangles: three or more on its edge.
    std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
    for (std::size_t t : bands[bi].triangles)
      for (int e = 0; e < 3; ++e)
        if (!seen.emplace(mesh.triangles[t][e], mesh.triangles[t][(e + 1) % 3]).second) bad[bi] = 1;
  }
  for (auto [x, y] : near)
    if (bands_cross(mesh, bands[x], bands[y])) {
      bad[x] = bad[y] = 1;
      groups.unite(x, y);
    }
  return std::find(bad.begin(), bad.end(), 1) != bad.end();
}

void Mending::grow_groups() {
  in_group = bad;
  for (const auto& [k, in_pair] : by_pair)
    for (bool grew = true; grew;) {
      grew = false;
      std::map<std::size_t, Box2> box;
      for (auto bi : in_pair)
        if (in_group[bi]) add_to(box.try_emplace(groups.find(bi), bands[bi].box).first->second, bands[bi].box);
      for (auto bi : in_pair)
        for (const auto& [root, g] : box)
          if (groups.find(bi) != groups.find(root) && bands[bi].box.overlaps(g)) {
            groups.unite(bi, root);
            in_group[bi] = 1;
            grew = true;
            break;
          }
    }
}

void Mending::rebuild_groups() {
  // The triangles of the bands only grown into a group are gathered now.
  std::map<std::size_t, std::vector<std::size_t>> members;
  std::vector<char> grown(bands.size(), 0);
  for (std::size_t bi = 0; bi < bands.size(); ++bi) {
    if (in_group[bi]) members[groups.find(bi)].push_back(bi);
    grown[bi] = in_group[bi] && !tested[bi];
  }
  if (std::find(grown.begin(), grown.end(), 1) != grown.end()) gather_triangles(mesh, band_of_lower, grown, bands);
  drop_triangle.assign(mesh.triangles.size(), 0);
  for (const auto& [root, group] : members) rebuild_group(group);
}

void Mending::rebuild_group(const std::vector<std::size_t>& group) {
  const ir::Link& first = stack.links[bands[group.front()].link];
  const std::uint32_t k = first.lower_section;
  const ir::Section& lo = stack.sections[k];
  const ir::Section& hi = stack.sections[k + 1];
  // The bands that failed by name; those rebuilt only beside them by count.
  std::string names;
  std::size_t beside = 0;
  const ir::Link* named = nullptr;
  for (auto bi : group) {
    if (!bad[bi]) {
      ++beside;
      continue;
    }
    const ir::Link& l = stack.links[bands[bi].link];
    if (!named) named = &l;
    names += (names.empty() ? "" : ", ") + side_name(lo, l.lower) + " to " + side_name(hi, l.upper);
  }
  const std::string also =
      beside == 0 ? "" : fmt::format(" (with the {} band{} beside it)", beside, beside == 1 ? "" : "s");
  const ir::Contour& at = hi.contours[named->upper.front()];
  if (options.no_added_points) {
    diags.report(DiagKind::BandNeedsPoints, at.name_range,
                 "no tiling makes a valid band of {} (it would cross itself or a neighbour, put an edge in three "
                 "triangles, or join holes of contours not tiled to each other); rebuilding it{} needs added "
                 "points, which --no-added-points forbids",
                 names, also);
    return;
  }
  MidBandInput in;
  in.origin = lo.plane.origin, in.u = lo.plane.u, in.v = lo.plane.v, in.normal = lo.plane.normal;
  if (dot(lo.plane.normal, hi.plane.normal) < 1 - 1e-9) return;  // not parallel: left to the checker's verdict
  in.lower_height = 0;
  in.upper_height = dot(hi.plane.origin - lo.plane.origin, lo.plane.normal);
  for (auto bi : group) {
    const ir::Link& l = stack.links[bands[bi].link];
    for (int side = 0; side < 2; ++side) {
      const ir::Section& s = side ? hi : lo;
      for (auto c : side ? l.upper : l.lower) {
        MidRing r;
        for (std::uint32_t i = 0; i < s.contours[c].points.size(); ++i) r.ids.push_back(s.contours[c].first_vertex + i);
        (side ? in.upper : in.lower).push_back(std::move(r));
      }
    }
  }
  const auto first_new = static_cast<std::uint32_t>(mesh.positions.size());
  auto built = build_mid_band(in, mesh.positions, first_new);
  if (!built) return;  // not expected; the checker then says what is wrong
  for (std::size_t i = 0; i < built->positions.size(); ++i)
    mesh.add_vertex(built->positions[i], mesh.origins[built->copy_of[i]], true);
  for (auto bi : group) {
    for (std::uint32_t t : bands[bi].triangles) drop_triangle[t] = 1;
    rebuilt_links.insert(bands[bi].link);
  }
  const TriangleOrigin origin{TrianglePass::Tile, first.tube, k};
  for (const Triangle& t : built->triangles) new_triangles.push_back(t), new_origins.push_back(origin);
  unit.band_points += built->positions.size();
  diags.report(DiagKind::BandAddedPoints, at.name_range,
               "no tiling makes a valid band of {} (it would cross itself or a neighbour, put an edge in three "
               "triangles, or join holes of contours not tiled to each other): rebuilt{} as walls to mid-height "
               "and flat faces there, adding {} points ({} where the two sides cross)",
               names, also, built->positions.size(), built->crossings);
}

void Mending::replace_triangles() {
  std::size_t out = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (!drop_triangle[t]) {
      mesh.triangles[out] = mesh.triangles[t];
      mesh.triangle_origins[out++] = mesh.triangle_origins[t];
    }
  mesh.triangles.resize(out);
  mesh.triangle_origins.resize(out);
  mesh.triangles.insert(mesh.triangles.end(), new_triangles.begin(), new_triangles.end());
  mesh.triangle_origins.insert(mesh.triangle_origins.end(), new_origins.begin(), new_origins.end());
  std::erase_if(stack.canyons, [&](const ir::Canyon& c) { return rebuilt_links.count(c.link) > 0; });
}

}  // namespace

void run_mend_bands(Unit& unit, const CompileOptions& options, DiagnosticEngine& diags) {
  Mending m(unit, options, diags);
  if (m.nothing_to_look_at()) return;
  m.make_bands();
  if (!m.gather_tested() || !m.find_bad()) return;
  m.grow_groups();
  m.rebuild_groups();
  if (!m.rebuilt_links.empty()) m.replace_triangles();
}

}  // namespace sdl
