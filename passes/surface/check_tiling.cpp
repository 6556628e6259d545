// check-tiling: finds each band tile-contours built whose triangles cross one
// another (the metric's optimum can fold when two contours differ much in
// shape, size or place), re-tiles it with the other metrics and searches and
// keeps the first that does not cross, and warns naming the contour pair.
// Only a band's own triangles are tested: for a tube between parallel planes,
// neighbouring bands lie on opposite sides of a plane and caps on the planes,
// so they meet a band only at shared contour points.
//
// Per band, first a certificate in O(m + n) (runtime/mesh/band_certificate.cpp),
// which proves most real bands free of crossings; where it does not apply or
// cannot decide, a sweep over bounding boxes in the lower section's frame,
// then the exact triangle test; O(t log t + k) for t triangles and k
// overlapping boxes. Bands are checked on worker threads; results go in link
// order. The certificate only skips the sweep on bands where the sweep finds
// nothing, so the output is the same with or without it.
//
// The certificate. It applies when both sides are single contours (not a
// composite: see certified()), the tiling is tile_contours' walk (m + n
// triangles, each on one contour edge, consecutive ones sharing a span), and
// the lower ring X lies exactly in one plane x, y or z = const and the upper
// ring Y exactly in another of the same axis (every coordinate equal, as
// sections written in SDL are). Every triangle then has its vertices on the
// two planes, and its slice at height t in (0, 1) is the segment between two
// consecutive spans at t, S(t) = (1-t) X_i + t Y_j, projected on the plane:
// the slices at t form a closed polygon C_t through the spans in walk order.
// Take the centre c(t) = (1-t) c + t d, c and d the vertex centroids of X
// and Y, so that S(t) - c(t) = (1-t)(X_i - c) + t(Y_j - d). Writing A, A'
// for points of X less c, B, B' for points of Y less d, and cross() for the
// 2D cross product, a triangle on the X edge A A' with apex B has the slice
// edge S = (1-t)A + tB -> S' = (1-t)A' + tB (less c(t)) and
//   cross(S, S') = (1-t) [(1-t) cross(A, A') + t cross(A - A', B)];
// one on the Y edge B B' with apex A has S = (1-t)A + tB -> (1-t)A + tB' and
//   cross(S, S') = t [(1-t) cross(A, B' - B) + t cross(B, B')].
// When the two coefficients of every triangle have one strict sign s (tested
// in floating point with Shewchuk's orient2d error bound, which covers any
// (a - b)(c - d) - (e - f)(g - h) of doubles; an undecided sign fails the
// certificate), every edge of every C_t turns strictly the same way around
// c(t), and so do the edges of X around c and of Y around d (t = 0, 1). A
// closed polygon whose edges all turn strictly one way around a point and
// that winds once around it is simple and star-shaped around it: its angle
// is monotone and sweeps 2 pi once. The winding numbers of X and Y are
// counted exactly (crossings of a ray) and must be s; C_t never passes
// through c(t), so for all t it winds as X does: once.
// So two triangles meeting at a height in (0, 1) meet where their slices
// meet: only at the span of two consecutive triangles, their shared edge;
// on the planes they meet only on X or on Y, both simple, so at shared
// vertices (a triangle with both ends of a span is one of the two at that
// span). No pair meets improperly, which is what the sweep would report.
// Holes (clockwise rings, s < 0) and stacks ordered downward are covered by
// the sign s. Composites and sections that are tilted or only nearly in
// their planes go to the sweep.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "passes/pass.hpp"
#include "runtime/mesh/band_certificate.hpp"
#include "runtime/parallel.hpp"
#include "runtime/tiling/composite_band.hpp"
#include "runtime/geometry/tri_intersect.hpp"

