// check: the linter. Reads the syntax tree and reports everything that would
// make the stack meaningless or the surface wrong, each pointing at the
// offending token: counts, names, bridges, polygon validity, planarity,
// section order and crossing, nesting. It reports every problem it finds and
// changes nothing; lower-to-ir relies on a tree that passed it.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "passes/input/contour_points.hpp"
#include "passes/pass.hpp"
#include "runtime/geometry/polygon.hpp"
#include "runtime/parallel.hpp"
#include "runtime/geometry/predicates.hpp"

namespace sdl {
namespace {

// Relative tolerance for planarity: a deviation above this fraction of the
// contour's (or section's) extent is reported.
constexpr double kPlanarityTolerance = 1e-3;

// The supported coordinate range. The geometry forms products of up to four
// coordinate differences (incircle lifts, volumes, squared lengths in plane
// fits and tiling costs) and sums them over whole stacks: with |x| <= 1e60
// every such product stays below 1e250, far from overflow (1.8e308), and a
// contour at least 1e-60 across keeps its squared areas far from underflow.
// Nothing physical comes near either end, in any unit.
constexpr double kMaxCoordinate = 1e60;
constexpr double kMinExtent = 1e-60;

struct Checker {
  const SourceFile* file;
  DiagnosticEngine& diags;
  // With --infer the names are about to be replaced: name clashes and gaps
  // mean nothing yet.
  bool names_decided = true;
  // With --repair=auto, self-intersections and overlaps are counted here and
  // left to repair-contours, which re-checks what it repaired.
  bool defer_repairable = false;
  std::size_t deferred = 0;

  SourceRange at(Span s) const { return {file, s}; }

  static std::string label(const ast::Section& s, const ast::Contour& c) {
    return s.name.text + "/" + c.name.text;
  }

  static std::string fmt_point(Vec3 p) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", p.x, p.y, p.z); }


  void check_counts(const ast::Section& s) {
    if (s.count && s.count->value != s.contours.size()) {
      diags.report(DiagKind::CountMismatch, at(s.name.span),
                   "section {} has {} contour{} but declares {}", s.name.text, s.contours.size(),
                   s.contours.size() == 1 ? "" : "s", s.count->value)
          .note(at(s.count->span), "count declared here");
    }
    for (const auto& c : s.contours) {
      if (c.count && c.count->value != c.points.size()) {
        diags.report(DiagKind::CountMismatch, at(c.name.span),
                     "contour {} has {} point{} but declares {}", label(s, c), c.points.size(),
                     c.points.size() == 1 ? "" : "s", c.count->value)
            .note(at(c.count->span), "count declared here");
      }
    }
  }

  void check_contour_names(const ast::Section& s) {
    std::unordered_map<std::string_view, const ast::Contour*> seen;
    for (const auto& c : s.contours) {
      auto [it, fresh] = seen.emplace(c.name.text, &c);
      if (!fresh)
        diags.report(DiagKind::DuplicateContour, at(c.name.span), "section {} has two contours named {}",
                     s.name.text, c.name.text)
            .note(at(it->second->name.span), "{} first defined here", label(s, *it->second));
    }
  }

