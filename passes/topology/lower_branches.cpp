// lower-branches: where m contours meet n, join each side's contours into one
// composite contour over their bridges (paper, Figures 3 and 4), so the
// tiler sees one ring per side. The composite is the outer boundary of the
// contours plus bridges, traced as a face of that planar graph; the bounded
// faces between two bridges are canyons, left to triangulate-canyons. No
// data point is added: a point at a single bridge appears twice in the ring.
// Bridges written without points (`{ ADJNEXT { C1 } }`, or added by
// --auto-bridges) are chosen here, in the section's plane, for contours A
// (where the bridge is written) and B:
//   - d_min: the distance of the closest pair of points, A_i and B_j;
//   - "close" means within tau = max(1.5 d_min, h / 2) of B's polygon, h the
//     spacing to the section the bridge tiles toward, tau capped at 15% of
//     the smaller contour's bounding-box diagonal (so a close pair of small
//     contours far apart in the stack is not all "close");
//   - the stretch of consecutive close points of A through A_i is a canyon
//     when it spans at least 3 edges and an arc of at least 2 tau, and A is
//     not close all around. Its two ends, each bridged to its nearest point
//     of B, are the canyon's openings: two bridges, unless they coincide or
//     cross each other or a contour;
//   - otherwise one bridge, A_i to B_j.
// The bridge's `why` records which rule chose it; --emit=sdl prints it.
// Bridges may not cross a contour of the group, run through a point that is
// not their own end, or cross each other (invalid-bridge).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "passes/pass.hpp"
#include "runtime/geometry/polygon.hpp"
#include "runtime/geometry/predicates.hpp"

namespace sdl {
namespace {

double dist_point_segment(Vec2 p, Vec2 a, Vec2 b) {
  Vec2 d = b - a;
  double len2 = dot(d, d);
  double t = len2 > 0 ? std::clamp(dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
  return norm(p - (a + t * d));
}

double dist_to_ring(Vec2 p, const std::vector<Vec2>& ring) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ring.size(); ++i)
    best = std::min(best, dist_point_segment(p, ring[i], ring[(i + 1) % ring.size()]));
  return best;
}

std::uint32_t nearest_point(Vec2 p, const std::vector<Vec2>& ring) {
  std::uint32_t best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (std::uint32_t i = 0; i < ring.size(); ++i) {
    double d = norm(ring[i] - p);
    if (d < bd) bd = d, best = i;
  }
  return best;
}

double diameter(const std::vector<Vec2>& r) {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (auto p : r) x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  return std::hypot(x1 - x0, y1 - y0);
}

struct AutoBridge {
  std::uint32_t a_point, b_point;
  std::string why;
};

// How close two contours must run, along how long a stretch, to be bridged
// across a canyon's openings rather than at their closest pair: within
// tau = max(1.5 d_min, spacing / 2), capped at 15% of the smaller contour's
// diameter, over at least 3 edges and an arc of at least 2 tau.
// `taken` lists point pairs (A index, B index) that a bridge of the other
// direction already joins: the same edge bridged toward both neighbouring
// sections would carry four triangles, so it is never chosen again.
std::vector<AutoBridge> choose_bridges(const std::vector<Vec2>& A, const std::vector<Vec2>& B, double spacing,
                                       bool allow_canyon,
                                       const std::vector<std::pair<std::uint32_t, std::uint32_t>>& taken = {}) {
  auto is_taken = [&](std::uint32_t i, std::uint32_t j) {
    return std::find(taken.begin(), taken.end(), std::make_pair(i, j)) != taken.end();
  };
  std::uint32_t ia = 0, ib = 0;
  double dmin = std::numeric_limits<double>::infinity();
  for (std::uint32_t i = 0; i < A.size(); ++i)
    for (std::uint32_t j = 0; j < B.size(); ++j) {
      double d = norm(A[i] - B[j]);
      if (d < dmin && !is_taken(i, j)) dmin = d, ia = i, ib = j;
    }
  std::vector<AutoBridge> closest{{ia, ib, fmt::format("closest pair of points, {:.4g} apart", dmin)}};
  if (!allow_canyon) return closest;
  double tau = std::max(1.5 * dmin, 0.5 * spacing);
  tau = std::min(tau, 0.15 * std::min(diameter(A), diameter(B)));
  if (!(tau > dmin)) return closest;
  const auto n = static_cast<std::uint32_t>(A.size());
  std::vector<char> close(n);
  std::uint32_t count = 0;
  for (std::uint32_t i = 0; i < n; ++i) count += close[i] = dist_to_ring(A[i], B) <= tau;
  if (count >= n) return closest;  // one contour hugs the other all around: no openings
  std::uint32_t s = ia, e = ia;
  while (close[(s + n - 1) % n] && (s + n - 1) % n != e) s = (s + n - 1) % n;
  while (close[(e + 1) % n] && (e + 1) % n != s) e = (e + 1) % n;
  std::uint32_t edges = (e + n - s) % n;
  double arc = 0;
  for (std::uint32_t k = s; k != e; k = (k + 1) % n) arc += norm(A[(k + 1) % n] - A[k]);
  if (edges < 3 || arc < 2 * tau) return closest;
  std::uint32_t js = nearest_point(A[s], B), je = nearest_point(A[e], B);
  if (js == je || is_taken(s, js) || is_taken(e, je)) return closest;
  std::string why = fmt::format("canyon: the contours run within {:.4g} of each other along {} edges; bridged across "
                                "its two openings",
                                tau, edges);
  return {{s, js, why}, {e, je, why}};
}

struct HalfEdge {
  std::uint32_t from, to;
  bool visited = false;
};

// Faces of the planar graph formed by the group's contours (edges in their
// counter-clockwise direction) and bridges (both directions), traced with
// the face on the right: the unbounded face comes out counter-clockwise
// (the composite), bounded ones clockwise (canyons).
struct FaceTracer {
  std::map<std::uint32_t, Vec2> pos;
  std::vector<HalfEdge> edges;
  std::map<std::uint32_t, std::vector<std::uint32_t>> out;  // vertex -> half-edge ids

