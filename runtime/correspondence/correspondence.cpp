#include "runtime/correspondence/correspondence.hpp"

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/kruskal_min_spanning_tree.hpp>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <numeric>

#include "runtime/geometry/polygon.hpp"

namespace sdl {
namespace {

double sq(double x) { return x * x; }

// Canonical order of a section's contours: by centroid, then area, so no
// decision depends on the order contours are written in.
bool canonical_less(const EllipseFit& a, const EllipseFit& b) {
  if (a.centre.x != b.centre.x) return a.centre.x < b.centre.x;
  if (a.centre.y != b.centre.y) return a.centre.y < b.centre.y;
  return a.area < b.area;
}

std::vector<std::uint32_t> by_rank(const std::vector<ContourShape>& shapes) {
  std::vector<std::uint32_t> order(shapes.size());
  for (std::uint32_t i = 0; i < shapes.size(); ++i) order[shapes[i].rank] = i;
  return order;
}

double centre_distance(const EllipseFit& a, const EllipseFit& b) { return norm(a.centre - b.centre); }

bool absurd(const EllipseFit& a, const EllipseFit& b) {
  return centre_distance(a, b) > kMaxLinkSpan * std::max(a.size(), b.size());
}

void finish(CorrResult& r) {
  std::sort(r.links.begin(), r.links.end());
  r.links.erase(std::unique(r.links.begin(), r.links.end(),
                            [](const CorrLink& a, const CorrLink& b) { return !(a < b) && !(b < a); }),
                r.links.end());
  std::sort(r.rejected.begin(), r.rejected.end());
}

std::vector<Vec2> grown(const std::vector<Vec2>& ring, Vec2 centre, double factor) {
  std::vector<Vec2> out;
  out.reserve(ring.size());
  for (auto p : ring) out.push_back(centre + factor * (p - centre));
  return out;
}

// Tree methods join contours one to many, as the paper's branch points do;
// a many-to-many junction between two sections (a zig-zag of links) is split
// by dropping its costliest links until each side of every junction has one
// contour. Returns how many links were dropped.
std::size_t split_many_to_many(std::vector<CorrLink>& links, const std::vector<std::vector<ContourShape>>& shapes) {
  std::size_t dropped = 0;
  for (bool again = true; again;) {
    again = false;
    for (std::uint32_t k = 0; k + 1 < shapes.size() && !again; ++k) {
      const auto nlo = static_cast<std::uint32_t>(shapes[k].size());
      std::vector<std::uint32_t> parent(nlo + shapes[k + 1].size());
      std::iota(parent.begin(), parent.end(), 0u);
      auto find = [&](std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
      };
      for (const auto& l : links)
        if (l.section == k) parent[find(l.lower)] = find(nlo + l.upper);
      std::vector<std::uint32_t> lows(parent.size(), 0), highs(parent.size(), 0);
      for (std::uint32_t i = 0; i < parent.size(); ++i) (i < nlo ? lows : highs)[find(i)]++;
      const CorrLink* worst = nullptr;
      auto key = [&](const CorrLink& l) {
        return std::tuple(l.cost, shapes[k][l.lower].rank, shapes[k + 1][l.upper].rank);
      };
      for (const auto& l : links) {
        if (l.section != k) continue;
        const auto root = find(l.lower);
        if (lows[root] < 2 || highs[root] < 2) continue;
        if (!worst || key(*worst) < key(l)) worst = &l;
      }
      if (!worst) continue;
      links.erase(links.begin() + (worst - links.data()));
      ++dropped;
      again = true;
    }
  }
  return dropped;
}

// A branch joins one contour to several that grow out of it: a link of a
// one-to-many junction whose contours do not overlap at all is no branch
// but the nearest of separate blobs, and a composite over it would tile
// blobs that never touch into one band. Such links are dropped (the
// cheapest link of a junction stays even so). Returns how many.
std::size_t drop_untouching_branches(std::vector<CorrLink>& links) {
  std::size_t dropped = 0;
  auto junction = [&](const CorrLink& l, bool lower) {
    std::size_t n = 0;
    const CorrLink* cheapest = nullptr;
    for (const auto& o : links)
      if (o.section == l.section && (lower ? o.lower == l.lower : o.upper == l.upper)) {
        ++n;
        if (!cheapest || o.cost < cheapest->cost) cheapest = &o;
      }
    return std::pair(n, cheapest);
  };
  for (bool again = true; again;) {
    again = false;
    for (std::size_t i = 0; i < links.size() && !again; ++i) {
      const CorrLink& l = links[i];
      if (l.overlap > 0) continue;
      for (bool lower : {true, false}) {
        auto [n, cheapest] = junction(l, lower);
        if (n < 2 || cheapest == &l) continue;
        links.erase(links.begin() + static_cast<std::ptrdiff_t>(i));
        ++dropped;
        again = true;
        break;
      }
    }
  }
  return dropped;
}

}  // namespace

std::vector<std::vector<ContourShape>> describe(const CorrStack& stack) {
  std::vector<std::vector<ContourShape>> out(stack.rings.size());
  for (std::size_t k = 0; k < stack.rings.size(); ++k) {
    const auto& sec = stack.rings[k];
    auto& shapes = out[k];
    shapes.resize(sec.size());
    for (std::size_t i = 0; i < sec.size(); ++i) {
      shapes[i].fit = fit_ellipse(sec[i]);
      shapes[i].box = bounding_box(sec[i]);
    }
    for (std::size_t i = 0; i < sec.size(); ++i)
      for (std::size_t j = 0; j < sec.size(); ++j) {
        if (i == j || !shapes[i].box.overlaps(shapes[j].box) || shapes[j].fit.area <= shapes[i].fit.area) continue;
        if (ring_inside(sec[i], sec[j])) ++shapes[i].depth;
      }
    std::vector<std::uint32_t> order(sec.size());
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(),
                     [&](auto a, auto b) { return canonical_less(shapes[a].fit, shapes[b].fit); });
    for (std::uint32_t r = 0; r < order.size(); ++r) shapes[order[r]].rank = r;
  }
  return out;
}