  void check_bridges(const ast::Section& s, std::size_t index, std::size_t nsections) {
    for (const auto& c : s.contours) {
      for (const auto& adj : c.adjacencies) {
        bool next = adj.kind == ast::AdjacencyKind::Next;
        if (next && index + 1 == nsections)
          diags.report(DiagKind::DanglingAdjacency, at(adj.keyword),
                       "ADJNEXT in {}, but {} is the last section; the bridge is never used", label(s, c),
                       s.name.text);
        if (!next && index == 0)
          diags.report(DiagKind::DanglingAdjacency, at(adj.keyword),
                       "ADJPREV in {}, but {} is the first section; the bridge is never used", label(s, c),
                       s.name.text);
        for (const auto& b : adj.bridges) {
          if (b.contour.text == c.name.text) {
            diags.report(DiagKind::SelfBridge, at(b.contour.span), "bridge joins {} to itself", label(s, c));
            continue;
          }
          auto other = std::find_if(s.contours.begin(), s.contours.end(),
                                    [&](const ast::Contour& o) { return o.name.text == b.contour.text; });
          if (other == s.contours.end()) {
            auto d = diags.report(DiagKind::UnknownBridgeContour, at(b.contour.span),
                                  "bridge from {} names contour {}, which is not in section {}", label(s, c),
                                  b.contour.text, s.name.text);
            d.note(at(s.name.span), "section {} declared here", s.name.text);
            continue;
          }
          if (b.from && b.from->value >= c.points.size())
            diags.report(DiagKind::BridgeIndexRange, at(b.from->span),
                         "bridge point {} is out of range for {} ({} points, indices 0 to {})", b.from->value,
                         label(s, c), c.points.size(), c.points.empty() ? 0 : c.points.size() - 1);
          if (b.to && b.to->value >= other->points.size())
            diags.report(DiagKind::BridgeIndexRange, at(b.to->span),
                         "bridge point {} is out of range for {} ({} points, indices 0 to {})", b.to->value,
                         label(s, *other), other->points.size(),
                         other->points.empty() ? 0 : other->points.size() - 1)
                .note(at(other->name.span), "{} declared here", label(s, *other));
        }
      }
    }
  }

  // Per-contour polygon checks. Returns the effective points projected onto
  // the contour's plane when the contour is a valid polygon, for nesting.
  bool check_polygon(const ast::Section& s, const ast::Contour& c, std::vector<Vec2>& ring2d,
                     std::vector<Vec3>& pts, PlaneFit& fit) {
    if (!check_range(s, c)) return false;
    for (std::size_t i = 1; i < c.points.size(); ++i) {
      const auto& p = c.points[i - 1];
      const auto& q = c.points[i];
      if (p.x == q.x && p.y == q.y && p.z == q.z)
        diags.report(DiagKind::RepeatedPoint, at(q.span), "point {} of {} repeats point {}; the repeat is dropped",
                     i, label(s, c), i - 1);
    }
    if (c.points.size() >= 2) {
      const auto& f = c.points.front();
      const auto& l = c.points.back();
      if (f.x == l.x && f.y == l.y && f.z == l.z && c.points.size() > 2)
        diags.report(DiagKind::ClosingPoint, at(l.span),
                     "the last point of {} repeats the first; it is dropped (the closing edge is implied)",
                     label(s, c))
            .note(at(f.span), "first point here");
    }
    pts = effective_points(c);
    if (pts.size() < 3) {
      diags.report(DiagKind::TooFewPoints, at(c.name.span),
                   "contour {} has {} distinct point{}; a contour needs at least 3", label(s, c), pts.size(),
                   pts.size() == 1 ? "" : "s");
      return false;
    }
    fit = fit_plane(pts);
    const ir::Plane& plane = fit.plane;
    ring2d = project(plane, pts);
    if (all_collinear(ring2d)) {
      diags.report(DiagKind::DegenerateContour, at(c.name.span),
                   "contour {} encloses no area: its points are collinear", label(s, c));
      return false;
    }
    if (fit.max_deviation > kPlanarityTolerance * fit.extent) {
      std::size_t worst = 0;
      double dev = 0;
      for (std::size_t i = 0; i < c.points.size(); ++i) {
        double d = std::fabs(plane.distance({c.points[i].x, c.points[i].y, c.points[i].z}));
        if (d > dev) dev = d, worst = i;
      }
      diags.report(DiagKind::NonPlanarContour, at(c.points[worst].span),
                   "contour {} is not planar: point {} lies {:.3g} from the contour's least-squares plane "
                   "(tolerance {:.3g}, {:g}% of its extent {:.3g})",
                   label(s, c), worst, dev, kPlanarityTolerance * fit.extent, kPlanarityTolerance * 100,
                   fit.extent);
    }
    auto crossings = find_self_intersections(ring2d, 8);
    if (!crossings.empty() && defer_repairable) {
      ++deferred;
      return false;
    }
    if (!crossings.empty()) {
      // Map effective indices back to written points for the spans.
      std::vector<std::size_t> written = written_indices(c, pts.size());
      for (const auto& x : crossings) {
        std::size_t n = pts.size();
        std::size_t a0 = written[x.edge_a], a1 = written[(x.edge_a + 1) % n];
        std::size_t b0 = written[x.edge_b], b1 = written[(x.edge_b + 1) % n];
        Vec3 where = plane.origin + x.where.x * plane.u + x.where.y * plane.v;
        diags.report(DiagKind::SelfIntersection, at(c.points[a0].span),
                     "contour {} intersects itself: edge {}-{} crosses edge {}-{} at {}", label(s, c), a0, a1, b0,
                     b1, fmt_point(where))
            .note(at(c.points[b0].span), "edge {}-{} starts here", b0, b1);
      }
      return false;
    }
    return true;
  }