  void add(std::uint32_t a, std::uint32_t b) {
    out[a].push_back(static_cast<std::uint32_t>(edges.size()));
    edges.push_back({a, b});
  }

  // The first outgoing half-edge counter-clockwise from the way back.
  std::uint32_t next(std::uint32_t e) const {
    auto v = edges[e].to;
    Vec2 back = pos.at(edges[e].from) - pos.at(v);
    double base = std::atan2(back.y, back.x);
    std::uint32_t best = e;
    double best_delta = 10;
    for (auto o : out.at(v)) {
      Vec2 d = pos.at(edges[o].to) - pos.at(v);
      double delta = std::atan2(d.y, d.x) - base;
      while (delta <= 0) delta += 2 * std::numbers::pi;
      while (delta > 2 * std::numbers::pi) delta -= 2 * std::numbers::pi;
      if (delta < best_delta) best_delta = delta, best = o;
    }
    return best;
  }

  std::vector<std::vector<std::uint32_t>> faces() {
    std::vector<std::vector<std::uint32_t>> result;
    for (std::uint32_t start = 0; start < edges.size(); ++start) {
      if (edges[start].visited) continue;
      std::vector<std::uint32_t> face;
      std::uint32_t e = start;
      for (std::size_t guard = 0; guard <= edges.size() && !edges[e].visited; ++guard) {
        edges[e].visited = true;
        face.push_back(edges[e].from);
        e = next(e);
      }
      if (e != start) return {};  // the walk did not close: the graph is not a plane embedding
      result.push_back(std::move(face));
    }
    return result;
  }

  double area(const std::vector<std::uint32_t>& face) const {
    std::vector<Vec2> ring;
    for (auto v : face) ring.push_back(pos.at(v));
    return signed_area(ring);
  }
};

bool segments_cross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  int o1 = orient2d(a, b, c), o2 = orient2d(a, b, d), o3 = orient2d(c, d, a), o4 = orient2d(c, d, b);
  return o1 * o2 < 0 && o3 * o4 < 0;
}