namespace sdl {
namespace {

// One link's band: its rings (mesh vertex ids) and where its triangles are.
struct Band {
  std::size_t link = 0;
  std::vector<std::uint32_t> lower, upper;
  std::vector<std::uint32_t> triangles;  // indices into mesh.triangles
};

// What the pass keeps of each band until a worker expands it: its triangles
// as one run [first, last] when they are (tile-contours writes each band's
// together), else listed. Every band's rings and triangle list at once were
// a fifth of the mesh, at the peak.
struct BandRef {
  std::size_t link = 0;
  std::uint32_t first = 0, last = 0, count = 0;
  std::vector<std::uint32_t> listed;  // when not one run
  bool run() const { return count == 0 || last - first + 1 == count; }
};

Band expand(const ir::Stack& stack, const BandRef& r) {
  const ir::Link& link = stack.links[r.link];
  Band b{r.link, ir::side_ring(stack, link, false), ir::side_ring(stack, link, true), r.listed};
  if (r.run()) {
    b.triangles.resize(r.count);
    for (std::uint32_t i = 0; i < r.count; ++i) b.triangles[i] = r.first + i;
  }
  return b;
}

struct Box {
  std::array<double, 3> lo, hi;
};

// Pairs of triangles that meet other than at shared vertices or edges; stops
// after `limit`. Boxes are taken in the frame (u, v, normal) of `plane`, where
// a band is short across and long only along the tube, and padded so that
// the rounding of the rotation never hides a touching pair.
std::size_t count_crossings(const std::vector<Vec3>& pos, const std::vector<Triangle>& tris, const ir::Plane& plane,
                            std::size_t limit) {
  const std::size_t n = tris.size();
  if (n < 2) return 0;
  double scale = 0;
  for (const Vec3& p : pos) scale = std::max({scale, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  const double pad = 1e-12 * scale;
  std::vector<std::array<double, 3>> local(pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i)
    local[i] = {dot(pos[i], plane.u), dot(pos[i], plane.v), dot(pos[i], plane.normal)};

  std::vector<Box> box(n);
  std::vector<std::uint8_t> flat(n);
  std::array<double, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY}, extent_sum{};
  for (std::size_t t = 0; t < n; ++t) {
    const Triangle& tri = tris[t];
    flat[t] = detail::is_collinear({pos[tri[0]], pos[tri[1]], pos[tri[2]]});
    for (int a = 0; a < 3; ++a) {
      double l = local[tri[0]][a], h = l;
      for (int k = 1; k < 3; ++k) {
        l = std::min(l, local[tri[k]][a]);
        h = std::max(h, local[tri[k]][a]);
      }
      box[t].lo[a] = l - pad;
      box[t].hi[a] = h + pad;
      lo[a] = std::min(lo[a], l);
      hi[a] = std::max(hi[a], h);
      extent_sum[a] += h - l;
    }
  }
  // Sweep along the axis where a box covers the smallest share of the band.
  int axis = 0;
  double best = INFINITY;
  for (int a = 0; a < 3; ++a) {
    const double range = hi[a] - lo[a];
    const double share = range > 0 ? extent_sum[a] / range : INFINITY;
    if (share < best) best = share, axis = a;
  }
  std::vector<std::uint32_t> order(n);
  for (std::uint32_t t = 0; t < n; ++t) order[t] = t;
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return box[a].lo[axis] != box[b].lo[axis] ? box[a].lo[axis] < box[b].lo[axis] : a < b;
  });
  std::size_t found = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t a = order[i];
    if (flat[a]) continue;
    const Triangle& ta = tris[a];
    const detail::TrianglePoints pa{pos[ta[0]], pos[ta[1]], pos[ta[2]]};
    for (std::size_t j = i + 1; j < n && box[order[j]].lo[axis] <= box[a].hi[axis]; ++j) {
      const std::uint32_t b = order[j];
      if (flat[b]) continue;
      bool overlap = true;
      for (int k = 0; k < 3 && overlap; ++k) overlap = box[a].lo[k] <= box[b].hi[k] && box[b].lo[k] <= box[a].hi[k];
      if (!overlap) continue;
      const Triangle& tb = tris[b];
      if (detail::triangles_intersect_improperly(pa, ta, {pos[tb[0]], pos[tb[1]], pos[tb[2]]}, tb) && ++found >= limit)
        return found;
    }
  }
  return found;
}

// The tiling options tried, in order, after the user's own: costing in the
// paper's normalised frame first, then in the input's own coordinates, where
// a far offset weighs in the cost (it rescues folds the frame hides).
std::vector<TilingOptions> fallbacks(const TilingOptions& chosen) {
  std::vector<TilingOptions> out;
  for (bool normalize : {true, false})
    for (TilingSearch s : {TilingSearch::Exact, TilingSearch::FixedStart})
      for (TilingMetric m : {TilingMetric::Area, TilingMetric::SpanLength, TilingMetric::Volume}) {
        if (m == chosen.metric && s == chosen.search && normalize == chosen.normalize) continue;
        TilingOptions o = chosen;
        o.metric = m;
        o.search = s;
        o.normalize = normalize;
        out.push_back(o);
      }
  return out;
}

// In the words of the command line.
std::string describe(const TilingOptions& o) {
  const char* metric = o.metric == TilingMetric::Area         ? "area"
                       : o.metric == TilingMetric::SpanLength ? "span"
                                                              : "volume";
  return fmt::format("--metric={} --search={}{}", metric, search_name(o.search),
                     o.normalize ? "" : " (costed without normalising offset and size)");
}