double overlap_ratio(const std::vector<Vec2>& a, const ContourShape& sa, const std::vector<Vec2>& b,
                     const ContourShape& sb) {
  if (sa.depth != sb.depth || !sa.box.overlaps(sb.box)) return 0;
  const double smaller = std::min(sa.fit.area, sb.fit.area);
  return smaller > 0 ? intersection_area(a, b) / smaller : 0;
}

// ---------------------------------------------------------------- mst

CorrResult infer_mst(const CorrStack& stack) {
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                                      boost::property<boost::edge_weight_t, double>>;
  using Edge = boost::graph_traits<Graph>::edge_descriptor;
  const auto shapes = describe(stack);
  const std::size_t nsec = shapes.size();
  // Vertices numbered in canonical order; edges added in canonical order, so
  // Kruskal breaks ties the same way whatever order the file lists contours.
  std::vector<std::size_t> base(nsec + 1, 0);
  for (std::size_t k = 0; k < nsec; ++k) base[k + 1] = base[k] + shapes[k].size();
  // Two graphs: every edge, and only the plausible ones. The spanning forest
  // of the second gives the links; the edges of the first's tree that the
  // second lacks are the absurd links the guard refused (for the warning).
  Graph all(base[nsec]), plausible(base[nsec]);
  for (std::size_t k = 0; k + 1 < nsec; ++k) {
    const auto lo = by_rank(shapes[k]), hi = by_rank(shapes[k + 1]);
    for (auto i : lo)
      for (auto j : hi) {
        const auto &a = shapes[k][i], &b = shapes[k + 1][j];
        if (a.depth != b.depth) continue;
        const double w = sq(a.fit.centre.x - b.fit.centre.x) + sq(a.fit.centre.y - b.fit.centre.y) +
                         sq(a.fit.major - b.fit.major) + sq(a.fit.minor - b.fit.minor);
        boost::add_edge(base[k] + a.rank, base[k + 1] + b.rank, w, all);
        if (!absurd(a.fit, b.fit)) boost::add_edge(base[k] + a.rank, base[k + 1] + b.rank, w, plausible);
      }
  }
  // Back from canonical vertex numbers to (section, contour).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> where(base[nsec]);
  for (std::uint32_t k = 0; k < nsec; ++k)
    for (std::uint32_t i = 0; i < shapes[k].size(); ++i) where[base[k] + shapes[k][i].rank] = {k, i};
  CorrResult r;
  auto collect = [&](const Graph& g, bool only_absurd, std::vector<CorrLink>& out) {
    std::vector<Edge> tree;
    boost::kruskal_minimum_spanning_tree(g, std::back_inserter(tree));
    auto weight = boost::get(boost::edge_weight, g);
    for (const auto& e : tree) {
      auto u = where[boost::source(e, g)], v = where[boost::target(e, g)];
      if (u.first > v.first) std::swap(u, v);
      const auto &a = shapes[u.first][u.second], &b = shapes[v.first][v.second];
      if (only_absurd && !absurd(a.fit, b.fit)) continue;
      CorrLink l;
      l.section = u.first;
      l.lower = u.second;
      l.upper = v.second;
      l.cost = weight[e];
      l.overlap = overlap_ratio(stack.rings[u.first][u.second], a, stack.rings[v.first][v.second], b);
      const double span = centre_distance(a.fit, b.fit) / std::max(a.fit.size(), b.fit.size());
      l.why = fmt::format("mst cost {:.4g}, centres {:.2f} diameters apart", l.cost, span);
      out.push_back(std::move(l));
    }
  };
  collect(plausible, false, r.links);
  collect(all, true, r.rejected);
  if (auto n = split_many_to_many(r.links, shapes))
    r.notes.push_back(fmt::format("{} link{} dropped to split many-to-many junctions", n, n == 1 ? "" : "s"));
  if (auto n = drop_untouching_branches(r.links))
    r.notes.push_back(fmt::format("{} link{} dropped that would branch into a contour not overlapping its partner",
                                  n, n == 1 ? "" : "s"));
  finish(r);
  return r;
}