  // Coordinates the geometry cannot square, or a contour so small that its
  // areas underflow: one error for the contour, at its largest coordinate.
  bool check_range(const ast::Section& s, const ast::Contour& c) {
    std::size_t worst = 0;
    double big = 0;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      const auto& p = c.points[i];
      const double v[3] = {p.x, p.y, p.z};
      for (int a = 0; a < 3; ++a) {
        if (std::fabs(v[a]) > big) big = std::fabs(v[a]), worst = i;
        lo[a] = std::min(lo[a], v[a]);
        hi[a] = std::max(hi[a], v[a]);
      }
    }
    if (big > kMaxCoordinate) {
      const auto& p = c.points[worst];
      diags.report(DiagKind::CoordinateRange, at(p.span),
                   "point {} of {} is {}: coordinates must lie within +-{:g}, the range sdlc's geometry can "
                   "square and multiply without overflow; scale the input",
                   worst, label(s, c), fmt_point({p.x, p.y, p.z}), kMaxCoordinate);
      return false;
    }
    double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    if (c.points.size() >= 3 && extent > 0 && extent < kMinExtent) {
      diags.report(DiagKind::CoordinateRange, at(c.name.span),
                   "contour {} is only {:.3g} across: a contour must be at least {:g} across, or its areas "
                   "underflow; scale the input",
                   label(s, c), extent, kMinExtent);
      return false;
    }
    return true;
  }

  // Exactly: every point on the line through the first point and the one
  // farthest from it. (A zero signed area alone would also flag a bow tie.)
  // Which point defines the line does not matter: on finite points any one
  // apart from the first gives the same answer, found without hypot.
  static bool all_collinear(const std::vector<Vec2>& r) {
    std::size_t far = 0;
    bool finite = true;
    for (std::size_t i = 0; i < r.size() && finite; ++i) finite = std::isfinite(r[i].x) && std::isfinite(r[i].y);
    if (finite) {
      for (std::size_t i = 1; i < r.size() && far == 0; ++i)
        if (!(r[i] == r[0])) far = i;
      if (far == 0) return true;
    } else {
      double best = -1;
      for (std::size_t i = 1; i < r.size(); ++i)
        if (double d = norm(r[i] - r[0]); d > best) best = d, far = i;
      if (!(best > 0)) return true;
    }
    for (const auto& p : r)
      if (orient2d(r[0], r[far], p) != 0) return false;
    return true;
  }

  // For each effective point, the index of the written point it came from.
  static std::vector<std::size_t> written_indices(const ast::Contour& c, std::size_t count) {
    std::vector<std::size_t> out;
    out.reserve(count);
    for (std::size_t i = 0; i < c.points.size() && out.size() < count; ++i) {
      const auto& p = c.points[i];
      if (i > 0) {
        const auto& q = c.points[i - 1];
        if (p.x == q.x && p.y == q.y && p.z == q.z) continue;
      }
      out.push_back(i);
    }
    return out;
  }

  struct ContourGeom {
    const ast::Contour* contour = nullptr;
    std::vector<Vec3> points;
    PlaneFit fit;  // of `points` alone
    bool valid = false;
  };