struct Builder {
  Unit& unit;
  DiagnosticEngine& diags;

  std::string label(const ir::Section& s, std::uint32_t c) const { return s.name + "/" + s.contours[c].name; }

  // Two canyon bridges must cross neither each other nor either contour.
  static bool canyon_bridges_clear(const ir::Section& sec, std::uint32_t a, std::uint32_t b,
                                   const std::vector<AutoBridge>& chosen) {
    auto P = [&](std::uint32_t c, std::uint32_t i) { return sec.plane.project(sec.contours[c].points[i]); };
    for (std::size_t x = 0; x < chosen.size(); ++x) {
      Vec2 p = P(a, chosen[x].a_point), q = P(b, chosen[x].b_point);
      for (std::size_t y = x + 1; y < chosen.size(); ++y)
        if (segments_cross(p, q, P(a, chosen[y].a_point), P(b, chosen[y].b_point))) return false;
      for (auto c : {a, b}) {
        const auto n = static_cast<std::uint32_t>(sec.contours[c].points.size());
        for (std::uint32_t i = 0; i < n; ++i)
          if (segments_cross(p, q, P(c, i), P(c, (i + 1) % n))) return false;
      }
    }
    return true;
  }

  // Chooses points for the group's bridges that have none.
  void resolve_bridges(std::uint32_t k, ir::Direction dir, const std::vector<std::uint32_t>& group) {
    auto& sec = unit.stack.sections[k];
    const auto& sections = unit.stack.sections;
    std::uint32_t other = dir == ir::Direction::Next ? k + 1 : k - 1;
    double spacing = other < sections.size() ? std::fabs(sections[other].plane.distance(sec.plane.origin)) : 0.0;
    std::vector<ir::Bridge> added;
    for (auto& b : sec.bridges) {
      if (b.direction != dir || b.has_points) continue;
      if (std::find(group.begin(), group.end(), b.a) == group.end()) continue;
      auto A = project(sec.plane, sec.contours[b.a].points);
      auto B = project(sec.plane, sec.contours[b.b].points);
      std::vector<std::pair<std::uint32_t, std::uint32_t>> taken;
      for (const auto& o : sec.bridges) {
        if (o.direction == dir || !o.has_points) continue;
        if (o.a == b.a && o.b == b.b) taken.emplace_back(o.a_point, o.b_point);
        if (o.a == b.b && o.b == b.a) taken.emplace_back(o.b_point, o.a_point);
      }
      std::vector<AutoBridge> chosen;
      if (taken.size() == 2) {
        // The other direction bridges these contours across a canyon: this
        // one takes the same two bridges, so the composite goes on through
        // the section and neither canyon is surface (triangulate-canyons
        // skips such a pair). Any other bridge would lie in or across that canyon,
        // whose face then meets this side's band at four triangles.
        const char* other = dir == ir::Direction::Next ? "ADJPREV" : "ADJNEXT";
        for (auto [i, j] : taken)
          chosen.push_back({i, j, fmt::format("the {} bridges' canyon: the composite goes on through the section", other)});
      } else {
        // Beside a single bridge of the other direction, a canyon would
        // hold that bridge: its face and both bands would meet on it.
        chosen = choose_bridges(A, B, spacing, taken.empty(), taken);
        if (chosen.size() > 1 && !canyon_bridges_clear(sec, b.a, b.b, chosen))
          chosen = choose_bridges(A, B, spacing, false, taken);
      }
      b.has_points = true;
      b.automatic = true;
      b.a_point = chosen[0].a_point;
      b.b_point = chosen[0].b_point;
      b.why = b.why.empty() ? chosen[0].why : b.why + "; " + chosen[0].why;
      for (std::size_t i = 1; i < chosen.size(); ++i) {
        ir::Bridge extra = b;
        extra.a_point = chosen[i].a_point;
        extra.b_point = chosen[i].b_point;
        added.push_back(extra);
      }
    }
    sec.bridges.insert(sec.bridges.end(), added.begin(), added.end());
  }