// ---------------------------------------------------------------- overlap

CorrResult infer_overlap(const CorrStack& stack) {
  const auto shapes = describe(stack);
  CorrResult r;
  for (std::uint32_t k = 0; k + 1 < shapes.size(); ++k) {
    const auto &ra = stack.rings[k], &rb = stack.rings[k + 1];
    std::vector<char> up(ra.size(), 0), down(rb.size(), 0);
    for (std::uint32_t i = 0; i < ra.size(); ++i)
      for (std::uint32_t j = 0; j < rb.size(); ++j) {
        const double ov = overlap_ratio(ra[i], shapes[k][i], rb[j], shapes[k + 1][j]);
        if (ov < kMinOverlap) continue;
        up[i] = down[j] = 1;
        r.links.push_back({k, i, j, 1 - ov, ov, fmt::format("overlap {:.2f}", ov)});
      }
    // Shift tolerance: a contour with nothing on a side is retried, grown,
    // against contours that have nothing on the facing side either.
    for (std::uint32_t i = 0; i < ra.size(); ++i) {
      if (up[i]) continue;
      const auto& a = shapes[k][i];
      const auto ga = grown(ra[i], a.fit.centre, 1 + kOverlapSlack);
      ContourShape sa = a;
      sa.box = bounding_box(ga);  // areas stay the originals: overlap relative to the true size
      double best = 0;
      std::uint32_t best_j = 0;
      for (std::uint32_t j = 0; j < rb.size(); ++j) {
        if (down[j]) continue;
        const auto& b = shapes[k + 1][j];
        const auto gb = grown(rb[j], b.fit.centre, 1 + kOverlapSlack);
        ContourShape sb = b;
        sb.box = bounding_box(gb);
        const double ov = overlap_ratio(ga, sa, gb, sb);
        if (ov > best || (ov == best && ov > 0 && b.rank < shapes[k + 1][best_j].rank)) best = ov, best_j = j;
      }
      if (best < kMinOverlap) continue;
      up[i] = down[best_j] = 1;
      r.links.push_back({k, i, best_j, 1 - best, best,
                         fmt::format("overlap {:.2f} after growing both by {:.0f}%", best, 100 * kOverlapSlack)});
    }
  }
  finish(r);
  return r;
}

