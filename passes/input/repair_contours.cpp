// repair-contours: with --repair=auto, turns the contours real tools write
// into the simple, disjoint contours the rest of the compiler needs, and says
// what it changed. Runs after check (which, under auto, leaves
// self-intersections and overlaps to this pass) and before inference, so
// inference, --emit=sdl and `sdlc infer` see and write the repaired tree.
//   - A contour that crosses or touches itself is cut at each crossing into
//     simple loops; the region kept is where the trace winds around at least
//     once (nonzero winding), so a figure-eight becomes two contours, a
//     keyhole (a zero-width channel to a hole) an outer contour and a hole,
//     a zero-width spike or a doubled-back point disappears, and a curl
//     inside the body is absorbed. Loops under kTinyLoop of the contour's
//     largest loop are dropped. Cuts use the data points only: at a proper
//     crossing each loop closes by the chord between the points before and
//     after it, so no point is added.
//   - Contours of one section that cross and belong to one object (under
//     --infer, or sharing a name group: the name without a trailing `_<n>`,
//     the importers' convention) are replaced by their union
//     (Boost.Geometry); points where the boundaries cross are added, counted
//     in the warning.
// Every repair is a warning naming the contour, what was done and the area
// before and after. The repaired tree is then checked again strictly; what
// is still wrong is reported as check would without --repair.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

// Boost.Geometry's rescale policy trips GCC's -Wmaybe-uninitialized once
// inlined here (a false positive inside the library).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include "passes/input/contour_points.hpp"
#include "passes/pass.hpp"
#include "runtime/geometry/overlap.hpp"
#include "runtime/geometry/polygon.hpp"
#include "runtime/geometry/predicates.hpp"
#include "runtime/union_find.hpp"