std::string side_name(const ir::Section& s, const std::vector<std::uint32_t>& group) {
  std::string names;
  for (std::uint32_t c : group) names += (names.empty() ? "" : "+") + s.contours[c].name;
  return s.name + "/" + names;
}

struct Verdict {
  std::size_t crossings = 0;              // in the band as tiled
  std::optional<std::string> replaced;    // the fallback kept, if any, in words
  std::vector<Triangle> triangles;        // its triangles (mesh vertex ids)
};

// The band between two single contours, proven not to cross itself in
// linear time (runtime/mesh/band_certificate.hpp). Composite rings are left to
// the sweep: they run along each bridge twice, which no star-shaped slice does.
bool certified(const ir::Stack& stack, const Band& band) {
  const ir::Link& link = stack.links[band.link];
  if (link.lower.size() != 1 || link.upper.size() != 1) return false;
  const std::vector<Vec3>& pos = stack.mesh.positions;
  const std::uint32_t p0 = band.lower[0], q0 = band.upper[0];
  const auto m = static_cast<std::uint32_t>(band.lower.size()), n = static_cast<std::uint32_t>(band.upper.size());
  if (std::size_t{p0} + m > pos.size() || std::size_t{q0} + n > pos.size()) return false;
  thread_local std::vector<Triangle> local;
  local.clear();
  for (std::size_t t : band.triangles) {
    Triangle l;
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t v = stack.mesh.triangles[t][e];
      if (v - p0 < m) l[e] = v - p0;
      else if (v - q0 < n) l[e] = v - q0 + m;
      else return false;
    }
    local.push_back(l);
  }
  return band_certified_uncrossed({pos.data() + p0, m}, {pos.data() + q0, n}, local);
}

}  // namespace