  void check_section_geometry(const ast::Section& s, std::vector<ContourGeom>& geoms, PlaneFit& section_fit,
                              bool& section_ok) {
    std::size_t valid = 0;
    const ContourGeom* only = nullptr;
    for (auto& g : geoms)
      if (g.valid) ++valid, only = &g;
    section_ok = valid > 0;
    if (!section_ok) return;
    if (valid == 1) {
      section_fit = only->fit;  // the section's points are that contour's
    } else {
      std::vector<Vec3> all;
      for (auto& g : geoms)
        if (g.valid) all.insert(all.end(), g.points.begin(), g.points.end());
      section_fit = fit_plane(all);
    }
    const auto& plane = section_fit.plane;
    if (geoms.size() > 1 && section_fit.max_deviation > kPlanarityTolerance * section_fit.extent) {
      const ast::Contour* worst_c = nullptr;
      std::size_t worst = 0;
      double dev = 0;
      for (auto& g : geoms) {
        if (!g.valid) continue;
        for (std::size_t i = 0; i < g.contour->points.size(); ++i) {
          const auto& p = g.contour->points[i];
          double d = std::fabs(plane.distance({p.x, p.y, p.z}));
          if (d > dev) dev = d, worst = i, worst_c = g.contour;
        }
      }
      if (worst_c)
        diags.report(DiagKind::NonPlanarSection, at(worst_c->points[worst].span),
                     "section {} is not planar: point {} of {} lies {:.3g} from the section's least-squares plane "
                     "(tolerance {:.3g}, {:g}% of its extent {:.3g})",
                     s.name.text, worst, label(s, *worst_c), dev, kPlanarityTolerance * section_fit.extent,
                     kPlanarityTolerance * 100, section_fit.extent);
    }
    if (valid < 2) return;
    // Nesting and crossings between contours, in the section's plane.
    std::vector<std::vector<Vec2>> rings(geoms.size());
    std::vector<std::array<double, 4>> boxes(geoms.size());
    std::vector<std::vector<std::size_t>> around(geoms.size());  // contours that enclose each one
    for (std::size_t i = 0; i < geoms.size(); ++i) {
      if (!geoms[i].valid) continue;
      rings[i] = project(plane, geoms[i].points);
      auto& b = boxes[i];
      b = {INFINITY, INFINITY, -INFINITY, -INFINITY};
      for (auto p : rings[i]) b = {std::min(b[0], p.x), std::min(b[1], p.y), std::max(b[2], p.x), std::max(b[3], p.y)};
    }
    for (std::size_t i = 0; i < geoms.size(); ++i) {
      for (std::size_t j = i + 1; j < geoms.size(); ++j) {
        if (!geoms[i].valid || !geoms[j].valid) continue;
        const auto &bi = boxes[i], &bj = boxes[j];
        if (bi[2] < bj[0] || bj[2] < bi[0] || bi[3] < bj[1] || bj[3] < bi[1]) continue;
        const auto& ci = *geoms[i].contour;
        const auto& cj = *geoms[j].contour;
        auto crossings = find_crossings(rings[i], rings[j], 1);
        if (!crossings.empty() && defer_repairable) {
          ++deferred;
          continue;
        }
        if (!crossings.empty()) {
          Vec2 w = crossings.front().where;
          Vec3 where = plane.origin + w.x * plane.u + w.y * plane.v;
          diags.report(DiagKind::ContoursOverlap, at(cj.name.span), "contours {} and {} cross each other near {}",
                       label(s, ci), label(s, cj), fmt_point(where))
              .note(at(ci.name.span), "{} declared here", label(s, ci));
          continue;
        }
        if (ring_inside(rings[j], rings[i])) around[j].push_back(i);
        else if (ring_inside(rings[i], rings[j])) around[i].push_back(j);
      }
    }
    // One warning per nested contour, naming the innermost one around it.
    for (std::size_t i = 0; i < geoms.size(); ++i) {
      if (around[i].empty()) continue;
      std::size_t p = around[i].front();
      for (auto j : around[i])
        if (std::fabs(signed_area(rings[j])) < std::fabs(signed_area(rings[p]))) p = j;
      const auto& inner = *geoms[i].contour;
      const auto& outer = *geoms[p].contour;
      if (around[i].size() % 2 == 1)
        diags.report(DiagKind::NestedContour, at(inner.name.span),
                     "contour {} is a hole of {}: tiled with the holes of neighbouring sections and capped where it "
                     "ends",
                     label(s, inner), label(s, outer))
            .note(at(outer.name.span), "{} declared here", label(s, outer));
      else
        diags.report(DiagKind::NestedContour, at(inner.name.span),
                     "contour {} is an island in hole {}: a separate solid, tiled and capped like any contour",
                     label(s, inner), label(s, outer))
            .note(at(outer.name.span), "{} declared here", label(s, outer));
    }
  }