namespace sdl {
namespace {

namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgPolygon = bg::model::polygon<BgPoint, false, true>;  // counter-clockwise, closed
using BgMulti = bg::model::multi_polygon<BgPolygon>;
// Where Boost.Geometry's union throws (its integer rescaling overflows on
// coordinates of very different sizes, which the checker's range allows),
// the contours stay as they are and check's error stands.

// A loop smaller than this fraction of its contour's largest loop is a slip
// of the pen where the trace crossed itself, and is dropped.
constexpr double kTinyLoop = 0.01;

// A point of a ring: its coordinates in the section's drop-axis projection
// (exact: two of the written coordinates) and the written point it is.
struct Node {
  Vec2 q;
  ast::Point p;
  bool added = false;
};
using Ring = std::vector<Node>;

std::vector<Vec2> coords(const Ring& r) {
  std::vector<Vec2> out;
  out.reserve(r.size());
  for (const auto& n : r) out.push_back(n.q);
  return out;
}

double ring_area(const Ring& r) { return signed_area(coords(r)); }

// The coordinate a section's plane depends on least is dropped: the
// projection keeps the written doubles, so exact predicates on it decide
// what they would on the plane (up to a consistent mirror).
struct Projection {
  int drop = 2;
  ir::Plane plane;
  Vec2 operator()(const ast::Point& p) const {
    return drop == 0 ? Vec2{p.y, p.z} : drop == 1 ? Vec2{p.z, p.x} : Vec2{p.x, p.y};
  }
  // A new point on the plane at projected q.
  ast::Point lift(Vec2 q, Span span) const {
    const Vec3 n = plane.normal, o = plane.origin;
    ast::Point p;
    p.span = span;
    if (drop == 0) p.y = q.x, p.z = q.y, p.x = o.x - (n.y * (p.y - o.y) + n.z * (p.z - o.z)) / n.x;
    if (drop == 1) p.z = q.x, p.x = q.y, p.y = o.y - (n.x * (p.x - o.x) + n.z * (p.z - o.z)) / n.y;
    if (drop == 2) p.x = q.x, p.y = q.y, p.z = o.z - (n.x * (p.x - o.x) + n.y * (p.y - o.y)) / n.z;
    return p;
  }
};

Projection projection_of(const ast::Section& s) {
  std::vector<Vec3> all;
  for (const auto& c : s.contours)
    for (const auto& p : c.points) all.push_back({p.x, p.y, p.z});
  Projection pr;
  pr.plane = fit_plane(all).plane;
  Vec3 n = pr.plane.normal;
  double ax = std::fabs(n.x), ay = std::fabs(n.y), az = std::fabs(n.z);
  pr.drop = az >= ax && az >= ay ? 2 : ay >= ax ? 1 : 0;
  return pr;
}

Ring ring_of(const ast::Contour& c, const Projection& pr) {
  Ring r;
  for (const auto& p : c.points) {
    Vec2 q = pr(p);
    if (r.empty() || !(r.back().q == q)) r.push_back({q, p});
  }
  while (r.size() > 1 && r.front().q == r.back().q) r.pop_back();
  return r;
}

// r[i], r[i+1], ..., r[j], indices mod n.
Ring slice(const Ring& r, std::size_t i, std::size_t j) {
  const std::size_t n = r.size();
  Ring out;
  for (std::size_t k = i % n;; k = (k + 1) % n) {
    out.push_back(r[k]);
    if (k == j % n) break;
  }
  return out;
}

bool on_open_segment(Vec2 p, Vec2 a, Vec2 b) {
  if (p == a || p == b || orient2d(a, b, p) != 0) return false;
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

struct SplitStats {
  std::size_t crossings = 0, touches = 0, spikes = 0;
};

// Cuts a ring at its crossings and touches until every piece is simple.
// Each cut makes both pieces strictly smaller, so this ends; pieces of
// fewer than 3 points or no area (what is left of a spike) are dropped.
std::vector<Ring> split_simple(Ring start, const Projection& pr, SplitStats& st) {
  std::vector<Ring> work{std::move(start)}, out;
  while (!work.empty()) {
    Ring r = std::move(work.back());
    work.pop_back();
    Ring clean;
    for (auto& n : r)
      if (clean.empty() || !(clean.back().q == n.q)) clean.push_back(n);
    while (clean.size() > 1 && clean.front().q == clean.back().q) clean.pop_back();
    r = std::move(clean);
    if (r.size() < 3) {
      st.spikes += !r.empty();
      continue;
    }
    auto q = coords(r);
    auto x = find_self_intersections(q, 1);
    if (signed_area(q) == 0 && x.empty()) {
      ++st.spikes;
      continue;
    }
    if (x.empty()) {
      out.push_back(std::move(r));
      continue;
    }
    const std::size_t n = r.size(), a = x[0].edge_a, b = x[0].edge_b;
    if (b == a + 1 || (a == 0 && b == n - 1)) {  // adjacent edges folding back: a spike
      r.erase(r.begin() + static_cast<std::ptrdiff_t>(b == a + 1 ? a + 1 : 0));
      ++st.spikes;
      work.push_back(std::move(r));
      continue;
    }
    const std::size_t a1 = (a + 1) % n, b1 = (b + 1) % n;
    auto repeat = [&](std::size_t k, std::size_t m) {  // r[k] == r[m]
      work.push_back(slice(r, k, (m + n - 1) % n));
      work.push_back(slice(r, m, (k + n - 1) % n));
      ++st.touches;
    };
    auto pinch = [&](std::size_t k, std::size_t e) {  // r[k] inside edge e
      work.push_back(slice(r, k, e));
      work.push_back(slice(r, (e + 1) % n, k));
      ++st.touches;
    };
    if (q[a] == q[b]) repeat(a, b);
    else if (q[a] == q[b1]) repeat(a, b1);
    else if (q[a1] == q[b]) repeat(a1, b);
    else if (q[a1] == q[b1]) repeat(a1, b1);
    else if (on_open_segment(q[b], q[a], q[a1])) pinch(b, a);
    else if (on_open_segment(q[b1], q[a], q[a1])) pinch(b1, a);
    else if (on_open_segment(q[a], q[b], q[b1])) pinch(a, b);
    else if (on_open_segment(q[a1], q[b], q[b1])) pinch(a1, b);
    else {  // a proper crossing: each loop closes by a chord, or through the
            // crossing point (added) when the chord leaves it no area
      Node at{x[0].where, pr.lift(x[0].where, r[a].p.span), true};
      for (Ring loop : {slice(r, a1, b), slice(r, b1, a)}) {
        if (loop.size() < 3 || signed_area(coords(loop)) == 0) loop.insert(loop.begin(), at);
        work.push_back(std::move(loop));
      }
      ++st.crossings;
    }
  }
  return out;
}

bool rings_cross_properly(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    Vec2 p = a[i], p1 = a[(i + 1) % a.size()];
    for (std::size_t j = 0; j < b.size(); ++j) {
      Vec2 s = b[j], s1 = b[(j + 1) % b.size()];
      int o1 = orient2d(p, p1, s), o2 = orient2d(p, p1, s1);
      if (o1 * o2 >= 0) continue;
      if (orient2d(s, s1, p) * orient2d(s, s1, p1) < 0) return true;
    }
  }
  return false;
}

// Times `scale` (overlay_scale of the rings' spread: a power of two, so
// from_bg's division gives the written points back exactly).
BgPolygon to_bg(const Ring& r, double scale) {
  BgPolygon poly;
  for (const auto& n : r) poly.outer().push_back({n.q.x * scale, n.q.y * scale});
  poly.outer().push_back({r.front().q.x * scale, r.front().q.y * scale});
  bg::correct(poly);
  return poly;
}

// overlay_scale for the spread of these rings' points.
template <class Rings, class Pick>
double scale_for(const Rings& rings, Pick&& pick) {
  const double inf = std::numeric_limits<double>::infinity();
  Box2 all{{inf, inf}, {-inf, -inf}};
  for (const auto& x : rings)
    for (const auto& n : pick(x)) all = all.with({n.q, n.q});
  return overlay_scale(all.spread());
}

struct PointIndex {
  std::unordered_map<std::uint64_t, std::vector<Node>> by_x;
  static std::uint64_t key(double x) {
    std::uint64_t k;
    std::memcpy(&k, &x, sizeof k);
    return k;
  }
  void add(const Ring& r) {
    for (const auto& n : r) by_x[key(n.q.x)].push_back(n);
  }
  // The written point at q, else a new one on the section's plane.
  Node find(Vec2 q, const Projection& pr, Span span) const {
    if (auto it = by_x.find(key(q.x)); it != by_x.end())
      for (const auto& n : it->second)
        if (n.q == q) return n;
    return {q, pr.lift(q, span), true};
  }
};

// Boost.Geometry's result back into rings of nodes: outers and holes.
void from_bg(const BgMulti& m, double scale, const PointIndex& index, const Projection& pr, Span span,
             std::vector<Ring>& outers, std::vector<Ring>& holes) {
  auto ring = [&](const auto& bgring) {
    Ring r;
    for (std::size_t i = 0; i + 1 < bgring.size(); ++i)
      r.push_back(index.find({bgring[i].x() / scale, bgring[i].y() / scale}, pr, span));
    return r;
  };
  for (const auto& poly : m) {
    outers.push_back(ring(poly.outer()));
    for (const auto& in : poly.inners()) holes.push_back(ring(in));
  }
}

// The region a self-crossing trace bounds, from its simple pieces: nonzero
// winding. Pieces that do not cross nest; a piece is a boundary where the
// winding number changes from zero to nonzero across it.
struct Resolved {
  std::vector<Ring> outers, holes;
  std::size_t dropped_loops = 0, added_points = 0;
  double before = 0, after = 0;
};

// Gaps a union leaves between traces drawn against each other: holes under
// kTinyLoop of the largest outer contour are filled.
void drop_tiny_holes(Resolved& res);

// The area after and the points added, and the rings largest first.
void finish(Resolved& res) {
  for (const auto& r : res.outers) res.after += std::fabs(ring_area(r));
  for (const auto& r : res.holes) res.after -= std::fabs(ring_area(r));
  for (const auto* v : {&res.outers, &res.holes})
    for (const auto& r : *v)
      for (const auto& nd : r) res.added_points += nd.added;
  auto by_area = [](const Ring& a, const Ring& b) { return std::fabs(ring_area(a)) > std::fabs(ring_area(b)); };
  std::sort(res.outers.begin(), res.outers.end(), by_area);
  std::sort(res.holes.begin(), res.holes.end(), by_area);
}


Resolved resolve_kept(std::vector<Ring> pieces, const Projection& pr, Span span, double tiny) {
  Resolved res;
  double largest = 0;
  for (const auto& p : pieces) largest = std::max(largest, std::fabs(ring_area(p)));
  std::vector<Ring> kept;
  for (auto& p : pieces) {
    if (std::fabs(ring_area(p)) < tiny * largest) ++res.dropped_loops;
    else kept.push_back(std::move(p));
  }
  const std::size_t n = kept.size();
  std::vector<std::vector<Vec2>> q(n);
  std::vector<double> area(n);
  for (std::size_t i = 0; i < n; ++i) q[i] = coords(kept[i]), area[i] = signed_area(q[i]);
  bool crossing = false;
  for (std::size_t i = 0; i < n && !crossing; ++i)
    for (std::size_t j = i + 1; j < n && !crossing; ++j) crossing = rings_cross_properly(q[i], q[j]);
  if (crossing) {  // chords of different cuts cross: take the union of every loop
    BgMulti acc;
    PointIndex index;
    const double scale = scale_for(kept, [](const Ring& r) -> const Ring& { return r; });
    try {
      for (auto& k : kept) {
        index.add(k);
        BgMulti next;
        bg::union_(acc, to_bg(k, scale), next);
        acc = std::move(next);
      }
    } catch (const std::exception&) {
      return {};  // Boost.Geometry gave up: see the note at BgMulti
    }
    from_bg(acc, scale, index, pr, span, res.outers, res.holes);
    drop_tiny_holes(res);
  } else {
    // Containers of each piece, and the winding number just inside it.
    std::vector<int> winding(n, 0), parent(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
      winding[i] = area[i] > 0 ? 1 : -1;
      for (std::size_t j = 0; j < n; ++j) {
        if (i == j || std::fabs(area[j]) <= std::fabs(area[i]) || !ring_inside(q[i], q[j])) continue;
        winding[i] += area[j] > 0 ? 1 : -1;
        if (parent[i] < 0 || std::fabs(area[j]) < std::fabs(area[static_cast<std::size_t>(parent[i])])) parent[i] = static_cast<int>(j);
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      bool filled = winding[i] != 0;
      bool outside_filled = parent[i] >= 0 && winding[static_cast<std::size_t>(parent[i])] != 0;
      if (filled == outside_filled) continue;  // absorbed: the same on both sides
      (filled ? res.outers : res.holes).push_back(std::move(kept[i]));
    }
  }
  finish(res);
  return res;
}

void drop_tiny_holes(Resolved& res) {
  double largest = 0;
  for (const auto& r : res.outers) largest = std::max(largest, std::fabs(ring_area(r)));
  res.dropped_loops += std::erase_if(res.holes, [&](const Ring& r) { return std::fabs(ring_area(r)) < kTinyLoop * largest; });
}

// `before` is the area of every loop as cut, tiny ones included.
Resolved resolve(const std::vector<Ring>& pieces, const Projection& pr, Span span) {
  Resolved res = resolve_kept(pieces, pr, span, kTinyLoop);
  res.before = resolve_kept(pieces, pr, span, 0).after;
  return res;
}

// The importers' convention: `name_2`, `name_3` are more contours of `name`.
std::string_view name_group(std::string_view name) {
  auto us = name.rfind('_');
  if (us == std::string_view::npos || us == 0 || us + 1 == name.size()) return name;
  for (auto c : name.substr(us + 1))
    if (c < '0' || c > '9') return name;
  return name.substr(0, us);
}

struct SectionRepair {
  const SourceFile* file;
  ast::Section& s;
  const CompileOptions& options;
  DiagnosticEngine& diags;
  Projection pr;
  std::unordered_set<std::string> names;
  bool changed = false;

  SectionRepair(const SourceFile* f, ast::Section& sec, const CompileOptions& o, DiagnosticEngine& d)
      : file(f), s(sec), options(o), diags(d), pr(projection_of(sec)) {}

  SourceRange at(Span sp) const { return {file, sp}; }
  std::string label(const ast::Contour& c) const { return s.name.text + "/" + c.name.text; }

  std::string fresh_name(const std::string& base) {
    for (int k = 2;; ++k) {
      std::string n = std::string(name_group(base)) + "_" + std::to_string(k);
      if (names.insert(n).second) return n;
    }
  }

  ast::Contour contour_from(const ast::Contour& like, std::string name, const Ring& r) {
    ast::Contour c;
    c.name = {std::move(name), like.name.span};
    c.keyword = like.keyword;
    c.span = like.span;
    for (const auto& n : r) c.points.push_back(n.p);
    if (like.count) c.count = ast::Count{c.points.size(), like.count->span};
    return c;
  }

  // Bridges keep their contours but not their point indices, which named
  // points of the contour as written: the compiler chooses them again.
  void forget_bridge_points(const std::string& name) {
    for (auto& c : s.contours)
      for (auto& adj : c.adjacencies) {
        if (adj.position > c.points.size()) adj.position = static_cast<std::uint32_t>(c.points.size());
        for (auto& b : adj.bridges)
          if (c.name.text == name || b.contour.text == name) b.from.reset(), b.to.reset();
      }
  }

  // Replaces contour i by the resolved rings (the largest outer keeps its
  // name and bridges); returns the names of the contours made.
  std::vector<std::string> replace(std::size_t i, const Resolved& res) {
    ast::Contour original = s.contours[i];
    std::vector<ast::Contour> made;
    std::vector<std::string> made_names;
    for (std::size_t k = 0; k < res.outers.size() + res.holes.size(); ++k) {
      const Ring& r = k < res.outers.size() ? res.outers[k] : res.holes[k - res.outers.size()];
      std::string name = k == 0 ? original.name.text : fresh_name(original.name.text);
      made.push_back(contour_from(original, name, r));
      made_names.push_back(name);
    }
    if (!made.empty()) made.front().adjacencies = original.adjacencies;
    s.contours.erase(s.contours.begin() + static_cast<std::ptrdiff_t>(i));
    s.contours.insert(s.contours.begin() + static_cast<std::ptrdiff_t>(i), made.begin(), made.end());
    if (s.count) s.count->value = s.contours.size();
    forget_bridge_points(original.name.text);
    changed = true;
    return made_names;
  }

  static std::string list(const std::vector<std::string>& v) {
    std::string out;
    for (const auto& n : v) out += (out.empty() ? "" : ", ") + n;
    return out;
  }

  static std::string area_change(double before, double after) {
    double pct = before > 0 ? 100 * (after - before) / before : 0;
    return fmt::format("area {:.6g} -> {:.6g} ({:+.2g}%)", before, after, pct);
  }

  void repair_self_crossings() {
    for (std::size_t i = 0; i < s.contours.size(); ++i) {
      const ast::Contour& c = s.contours[i];
      Ring r = ring_of(c, pr);
      if (r.size() < 3 || find_self_intersections(coords(r), 1).empty()) continue;
      SplitStats st;
      Resolved res = resolve(split_simple(r, pr, st), pr, c.span);
      if (res.outers.empty()) continue;  // nothing left: check says what is wrong
      std::string what;
      auto add = [&](std::size_t k, const char* one, const char* many) {
        if (k) what += fmt::format("{}{} {}", what.empty() ? "" : ", ", k, k == 1 ? one : many);
      };
      add(st.crossings, "crossing cut", "crossings cut");
      add(st.touches, "point where it touches itself cut", "points where it touches itself cut");
      add(st.spikes, "zero-width spike removed", "zero-width spikes removed");
      add(res.dropped_loops, "loop under 1% of the largest dropped", "loops under 1% of the largest dropped");
      std::string label_before = label(c);
      Span where = c.name.span;
      std::size_t outers = res.outers.size(), holes = res.holes.size(), added = res.added_points;
      auto made = replace(i, res);
      diags.report(DiagKind::RepairedContour, at(where),
                   "contour {} crosses or touches itself: {}; now {} contour{}{} ({}){}; {}", label_before, what,
                   outers, outers == 1 ? "" : "s", holes ? fmt::format(" and {} hole{}", holes, holes == 1 ? "" : "s") : "",
                   list(made), added ? fmt::format(", {} points added where loops crossed", added) : "",
                   area_change(res.before, res.after));
      i += made.size() - 1;
    }
  }

  bool same_object(const ast::Contour& a, const ast::Contour& b) const {
    return options.infer != InferMethod::Name || name_group(a.name.text) == name_group(b.name.text);
  }

  // Contours of one object that cross become their union.
  void merge_overlaps() {
    const std::size_t n = s.contours.size();
    std::vector<Ring> rings(n);
    std::vector<std::vector<Vec2>> q(n);
    for (std::size_t i = 0; i < n; ++i) rings[i] = ring_of(s.contours[i], pr), q[i] = coords(rings[i]);
    UnionFind uf(n);
    bool any = false;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        if (q[i].size() < 3 || q[j].size() < 3 || !same_object(s.contours[i], s.contours[j])) continue;
        if (find_crossings(q[i], q[j], 1).empty()) continue;
        // A hole touching its outer contour is no overlap to merge away.
        if (ring_inside(q[i], q[j]) || ring_inside(q[j], q[i])) continue;
        if (!find_self_intersections(q[i], 1).empty() || !find_self_intersections(q[j], 1).empty()) continue;
        uf.unite(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
        any = true;
      }
    if (!any) return;
    std::map<std::size_t, std::vector<std::size_t>> groups;
    for (std::size_t i = 0; i < n; ++i) groups[uf.find(static_cast<std::uint32_t>(i))].push_back(i);
    std::vector<std::size_t> remove;
    std::vector<std::pair<std::size_t, Resolved>> merged;
    for (auto& [root, members] : groups) {
      if (members.size() < 2) continue;
      BgMulti acc;
      PointIndex index;
      Resolved res;
      const double scale = scale_for(members, [&](std::size_t i) -> const Ring& { return rings[i]; });
      try {
        for (auto i : members) {
          index.add(rings[i]);
          res.before += std::fabs(signed_area(q[i]));
          BgMulti next;
          bg::union_(acc, to_bg(rings[i], scale), next);
          acc = std::move(next);
        }
      } catch (const std::exception&) {
        continue;  // Boost.Geometry gave up: see the note at BgMulti
      }
      from_bg(acc, scale, index, pr, s.contours[members.front()].span, res.outers, res.holes);
      drop_tiny_holes(res);
      finish(res);
      // Contours that only touch stay as they are (and check says so).
      if (res.outers.empty() || res.outers.size() >= members.size()) continue;
      // The largest member keeps its place and name.
      std::size_t keep = *std::max_element(members.begin(), members.end(), [&](auto a, auto b) {
        return std::fabs(signed_area(q[a])) < std::fabs(signed_area(q[b]));
      });
      std::vector<std::string> labels;
      for (auto i : members) labels.push_back(label(s.contours[i]));
      for (auto i : members)
        if (i != keep) remove.push_back(i);
      std::size_t outers = res.outers.size(), holes = res.holes.size(), added = res.added_points;
      double before = res.before, after = res.after;
      Span where = s.contours[keep].name.span;
      merged.push_back({keep, std::move(res)});
      std::size_t gaps = res.dropped_loops;
      diags.report(DiagKind::MergedContours, at(where),
                   "contours {} overlap and belong to one object: merged into their union, {} contour{}{}{}{}; {}",
                   list(labels), outers, outers == 1 ? "" : "s",
                   holes ? fmt::format(" and {} hole{}", holes, holes == 1 ? "" : "s") : "",
                   gaps ? fmt::format(", {} gap{} under 1% of its area filled", gaps, gaps == 1 ? " between them" : "s between them") : "",
                   added ? fmt::format(", {} points added where the boundaries cross", added) : "",
                   area_change(before, after));
    }
    // Members merged away lose their contour (their bridges now name the
    // keeper); each keeper becomes the union's contours.
    std::unordered_map<std::string, std::string> renamed;
    for (auto& [keep, res] : merged)
      for (auto i : groups[uf.find(static_cast<std::uint32_t>(keep))])
        if (i != keep) renamed[s.contours[i].name.text] = s.contours[keep].name.text;
    std::vector<ast::Contour> original = std::move(s.contours);
    s.contours.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (std::find(remove.begin(), remove.end(), i) != remove.end()) continue;
      s.contours.push_back(std::move(original[i]));
      for (auto& [keep, res] : merged)
        if (keep == i) replace(s.contours.size() - 1, res);
    }
    for (auto& c : s.contours)
      for (auto& adj : c.adjacencies) {
        for (auto& b : adj.bridges)
          if (auto it = renamed.find(b.contour.text); it != renamed.end()) b.contour.text = it->second;
        // A bridge to itself after renaming means nothing now.
        std::erase_if(adj.bridges, [&](const ast::Bridge& b) { return b.contour.text == c.name.text; });
      }
    if (s.count) s.count->value = s.contours.size();
    changed = true;
  }

  void run() {
    for (const auto& c : s.contours) names.insert(c.name.text);
    repair_self_crossings();
    merge_overlaps();
  }
};

// The repaired tree, checked as if written so: its errors are reported (the
// first check already gave the warnings).
void recheck(Unit& unit, const CompileOptions& options, DiagnosticEngine& diags) {
  CompileOptions strict = options;
  strict.repair = RepairMode::None;
  DiagnosticOptions o = diags.options();
  o.error_limit = 0;
  DiagnosticEngine scratch(o);
  run_check(unit, strict, scratch);
  for (const auto& d : scratch.diagnostics()) {
    if (d.severity != Severity::Error || d.promoted) continue;
    auto b = diags.report(d.kind, d.range, std::string(d.message));
    for (const auto& n : d.notes) b.note(n.range, n.message);
  }
  unit.left_to_repair = 0;
}

}  // namespace

void run_repair_contours(Unit& unit, const CompileOptions& options, DiagnosticEngine& diags) {
  if (options.repair != RepairMode::Auto || unit.left_to_repair == 0) return;
  for (auto& s : unit.ast.sections) SectionRepair{unit.source, s, options, diags}.run();
  recheck(unit, options, diags);
}

}  // namespace sdl