AutoChoice choose_method(const CorrStack& stack) {
  AutoChoice c;
  const auto m = infer_mst(stack);
  std::size_t overlapping = 0;
  for (const auto& l : m.links) overlapping += l.overlap >= kMinOverlap;
  c.mst_links = m.links.size();
  c.share = m.links.empty() ? 0.0 : static_cast<double>(overlapping) / static_cast<double>(m.links.size());
  c.overlap = c.share >= kAutoOverlapShare;
  return c;
}

// ---------------------------------------------------------------- cylinders
//
// Simplifications of Soroka's processor, to keep it bounded: a complex
// contour is split at most twice, each time across its major axis at its
// narrowest chord, and every piece is used (elliptical or not); a cylinder's
// parameters are tested for linearity over all its elements; cylinders are
// assembled into objects only across one section gap.

namespace {

// A cylinder may grow into an element whose centre lies within this many
// diameters of the cylinder's linear prediction (1-element cylinders: of
// their only element, with the looser kCylFirstReach).
constexpr double kCylReach = 0.5;
constexpr double kCylFirstReach = 1.0;
constexpr double kCylCorrelation = 0.8;
// A parameter this close to its line (RMS, in mean diameters) counts as
// linear even when its correlation is undefined (a constant).
constexpr double kCylFlat = 0.1;
constexpr double kCylAngle = 20 * std::numbers::pi / 180;
constexpr double kCylElongated = 1.25;  // A / B beyond which θ is meaningful
// A chord narrower than this fraction of the minor diameter is a waist.
constexpr double kWaist = 0.8;

struct Element {
  std::uint32_t section = 0, contour = 0;
  std::vector<Vec2> ring;
  ContourShape shape;
  bool sub = false;  // a piece of a complex contour
  int cylinder = -1;
};

// Total length of the line {q : dot(q - c, d) = t} inside the ring.
double chord(const std::vector<Vec2>& ring, Vec2 c, Vec2 d, double t) {
  const Vec2 n{-d.y, d.x};
  std::vector<double> hits;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const double ta = dot(ring[i] - c, d) - t, tb = dot(ring[(i + 1) % ring.size()] - c, d) - t;
    if ((ta < 0) == (tb < 0)) continue;
    const Vec2 p = ring[i] + (ta / (ta - tb)) * (ring[(i + 1) % ring.size()] - ring[i]);
    hits.push_back(dot(p - c, n));
  }
  std::sort(hits.begin(), hits.end());
  double len = 0;
  for (std::size_t i = 0; i + 1 < hits.size(); i += 2) len += hits[i + 1] - hits[i];
  return len;
}