  struct SectionGeom {
    const ast::Section* section = nullptr;
    PlaneFit fit;
    Vec3 centroid;
    std::vector<const ast::Contour*> contours;  // valid ones
  };

  // Consecutive sections must lie strictly on one side of each other, in
  // the direction the stack goes from first to last.
  void check_stack(const std::vector<SectionGeom>& secs, unsigned threads) {
    if (secs.size() < 2) return;
    Vec3 up = secs.back().centroid - secs.front().centroid;
    Vec3 mean_normal{};
    for (const auto& s : secs) {
      Vec3 n = s.fit.plane.normal;
      if (dot(n, up) < 0 || (dot(n, up) == 0 && dot(n, mean_normal) < 0)) n = -n;
      mean_normal += n;
    }
    if (norm(up) == 0) up = mean_normal;
    up = normalized(up);
    // Each pair measured on worker threads, reported in order after.
    struct Side {
      std::size_t below = 0, total = 0;
      const ast::Contour* worst_c = nullptr;
      std::size_t worst_i = 0;
      double worst = INFINITY, tol = 0;
    };
    std::vector<Side> sides(secs.size() - 1);
    parallel_for(sides.size(), threads_for(sides.size(), 64, threads), [&](std::size_t k) {
      const auto& lo = secs[k];
      const auto& hi = secs[k + 1];
      Vec3 n = lo.fit.plane.normal;
      if (dot(n, up) < 0) n = -n;
      double scale = std::max(lo.fit.extent, hi.fit.extent);
      Side& side = sides[k];
      side.tol = 1e-9 * scale;
      for (const auto* c : hi.contours) {
        for (std::size_t i = 0; i < c->points.size(); ++i) {
          const auto& p = c->points[i];
          double d = dot(Vec3{p.x, p.y, p.z} - lo.fit.plane.origin, n);
          ++side.total;
          if (d <= side.tol) ++side.below;
          if (d < side.worst) side.worst = d, side.worst_c = c, side.worst_i = i;
        }
      }
    });
    for (std::size_t k = 0; k + 1 < secs.size(); ++k) {
      const auto& lo = secs[k];
      const auto& hi = secs[k + 1];
      const auto& [below, total, worst_c, worst_i, worst, tol] = sides[k];
      if (!worst_c || below == 0) continue;
      const auto& ls = *lo.section;
      const auto& hs = *hi.section;
      if (below == total) {
        diags.report(DiagKind::SectionOrder, at(hs.name.span),
                     "section {} is not stacked after {}: it lies {} the plane of {} while the stack runs the other way",
                     hs.name.text, ls.name.text, worst < -tol ? "below" : "in", ls.name.text)
            .note(at(ls.name.span), "{} declared here", ls.name.text);
      } else {
        diags.report(DiagKind::CrossingSections, at(worst_c->points[worst_i].span),
                     "sections {} and {} cross inside the contours: point {} of {} lies {:.3g} on the wrong side of "
                     "the plane of {}",
                     ls.name.text, hs.name.text, worst_i, label(hs, *worst_c), -worst, ls.name.text)
            .note(at(ls.name.span), "{} declared here", ls.name.text);
      }
    }
  }