  // Both directions bridge b's two contours by the same two bridges: one
  // canyon, open on both sides, whose bridges each carry one triangle of
  // each band.
  static bool shares_canyon(const ir::Section& sec, const ir::Bridge& b) {
    std::vector<std::array<std::uint32_t, 4>> mine, theirs;
    for (const auto& o : sec.bridges) {
      if (!o.has_points) continue;
      std::array<std::uint32_t, 4> key;
      if (o.a == b.a && o.b == b.b) key = {o.a, o.a_point, o.b, o.b_point};
      else if (o.a == b.b && o.b == b.a) key = {o.b, o.b_point, o.a, o.a_point};
      else continue;
      (o.direction == b.direction ? mine : theirs).push_back(key);
    }
    std::sort(mine.begin(), mine.end());
    std::sort(theirs.begin(), theirs.end());
    return mine.size() == 2 && mine == theirs;
  }

  // A bridge may not cross a contour of its section or another bridge.
  bool bridges_valid(std::uint32_t k, ir::Direction dir, const std::vector<std::uint32_t>& group) {
    const auto& sec = unit.stack.sections[k];
    auto P = [&](std::uint32_t c, std::uint32_t i) { return sec.plane.project(sec.contours[c].points[i]); };
    // Messages number points as written.
    auto F = [&](std::uint32_t c, std::uint32_t i) {
      const auto& fi = sec.contours[c].file_index;
      return i < fi.size() ? fi[i] : i;
    };
    bool ok = true;
    for (std::size_t bi = 0; bi < sec.bridges.size(); ++bi) {
      const auto& b = sec.bridges[bi];
      if (b.direction != dir || std::find(group.begin(), group.end(), b.a) == group.end()) continue;
      Vec2 p = P(b.a, b.a_point), q = P(b.b, b.b_point);
      bool bad = false;
      for (auto c : group) {
        const auto n = static_cast<std::uint32_t>(sec.contours[c].points.size());
        for (std::uint32_t i = 0; i < n && !bad; ++i) {
          // Crossing an edge, or running through a point that is not its own end.
          Vec2 r = P(c, i);
          bool own_end = (c == b.a && i == b.a_point) || (c == b.b && i == b.b_point);
          bool through = !own_end && orient2d(p, q, r) == 0 && std::min(p.x, q.x) <= r.x &&
                         r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y && r.y <= std::max(p.y, q.y);
          if (through) {
            diags.report(DiagKind::InvalidBridge, b.range,
                         "the bridge from {} point {} to {} point {} runs through point {} of {}", label(sec, b.a),
                         F(b.a, b.a_point), label(sec, b.b), F(b.b, b.b_point), F(c, i), label(sec, c));
            bad = true;
          } else if (segments_cross(p, q, r, P(c, (i + 1) % n))) {
            diags.report(DiagKind::InvalidBridge, b.range,
                         "the bridge from {} point {} to {} point {} crosses edge {}-{} of {}", label(sec, b.a),
                         F(b.a, b.a_point), label(sec, b.b), F(b.b, b.b_point), F(c, i), F(c, (i + 1) % n),
                         label(sec, c));
            bad = true;
          }
        }
      }
      for (std::size_t bj = 0; bj < sec.bridges.size() && !bad; ++bj) {
        const auto& o = sec.bridges[bj];
        bool same_edge = o.has_points && ((o.a == b.a && o.a_point == b.a_point && o.b == b.b && o.b_point == b.b_point) ||
                                          (o.a == b.b && o.a_point == b.b_point && o.b == b.a && o.b_point == b.a_point));
        if (o.direction != dir && same_edge && !shares_canyon(sec, b)) {
          diags.report(DiagKind::InvalidBridge, b.range,
                       "this bridge from {} point {} to {} point {} is also the {} bridge: an edge bridged toward "
                       "both neighbouring sections would carry four triangles; move one of them",
                       label(sec, b.a), F(b.a, b.a_point), label(sec, b.b), F(b.b, b.b_point),
                       o.direction == ir::Direction::Next ? "ADJNEXT" : "ADJPREV")
              .note(o.range, "the other bridge");
          bad = true;
        }
        if (bj <= bi || o.direction != dir || !o.has_points) continue;
        if (segments_cross(p, q, P(o.a, o.a_point), P(o.b, o.b_point))) {
          diags.report(DiagKind::InvalidBridge, b.range, "two bridges of section {} cross each other", sec.name)
              .note(o.range, "the other bridge");
          bad = true;
        }
      }
      ok = ok && !bad;
    }
    return ok;
  }