void split_complex(const std::vector<Vec2>& ring, const EllipseFit& fit, int depth,
                   std::vector<std::vector<Vec2>>& out) {
  if (depth == 0 || fit.elliptical() || fit.major <= 0) {
    out.push_back(ring);
    return;
  }
  const Vec2 d{std::cos(fit.angle), std::sin(fit.angle)};
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (auto p : ring) lo = std::min(lo, dot(p - fit.centre, d)), hi = std::max(hi, dot(p - fit.centre, d));
  double best_t = 0, best_w = std::numeric_limits<double>::infinity();
  for (int s = 0; s <= 8; ++s) {
    const double t = lo + (hi - lo) * (0.3 + 0.05 * s);
    const double w = chord(ring, fit.centre, d, t);
    if (w < best_w) best_w = w, best_t = t;
  }
  if (!(best_w < kWaist * fit.minor)) {
    out.push_back(ring);
    return;
  }
  const Vec2 p = fit.centre + best_t * d, n{-d.y, d.x};
  auto below = clip_left(ring, p, n), above = clip_left(ring, p, -1.0 * n);
  if (below.empty() || above.empty()) {
    out.push_back(ring);
    return;
  }
  for (auto* piece : {&below.front(), &above.front()}) split_complex(*piece, fit_ellipse(*piece), depth - 1, out);
}

struct Line {
  double slope = 0, at0 = 0, r = 0, rms = 0;
};
Line fit_line(const std::vector<double>& h, const std::vector<double>& v) {
  const double n = static_cast<double>(h.size());
  const double mh = std::accumulate(h.begin(), h.end(), 0.0) / n, mv = std::accumulate(v.begin(), v.end(), 0.0) / n;
  double shh = 0, svv = 0, shv = 0;
  for (std::size_t i = 0; i < h.size(); ++i) shh += sq(h[i] - mh), svv += sq(v[i] - mv), shv += (h[i] - mh) * (v[i] - mv);
  Line l;
  l.slope = shh > 0 ? shv / shh : 0;
  l.at0 = mv - l.slope * mh;
  l.r = shh > 0 && svv > 0 ? shv / std::sqrt(shh * svv) : 0;
  double res = 0;
  for (std::size_t i = 0; i < h.size(); ++i) res += sq(v[i] - (l.at0 + l.slope * h[i]));
  l.rms = std::sqrt(res / n);
  return l;
}

double angle_gap(double a, double b) {
  double d = std::fmod(std::abs(a - b), std::numbers::pi);
  return std::min(d, std::numbers::pi - d);
}

struct Cylinder {
  std::vector<int> elements;  // one per section, consecutive
  int object = -1;
};

}  // namespace