  void check_name_gaps(const ast::File& f) {
    auto names = [](const ast::Section& s) {
      std::set<std::string_view> out;
      for (const auto& c : s.contours) out.insert(c.name.text);
      return out;
    };
    for (std::size_t k = 0; k + 2 < f.sections.size(); ++k) {
      auto a = names(f.sections[k]);
      auto b = names(f.sections[k + 1]);
      const auto& sc = f.sections[k + 2];
      for (const auto& c : sc.contours) {
        if (a.count(c.name.text) && !b.count(c.name.text)) {
          const auto& s0 = f.sections[k];
          auto first = std::find_if(s0.contours.begin(), s0.contours.end(),
                                    [&](const ast::Contour& x) { return x.name.text == c.name.text; });
          diags.report(DiagKind::NameGap, at(c.name.span),
                       "contour name {} appears in {} and {} but not in {}: they are two separate tubes",
                       c.name.text, s0.name.text, sc.name.text, f.sections[k + 1].name.text)
              .note(at(first->name.span), "{} here", label(s0, *first));
        }
      }
    }
  }

  // Everything about section k alone; reports into this checker's engine.
  bool check_section(const ast::File& f, std::size_t k, SectionGeom& sg, std::optional<ir::Plane>& plane) {
    const auto& s = f.sections[k];
    check_counts(s);
    if (names_decided) check_contour_names(s);
    check_bridges(s, k, f.sections.size());
    std::vector<ContourGeom> geoms(s.contours.size());
    for (std::size_t i = 0; i < s.contours.size(); ++i) {
      std::vector<Vec2> ring;
      geoms[i].contour = &s.contours[i];
      geoms[i].valid = check_polygon(s, s.contours[i], ring, geoms[i].points, geoms[i].fit);
    }
    sg.section = &s;
    bool ok = false;
    check_section_geometry(s, geoms, sg.fit, ok);
    if (!ok) return false;
    if (std::all_of(geoms.begin(), geoms.end(), [](const ContourGeom& g) { return g.valid; })) plane = sg.fit.plane;
    sg.centroid = sg.fit.plane.origin;
    for (auto& g : geoms)
      if (g.valid) sg.contours.push_back(g.contour);
    return true;
  }

  // Sections are checked on worker threads, each into an engine of its own,
  // then replayed in file order: the same diagnostics in the same order as
  // one thread would give.
  void run(const ast::File& f, unsigned threads, std::vector<std::optional<ir::Plane>>& planes) {
    const std::size_t n = f.sections.size();
    planes.assign(n, std::nullopt);
    DiagnosticOptions local_options = diags.options();
    local_options.error_limit = 0;
    std::vector<DiagnosticEngine> local(n, DiagnosticEngine(local_options));
    std::vector<SectionGeom> geom(n);
    std::vector<std::uint8_t> ok(n, 0);
    std::vector<std::size_t> deferred_in(n, 0);
    parallel_for(n, threads_for(n, 64, threads), [&](std::size_t k) {
      Checker c{file, local[k], names_decided, defer_repairable};
      ok[k] = c.check_section(f, k, geom[k], planes[k]);
      deferred_in[k] = c.deferred;
    });
    for (auto d : deferred_in) deferred += d;
    std::unordered_map<std::string_view, const ast::Section*> section_names;
    std::vector<SectionGeom> stack;
    for (std::size_t k = 0; k < n; ++k) {
      const auto& s = f.sections[k];
      auto [it, fresh] = section_names.emplace(s.name.text, &s);
      if (!fresh)
        diags.report(DiagKind::DuplicateSection, at(s.name.span), "two sections are named {}", s.name.text)
            .note(at(it->second->name.span), "{} first defined here", s.name.text);
      diags.replay(local[k]);
      if (ok[k]) stack.push_back(std::move(geom[k]));
    }
    check_stack(stack, threads);
    if (names_decided) check_name_gaps(f);
  }
};

}  // namespace

void run_check(Unit& unit, const CompileOptions& options, DiagnosticEngine& diags) {
  Checker checker{unit.source, diags, options.infer == InferMethod::Name, options.repair == RepairMode::Auto};
  checker.run(unit.ast, options.threads, unit.section_planes);
  unit.left_to_repair = checker.deferred;
}

}  // namespace sdl