  // Composite ring and canyons of one side of a link; false on error.
  bool build(std::uint32_t li, std::uint32_t k, ir::Direction dir, const std::vector<std::uint32_t>& group,
             std::vector<std::uint32_t>& ring) {
    resolve_bridges(k, dir, group);
    if (!bridges_valid(k, dir, group)) return false;
    const auto& sec = unit.stack.sections[k];
    // Holes run clockwise: traced in the mirror image they are ordinary
    // contours, and their composite comes out clockwise, as a hole should.
    const bool holes = sec.contours[group.front()].depth % 2 == 1;
    const double flip = holes ? -1 : 1;
    FaceTracer ft;
    for (auto c : group) {
      const auto& ct = sec.contours[c];
      const auto n = static_cast<std::uint32_t>(ct.points.size());
      for (std::uint32_t i = 0; i < n; ++i) {
        const Vec2 p = sec.plane.project(ct.points[i]);
        ft.pos[ct.first_vertex + i] = Vec2{p.x, flip * p.y};
        ft.add(ct.first_vertex + i, ct.first_vertex + (i + 1) % n);
      }
    }
    for (const auto& b : sec.bridges) {
      if (b.direction != dir || std::find(group.begin(), group.end(), b.a) == group.end()) continue;
      std::uint32_t va = sec.contours[b.a].first_vertex + b.a_point;
      std::uint32_t vb = sec.contours[b.b].first_vertex + b.b_point;
      ft.add(va, vb);
      ft.add(vb, va);
    }
    auto faces = ft.faces();
    std::vector<std::uint32_t> outer;
    std::vector<std::vector<std::uint32_t>> canyons;
    std::size_t positive = 0;
    for (auto& f : faces) {
      if (ft.area(f) > 0) {
        ++positive;
        outer = f;
      } else {
        canyons.push_back(f);
      }
    }
    // Contour interiors are not traced (their edges run one way only), so
    // exactly one face must enclose positive area: the composite.
    if (positive != 1) {
      std::string names;
      for (auto c : group) names += (names.empty() ? "" : ", ") + label(sec, c);
      diags.report(DiagKind::InvalidBridge, sec.contours[group.front()].name_range,
                   "the bridges of {} do not join them into one composite contour", names);
      return false;
    }
    ring = std::move(outer);
    auto tube = sec.contours[group.front()].tube;
    for (auto& f : canyons) {
      // Counter-clockwise in the plane; between holes the material is below
      // an ADJNEXT canyon, so it faces the other way.
      if (!holes) std::reverse(f.begin(), f.end());
      ir::Canyon cy;
      cy.section = k;
      cy.link = li;
      cy.ring = std::move(f);
      cy.faces_up = (dir == ir::Direction::Prev) != holes;
      cy.tube = tube;
      unit.stack.canyons.push_back(std::move(cy));
    }
    return true;
  }
};

}  // namespace

void run_lower_branches(Unit& unit, const CompileOptions&, DiagnosticEngine& diags) {
  Builder b{unit, diags};
  unit.stack.canyons.clear();
  for (std::uint32_t li = 0; li < unit.stack.links.size(); ++li) {
    auto& link = unit.stack.links[li];
    if (link.lower.size() > 1) b.build(li, link.lower_section, ir::Direction::Next, link.lower, link.lower_ring);
    if (link.upper.size() > 1) b.build(li, link.lower_section + 1, ir::Direction::Prev, link.upper, link.upper_ring);
  }
}

}  // namespace sdl