void run_check_tiling(Unit& unit, const CompileOptions& options, DiagnosticEngine& diags) {
  ir::Stack& stack = unit.stack;
  Mesh& mesh = stack.mesh;
  constexpr std::uint32_t kNone = 0xFFFFFFFFu;

  // Which band each tiled triangle belongs to: through its vertices in the
  // lower section, each on the lower ring of exactly one link.
  std::vector<BandRef> bands;
  std::vector<std::uint32_t> band_of_lower(mesh.positions.size(), kNone);
  for (std::size_t i = 0; i < stack.links.size(); ++i) {
    const ir::Link& link = stack.links[i];
    if (link.lower_section + 1 >= stack.sections.size()) continue;
    const std::vector<std::uint32_t> lower = ir::side_ring(stack, link, false);
    if (lower.empty() || ir::side_ring(stack, link, true).empty()) continue;
    for (std::uint32_t v : lower)
      if (v < band_of_lower.size()) band_of_lower[v] = static_cast<std::uint32_t>(bands.size());
    bands.emplace_back().link = i;
  }
  auto band_of = [&](std::size_t t) {
    const TriangleOrigin& o = mesh.triangle_origins[t];
    if (o.pass != TrianglePass::Tile) return kNone;
    for (std::uint32_t v : mesh.triangles[t])
      if (v < mesh.origins.size() && mesh.origins[v].section == o.section_pair && band_of_lower[v] != kNone)
        return band_of_lower[v];
    return kNone;
  };
  bool scattered = false;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const std::uint32_t bi = band_of(t);
    if (bi == kNone) continue;
    BandRef& b = bands[bi];
    if (b.count++ == 0) b.first = static_cast<std::uint32_t>(t);
    b.last = static_cast<std::uint32_t>(t);
    scattered = scattered || !b.run();
  }
  if (scattered)
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
      if (const std::uint32_t bi = band_of(t); bi != kNone && !bands[bi].run())
        bands[bi].listed.push_back(static_cast<std::uint32_t>(t));

  std::vector<Verdict> verdicts(bands.size());
  auto check = [&](std::size_t bi) {
    const Band band = expand(stack, bands[bi]);
    if (certified(stack, band)) return;
    const ir::Plane& plane = stack.sections[stack.links[band.link].lower_section].plane;
    // Local numbering: lower ring then upper ring (a composite repeats a
    // bridge vertex; the first local id of each mesh vertex is used).
    std::vector<Vec3> pos;
    std::vector<std::uint32_t> ids;
    for (const auto* ring : {&band.lower, &band.upper})
      for (std::uint32_t v : *ring) {
        ids.push_back(v);
        pos.push_back(mesh.positions[v]);
      }
    std::vector<std::uint32_t> sorted = ids;
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    std::vector<Vec3> upos(sorted.size());
    for (std::size_t i = 0; i < sorted.size(); ++i) upos[i] = mesh.positions[sorted[i]];
    auto local = [&](std::uint32_t v) {
      return static_cast<std::uint32_t>(std::lower_bound(sorted.begin(), sorted.end(), v) - sorted.begin());
    };
    std::vector<Triangle> tris;
    tris.reserve(band.triangles.size());
    for (std::size_t t : band.triangles) {
      const Triangle& g = mesh.triangles[t];
      tris.push_back({local(g[0]), local(g[1]), local(g[2])});
    }
    Verdict& verdict = verdicts[bi];
    verdict.crossings = count_crossings(upos, tris, plane, SIZE_MAX);
    if (verdict.crossings == 0) return;
    const std::vector<Vec3> P(pos.begin(), pos.begin() + static_cast<std::ptrdiff_t>(band.lower.size()));
    const std::vector<Vec3> Q(pos.begin() + static_cast<std::ptrdiff_t>(band.lower.size()), pos.end());
    const auto m = static_cast<std::uint32_t>(band.lower.size());
    const ir::Link& link = stack.links[band.link];
    const bool composite = link.lower.size() > 1 || link.upper.size() > 1;
    // A composite band must also not use an edge twice (tile_contours.cpp).
    auto keeps = [&](const Tiling& tiling) {
      if (composite && band_repeats_edge(band.lower, band.upper, tiling)) return false;
      std::vector<Triangle> global, trial;
      for (const Triangle& t : tiling.triangles) {
        Triangle g;
        for (int e = 0; e < 3; ++e) g[e] = t[e] < m ? band.lower[t[e]] : band.upper[t[e] - m];
        global.push_back(g);
        trial.push_back({local(g[0]), local(g[1]), local(g[2])});
      }
      if (count_crossings(upos, trial, plane, 1) != 0) return false;
      verdict.triangles = std::move(global);
      return true;
    };
    for (const TilingOptions& o : fallbacks(options.tiling))
      if (keeps(tile_contours(P, Q, o))) {
        verdict.replaced = describe(o);
        return;
      }
    if (composite)
      if (auto tiling = tile_composite_band(P, Q, band.lower, band.upper); tiling && keeps(*tiling))
        verdict.replaced = "the least-area tiling that spans no bridge point twice to one point";
  };

  parallel_for(bands.size(), options.threads, check);

  // Report in link order; splice each kept fallback in where its band was.
  std::vector<std::uint32_t> replace_band;  // sized at the first fallback kept
  bool any_replaced = false;
  for (std::size_t bi = 0; bi < bands.size(); ++bi) {
    const Verdict& v = verdicts[bi];
    if (v.crossings == 0) continue;
    const ir::Link& link = stack.links[bands[bi].link];
    const ir::Section& lo = stack.sections[link.lower_section];
    const ir::Section& hi = stack.sections[link.lower_section + 1];
    const ir::Contour& at = hi.contours[link.upper[0]];
    auto d =
        diags.report(DiagKind::TilingSelfIntersect, at.name_range,
                     "the optimal tiling of {} and {} crosses itself: {} pair{} of its triangles intersect",
                     side_name(lo, link.lower), side_name(hi, link.upper), v.crossings, v.crossings == 1 ? "" : "s");
    if (v.replaced) {
      d.note(SourceRange{}, "with {}; used {} instead, whose tiling does not cross itself", describe(options.tiling),
             *v.replaced);
      if (replace_band.empty()) replace_band.assign(mesh.triangles.size(), kNone);
      for (std::size_t t : expand(stack, bands[bi]).triangles) replace_band[t] = static_cast<std::uint32_t>(bi);
      any_replaced = true;
    } else {
      d.note(SourceRange{},
             "with {}; no other metric or search, normalised or not, gives a tiling that does not cross itself",
             describe(options.tiling));
      unit.crossing_links.push_back(static_cast<std::uint32_t>(bands[bi].link));
    }
  }
  if (!any_replaced) return;
  std::vector<Triangle> tris;
  std::vector<TriangleOrigin> origins;
  // Keep the room tile-contours left for the caps.
  tris.reserve(mesh.triangles.capacity());
  origins.reserve(mesh.triangle_origins.capacity());
  std::vector<bool> spliced(bands.size(), false);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const std::uint32_t bi = replace_band[t];
    if (bi == kNone) {
      tris.push_back(mesh.triangles[t]);
      origins.push_back(mesh.triangle_origins[t]);
    } else if (!spliced[bi]) {
      spliced[bi] = true;
      for (const Triangle& g : verdicts[bi].triangles) {
        tris.push_back(g);
        origins.push_back(mesh.triangle_origins[t]);
      }
    }
  }
  mesh.triangles = std::move(tris);
  mesh.triangle_origins = std::move(origins);
}

}  // namespace sdl