CorrResult infer_cylinders(const CorrStack& stack) {
  const auto shapes = describe(stack);
  const auto& H = stack.heights;
  std::vector<std::vector<int>> at(shapes.size());  // element ids per section
  std::vector<Element> el;
  std::size_t complex_count = 0, pieces = 0;
  for (std::uint32_t k = 0; k < shapes.size(); ++k)
    for (auto i : by_rank(shapes[k])) {
      std::vector<std::vector<Vec2>> parts;
      split_complex(stack.rings[k][i], shapes[k][i].fit, 2, parts);
      if (!shapes[k][i].fit.elliptical()) ++complex_count, pieces += parts.size() > 1 ? parts.size() : 0;
      for (auto& p : parts) {
        Element e;
        e.section = k;
        e.contour = i;
        e.sub = parts.size() > 1;
        e.shape = shapes[k][i];
        if (e.sub) {
          e.shape.fit = fit_ellipse(p);
          e.shape.box = bounding_box(p);
        }
        e.ring = std::move(p);
        at[k].push_back(static_cast<int>(el.size()));
        el.push_back(std::move(e));
      }
    }

  // Growth, section by section: every open cylinder bids for the elements of
  // the next section; the closest bids win.
  std::vector<Cylinder> cyl;
  std::vector<int> open;
  auto start = [&](int e) {
    el[e].cylinder = static_cast<int>(cyl.size());
    cyl.push_back({{e}, -1});
  };
  for (int e : at.empty() ? std::vector<int>{} : at[0]) start(e);
  for (int e : at.empty() ? std::vector<int>{} : at[0]) open.push_back(el[e].cylinder);
  for (std::uint32_t k = 1; k < at.size(); ++k) {
    struct Bid {
      double score;
      int c, e;
    };
    std::vector<Bid> bids;
    for (int c : open) {
      const auto& ce = cyl[c].elements;
      std::vector<double> h, x, y, A, B;
      for (int e : ce) {
        const auto& f = el[e].shape.fit;
        h.push_back(H[el[e].section]), x.push_back(f.centre.x), y.push_back(f.centre.y);
        A.push_back(f.major), B.push_back(f.minor);
      }
      for (int e : at[k]) {
        const auto& f = el[e].shape.fit;
        const auto& last = el[ce.back()].shape;
        if (last.depth != el[e].shape.depth) continue;
        Vec2 pred = last.fit.centre;
        if (ce.size() >= 2) {
          auto lx = fit_line(h, x), ly = fit_line(h, y);
          pred = {lx.at0 + lx.slope * H[k], ly.at0 + ly.slope * H[k]};
        }
        const double size = std::max(last.fit.size(), f.size());
        const double score = norm(pred - f.centre) / size;
        if (score > (ce.size() >= 2 ? kCylReach : kCylFirstReach)) continue;
        // Linear in z: every parameter correlates with height, or is flat.
        if (ce.size() >= 2) {
          bool linear = true;
          double mean_size = 0;
          for (int q : ce) mean_size += el[q].shape.fit.size() / static_cast<double>(ce.size());
          auto with = [&](std::vector<double> v, double add) {
            v.push_back(add);
            auto hh = h;
            hh.push_back(H[k]);
            auto l = fit_line(hh, v);
            return std::abs(l.r) >= kCylCorrelation || l.rms <= kCylFlat * mean_size;
          };
          linear = with(x, f.centre.x) && with(y, f.centre.y) && with(A, f.major) && with(B, f.minor);
          if (!linear) continue;
        }
        if (f.major >= kCylElongated * f.minor && last.fit.major >= kCylElongated * last.fit.minor &&
            angle_gap(f.angle, last.fit.angle) > kCylAngle)
          continue;
        bids.push_back({score, c, e});
      }
    }
    std::stable_sort(bids.begin(), bids.end(), [](const Bid& a, const Bid& b) { return a.score < b.score; });
    std::vector<char> grew(cyl.size(), 0);
    for (const auto& b : bids) {
      if (grew[b.c] || el[b.e].cylinder >= 0) continue;
      grew[b.c] = 1;
      el[b.e].cylinder = b.c;
      cyl[b.c].elements.push_back(b.e);
    }
    std::vector<int> next;
    for (int c : open)
      if (grew[c]) next.push_back(c);
    for (int e : at[k])
      if (el[e].cylinder < 0) {
        start(e);
        next.push_back(el[e].cylinder);
      }
    open = std::move(next);
  }

  // Assembly: a cylinder that starts at k+1 joins what it best meets at k (an
  // ending cylinder or one passing through); an ending cylinder still alone
  // joins what it best meets at k+1.
  CorrResult r;
  std::vector<std::uint32_t> object(cyl.size());
  std::iota(object.begin(), object.end(), 0u);
  auto find = [&](std::uint32_t c) {
    while (object[c] != c) c = object[c] = object[object[c]];
    return c;
  };
  auto add_link = [&](int lo, int hi, std::string why) {
    const auto &a = el[lo], &b = el[hi];
    CorrLink l;
    l.section = a.section;
    l.lower = a.contour;
    l.upper = b.contour;
    l.overlap = overlap_ratio(stack.rings[a.section][a.contour], shapes[a.section][a.contour],
                              stack.rings[b.section][b.contour], shapes[b.section][b.contour]);
    l.cost = centre_distance(a.shape.fit, b.shape.fit) / std::max(a.shape.fit.size(), b.shape.fit.size());
    l.why = std::move(why);
    r.links.push_back(std::move(l));
  };
  for (std::size_t c = 0; c < cyl.size(); ++c)
    for (std::size_t i = 0; i + 1 < cyl[c].elements.size(); ++i)
      add_link(cyl[c].elements[i], cyl[c].elements[i + 1], fmt::format("cylinder {}", c));

  auto join_score = [&](int a, int b) {
    const auto &ea = el[a], &eb = el[b];
    if (ea.shape.depth != eb.shape.depth) return std::numeric_limits<double>::infinity();
    const double ov = overlap_ratio(ea.ring, ea.shape, eb.ring, eb.shape);
    if (ov >= kMinOverlap) return 1 - ov;
    if (absurd(ea.shape.fit, eb.shape.fit)) return std::numeric_limits<double>::infinity();
    return 1 + centre_distance(ea.shape.fit, eb.shape.fit) / std::max(ea.shape.fit.size(), eb.shape.fit.size());
  };
  auto is_first = [&](int e) { return cyl[el[e].cylinder].elements.front() == e; };
  auto is_last = [&](int e) { return cyl[el[e].cylinder].elements.back() == e; };
  std::size_t three = 0, two = 0, straight = 0;
  for (std::uint32_t k = 0; k + 1 < at.size(); ++k) {
    std::vector<std::pair<int, int>> joins;  // (element at k, element at k+1)
    std::vector<char> joined_lo(el.size(), 0);
    for (int f : at[k + 1]) {
      if (!is_first(f)) continue;
      int best = -1;
      double bs = std::numeric_limits<double>::infinity();
      for (int g : at[k]) {
        const double s = join_score(g, f);
        if (s < bs) bs = s, best = g;
      }
      if (best >= 0) joins.push_back({best, f}), joined_lo[best] = 1;
    }
    for (int e : at[k]) {
      if (!is_last(e) || joined_lo[e]) continue;
      int best = -1;
      double bs = std::numeric_limits<double>::infinity();
      for (int g : at[k + 1]) {
        const double s = join_score(e, g);
        if (s < bs) bs = s, best = g;
      }
      if (best >= 0) joins.push_back({e, best});
    }
    // Classify each junction by the cylinders meeting there.
    for (const auto& [lo, hi] : joins) {
      const bool lo_ends = is_last(lo), hi_starts = is_first(hi);
      std::size_t ends = 0, starts = 0;
      for (const auto& [a, b] : joins) ends += b == hi && is_last(a), starts += a == lo && is_first(b);
      std::string kind;
      if (lo_ends && hi_starts && ends <= 1 && starts <= 1) kind = "straight connection", ++straight;
      else if (lo_ends && hi_starts) kind = "3-cylinder branch", ++three;
      else kind = "2-cylinder branch", ++two;
      object[find(static_cast<std::uint32_t>(el[lo].cylinder))] = find(static_cast<std::uint32_t>(el[hi].cylinder));
      add_link(lo, hi, fmt::format("{} of cylinders {} and {}", kind, el[lo].cylinder, el[hi].cylinder));
    }
  }
  std::size_t objects = 0;
  for (std::uint32_t c = 0; c < cyl.size(); ++c) objects += find(c) == c;
  r.notes.push_back(fmt::format("{} cylinders in {} objects from {} elements ({} complex contours, {} split)",
                                cyl.size(), objects, el.size(), complex_count, pieces));
  r.notes.push_back(fmt::format("branch points: {} 3-cylinder, {} 2-cylinder, {} straight connections", three, two,
                                straight));
  // Links of one contour pair found through several elements are one link.
  std::sort(r.links.begin(), r.links.end(), [](const CorrLink& a, const CorrLink& b) {
    if (a < b || b < a) return a < b;
    return a.why < b.why;
  });
  finish(r);
  if (auto n = split_many_to_many(r.links, shapes))
    r.notes.push_back(fmt::format("{} link{} dropped to split many-to-many junctions", n, n == 1 ? "" : "s"));
  return r;
}

}  // namespace sdl
