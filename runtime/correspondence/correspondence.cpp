#include "runtime/correspondence/correspondence.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <numeric>
#include <tuple>

#include "runtime/geometry/box_pairs.hpp"
#include "runtime/geometry/polygon.hpp"
#include "runtime/parallel.hpp"
#include "runtime/union_find.hpp"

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

// Runs decide(first, last, drop) over each section pair's run of links
// [first, last) (stably sorted by section first), then removes the links it
// marked in `drop`; returns how many.
template <typename Decide>
std::size_t drop_per_section(std::vector<CorrLink>& links, Decide&& decide) {
  std::stable_sort(links.begin(), links.end(), [](const CorrLink& a, const CorrLink& b) { return a.section < b.section; });
  std::vector<char> drop(links.size(), 0);
  for (std::size_t first = 0, last; first < links.size(); first = last) {
    for (last = first; last < links.size() && links[last].section == links[first].section;) ++last;
    decide(first, last, drop);
  }
  std::size_t out = 0;
  // Not onto itself: a string moved onto itself comes out empty (the kept
  // links before the first dropped one lost their reasons that way).
  for (std::size_t i = 0; i < links.size(); ++i)
    if (!drop[i]) {
      if (out != i) links[out] = std::move(links[i]);
      ++out;
    }
  const std::size_t dropped = links.size() - out;
  links.resize(out);
  return dropped;
}

// Each side's contour count per component of a section pair's links.
struct LinkComponents {
  UnionFind uf;
  std::vector<std::uint32_t> lows, highs;
  LinkComponents(const std::vector<CorrLink>& links, std::size_t first, std::size_t last, const std::vector<char>& drop,
            std::uint32_t nlo, std::size_t nhi)
      : uf(nlo + nhi), lows(nlo + nhi, 0), highs(nlo + nhi, 0) {
    for (auto i = first; i < last; ++i)
      if (!drop[i]) uf.unite(links[i].lower, nlo + links[i].upper);
    for (std::uint32_t v = 0; v < nlo + nhi; ++v) (v < nlo ? lows : highs)[uf.find(v)]++;
  }
};

// Tree methods join contours one to many, as the paper's branch points do;
// a many-to-many junction between two sections (a zig-zag of links) is split
// by dropping its costliest links until each side of every junction has one
// contour. Section pairs are independent, so each is settled on its own.
// Returns how many links were dropped.
std::size_t split_many_to_many(std::vector<CorrLink>& links, const std::vector<std::vector<ContourShape>>& shapes) {
  return drop_per_section(links, [&](std::size_t first, std::size_t last, std::vector<char>& drop) {
    const auto k = links[first].section;
    const auto nlo = static_cast<std::uint32_t>(shapes[k].size());
    auto key = [&](const CorrLink& l) {
      return std::tuple(l.cost, shapes[k][l.lower].rank, shapes[k + 1][l.upper].rank);
    };
    for (bool again = true; again;) {
      again = false;
      LinkComponents j(links, first, last, drop, nlo, shapes[k + 1].size());
      std::size_t worst = last;
      for (auto i = first; i < last; ++i) {
        if (drop[i]) continue;
        const auto root = j.uf.find(links[i].lower);
        if (j.lows[root] < 2 || j.highs[root] < 2) continue;
        if (worst == last || key(links[worst]) < key(links[i])) worst = i;
      }
      if (worst != last) drop[worst] = 1, again = true;
    }
  });
}

// Shift tolerance: a contour of section k with nothing above it is retried,
// grown by kOverlapSlack about its centroid, against the contours of k + 1
// with nothing below them, grown the same way; in section order, the best
// overlap (ties to the lower rank) wins.
void link_grown(const CorrStack& stack, const std::vector<std::vector<ContourShape>>& shapes, std::uint32_t k,
                std::vector<char>& up, std::vector<char>& down, std::vector<CorrLink>& links, bool explain) {
  const auto &ra = stack.rings[k], &rb = stack.rings[k + 1];
  // The grown rings; their areas stay the originals (overlap relative to the true size).
  auto grow = [](const std::vector<Vec2>& ring, const ContourShape& s, std::vector<Vec2>& g, ContourShape& gs) {
    g = grown(ring, s.fit.centre, 1 + kOverlapSlack);
    gs = s;
    gs.box = bounding_box(g);
  };
  std::vector<std::uint32_t> lo, hi;
  for (std::uint32_t i = 0; i < ra.size(); ++i)
    if (!up[i]) lo.push_back(i);
  for (std::uint32_t j = 0; j < rb.size(); ++j)
    if (!down[j]) hi.push_back(j);
  if (lo.empty() || hi.empty()) return;
  std::vector<std::vector<Vec2>> glo(lo.size()), ghi(hi.size());
  std::vector<ContourShape> slo(lo.size()), shi(hi.size());
  std::vector<Box2> blo, bhi;
  for (std::size_t x = 0; x < lo.size(); ++x) grow(ra[lo[x]], shapes[k][lo[x]], glo[x], slo[x]), blo.push_back(slo[x].box);
  for (std::size_t y = 0; y < hi.size(); ++y) grow(rb[hi[y]], shapes[k + 1][hi[y]], ghi[y], shi[y]), bhi.push_back(shi[y].box);
  const auto pairs = overlapping_boxes(blo, bhi);
  for (std::size_t p = 0; p < pairs.size();) {
    const auto x = pairs[p].first;
    double best = 0;
    std::uint32_t best_j = 0;
    for (; p < pairs.size() && pairs[p].first == x; ++p) {
      const auto y = pairs[p].second, j = hi[y];
      if (down[j]) continue;
      const double ov = overlap_ratio(glo[x], slo[x], ghi[y], shi[y]);
      if (ov > best || (ov == best && ov > 0 && shapes[k + 1][j].rank < shapes[k + 1][best_j].rank)) best = ov, best_j = j;
    }
    if (best < kMinOverlap) continue;
    up[lo[x]] = down[best_j] = 1;
    links.push_back({k, lo[x], best_j, 1 - best, best,
                     explain ? fmt::format("overlap {:.2f} after growing both by {:.0f}%", best, 100 * kOverlapSlack)
                             : std::string()});
  }
}

// A branch is made of contours that overlap: where a junction (two or more
// contours on a side of one section pair) holds links whose contours
// overlap, its links between contours that do not are dropped. Otherwise the
// tree would join a blob to its neighbour just because they are the nearest
// pair, and which neighbour would depend on how ties fall.
std::size_t drop_loose_branches(std::vector<CorrLink>& links, const std::vector<std::vector<ContourShape>>& shapes) {
  return drop_per_section(links, [&](std::size_t first, std::size_t last, std::vector<char>& drop) {
    const auto k = links[first].section;
    LinkComponents j(links, first, last, drop, static_cast<std::uint32_t>(shapes[k].size()), shapes[k + 1].size());
    std::vector<char> touching(j.lows.size(), 0);
    for (auto i = first; i < last; ++i)
      if (links[i].overlap >= kMinOverlap) touching[j.uf.find(links[i].lower)] = 1;
    for (auto i = first; i < last; ++i) {
      const auto root = j.uf.find(links[i].lower);
      if ((j.lows[root] > 1 || j.highs[root] > 1) && touching[root] && links[i].overlap < kMinOverlap) drop[i] = 1;
    }
  });
}

// A branch joins one contour to several that grow out of it: a link of a
// one-to-many junction whose contours do not overlap at all is no branch
// but the nearest of separate blobs, and a composite over it would tile
// blobs that never touch into one band. Such links are dropped (the
// cheapest link of a junction stays even so). Returns how many.
//
// One pass per section pair in link order: a dropped link is never the
// cheapest of its junction, so the cheapest stay fixed and only the counts
// fall, and a link kept once stays kept.
std::size_t drop_untouching_branches(std::vector<CorrLink>& links,
                                     const std::vector<std::vector<ContourShape>>& shapes) {
  return drop_per_section(links, [&](std::size_t first, std::size_t last, std::vector<char>& drop) {
    const auto k = links[first].section;
    constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
    std::vector<std::uint32_t> n_lo(shapes[k].size(), 0), n_hi(shapes[k + 1].size(), 0);
    std::vector<std::size_t> cheap_lo(n_lo.size(), none), cheap_hi(n_hi.size(), none);
    auto note = [&](std::uint32_t c, std::size_t i, std::vector<std::uint32_t>& n, std::vector<std::size_t>& cheap) {
      ++n[c];
      if (cheap[c] == none || links[i].cost < links[cheap[c]].cost) cheap[c] = i;
    };
    for (auto i = first; i < last; ++i) note(links[i].lower, i, n_lo, cheap_lo), note(links[i].upper, i, n_hi, cheap_hi);
    for (auto i = first; i < last; ++i) {
      const auto& l = links[i];
      if (l.overlap > 0) continue;
      const bool branch_lo = n_lo[l.lower] >= 2 && cheap_lo[l.lower] != i;
      const bool branch_hi = n_hi[l.upper] >= 2 && cheap_hi[l.upper] != i;
      if (!branch_lo && !branch_hi) continue;
      drop[i] = 1;
      --n_lo[l.lower], --n_hi[l.upper];
    }
  });
}

}  // namespace

std::vector<std::vector<ContourShape>> describe(const CorrStack& stack, bool with_ellipticity, unsigned threads) {
  std::vector<std::vector<ContourShape>> out(stack.rings.size());
  parallel_for(out.size(), threads_for(stack.rings.size(), 64, threads), [&](std::size_t k) {
    const auto& sec = stack.rings[k];
    auto& shapes = out[k];
    shapes.resize(sec.size());
    std::vector<Box2> boxes(sec.size());
    for (std::size_t i = 0; i < sec.size(); ++i) {
      shapes[i].fit = fit_ellipse(sec[i], with_ellipticity);
      boxes[i] = shapes[i].box = bounding_box(sec[i]);
    }
    for (auto [i, j] : overlapping_boxes(boxes, boxes)) {
      if (i == j || shapes[j].fit.area <= shapes[i].fit.area) continue;
      if (!ring_inside(sec[i], sec[j])) continue;
      ++shapes[i].depth;
      auto& parent = shapes[i].parent;
      if (parent < 0 || shapes[j].fit.area < shapes[static_cast<std::size_t>(parent)].fit.area)
        parent = static_cast<int>(j);
    }
    std::vector<std::uint32_t> order(sec.size());
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(),
                     [&](auto a, auto b) { return canonical_less(shapes[a].fit, shapes[b].fit); });
    for (std::uint32_t r = 0; r < order.size(); ++r) shapes[order[r]].rank = r;
  });
  return out;
}

double overlap_ratio(const std::vector<Vec2>& a, const ContourShape& sa, const std::vector<Vec2>& b,
                     const ContourShape& sb) {
  if (sa.depth != sb.depth || !sa.box.overlaps(sb.box)) return 0;
  const double smaller = std::min(sa.fit.area, sb.fit.area);
  return smaller > 0 ? intersection_area(a, b) / smaller : 0;
}

std::vector<Box2> boxes_of(const std::vector<ContourShape>& shapes) {
  std::vector<Box2> out;
  out.reserve(shapes.size());
  for (const auto& s : shapes) out.push_back(s.box);
  return out;
}

double CorrGeometry::overlap(std::uint32_t k, std::uint32_t lower, std::uint32_t upper) const {
  const auto& v = overlaps[k];
  auto it = std::lower_bound(v.begin(), v.end(), std::pair(lower, upper),
                             [](const Overlap& o, std::pair<std::uint32_t, std::uint32_t> key) {
                               return std::pair(o.lower, o.upper) < key;
                             });
  return it != v.end() && it->lower == lower && it->upper == upper ? it->ratio : 0.0;
}

CorrGeometry analyse(const CorrStack& stack, unsigned threads) {
  CorrGeometry g;
  g.threads = threads;
  g.shapes = describe(stack, false, threads);
  const std::size_t nsec = g.shapes.size();
  g.overlaps.resize(nsec ? nsec - 1 : 0);
  parallel_for(g.overlaps.size(), threads_for(g.overlaps.size(), 16, threads), [&](std::size_t k) {
    const auto& lo = g.shapes[k];
    const auto& hi = g.shapes[k + 1];
    for (auto [i, j] : overlapping_boxes(boxes_of(lo), boxes_of(hi))) {
      if (lo[i].depth != hi[j].depth) continue;
      g.overlaps[k].push_back({i, j, overlap_ratio(stack.rings[k][i], lo[i], stack.rings[k + 1][j], hi[j])});
    }
  });
  return g;
}

// ---------------------------------------------------------------- mst

namespace {

struct MstEdge {
  double w;
  std::uint32_t u, v;  // canonical vertex numbers, u in the lower section
  bool operator<(const MstEdge& o) const { return std::tie(w, u, v) < std::tie(o.w, o.u, o.v); }
  bool operator==(const MstEdge& o) const { return u == o.u && v == o.v; }
};

double mst_weight(const EllipseFit& a, const EllipseFit& b) {
  return sq(a.centre.x - b.centre.x) + sq(a.centre.y - b.centre.y) + sq(a.major - b.major) + sq(a.minor - b.minor);
}

// A box of half-width r about a contour's centre; r = 0 for the centre alone.
Box2 reach(const ContourShape& s, double r) {
  return {{s.fit.centre.x - r, s.fit.centre.y - r}, {s.fit.centre.x + r, s.fit.centre.y + r}};
}

// The plausible edges between sections k and k + 1: a pair is plausible when
// either centre lies within kMaxLinkSpan of its own diameters of the other,
// so each side's reach box around the other side's centres finds them all.
void plausible_edges(const std::vector<ContourShape>& lo, const std::vector<ContourShape>& hi, std::uint32_t base_lo,
                     std::uint32_t base_hi, std::vector<MstEdge>& out) {
  // A hair wider than the test itself, which absurd() then makes exact.
  constexpr double widen = 1 + 1e-9;
  std::vector<Box2> lo_reach, lo_at, hi_reach, hi_at;
  for (const auto& s : lo) lo_reach.push_back(reach(s, widen * kMaxLinkSpan * s.fit.size())), lo_at.push_back(reach(s, 0));
  for (const auto& s : hi) hi_reach.push_back(reach(s, widen * kMaxLinkSpan * s.fit.size())), hi_at.push_back(reach(s, 0));
  auto pairs = overlapping_boxes(lo_reach, hi_at);
  for (auto [i, j] : overlapping_boxes(lo_at, hi_reach)) pairs.emplace_back(i, j);
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  for (auto [i, j] : pairs) {
    const auto &a = lo[i], &b = hi[j];
    if (a.depth != b.depth || absurd(a.fit, b.fit)) continue;
    out.push_back({mst_weight(a.fit, b.fit), base_lo + a.rank, base_hi + b.rank});
  }
}

// For each contour of `from`, its cheapest absurd edge to `to` (same
// nesting depth), searched outward from its centre along one axis in `to`
// sorted by centre on that axis, and stopped where the distance along it
// alone costs more (the weight is at least its square, so the cheapest is
// found whichever axis). The axis is the one the centres of `to` spread
// over more: contours in a row along the other (a vessel tree's, whose
// centres share x after projection) would leave every search the whole
// section, quadratic in its contours.
void cheapest_absurd_edges(const std::vector<ContourShape>& from, const std::vector<ContourShape>& to,
                           std::uint32_t base_from, std::uint32_t base_to, bool from_is_lower,
                           std::vector<MstEdge>& out) {
  double Vec2::*axis = &Vec2::x;
  auto spread = [&](double Vec2::*c) {
    const auto [lo, hi] = std::minmax_element(to.begin(), to.end(), [&](const auto& a, const auto& b) {
      return a.fit.centre.*c < b.fit.centre.*c;
    });
    return lo == to.end() ? 0.0 : hi->fit.centre.*c - lo->fit.centre.*c;
  };
  if (spread(&Vec2::y) > spread(&Vec2::x)) axis = &Vec2::y;
  auto at = [&](const ContourShape& c) { return c.fit.centre.*axis; };
  std::vector<std::uint32_t> by_axis(to.size());
  std::iota(by_axis.begin(), by_axis.end(), 0u);
  std::sort(by_axis.begin(), by_axis.end(), [&](auto a, auto b) {
    return std::pair(at(to[a]), to[a].rank) < std::pair(at(to[b]), to[b].rank);
  });
  for (const auto& a : from) {
    const double ax = at(a);
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t best_rank = 0;
    auto consider = [&](const ContourShape& b) {
      if (a.depth != b.depth || !absurd(a.fit, b.fit)) return;
      const double w = mst_weight(a.fit, b.fit);
      if (w < best || (w == best && b.rank < best_rank)) best = w, best_rank = b.rank;
    };
    const auto mid = std::lower_bound(by_axis.begin(), by_axis.end(), ax,
                                      [&](std::uint32_t j, double x) { return at(to[j]) < x; });
    for (auto it = mid; it != by_axis.end() && sq(at(to[*it]) - ax) <= best; ++it) consider(to[*it]);
    for (auto it = mid; it != by_axis.begin() && sq(at(to[*(it - 1)]) - ax) <= best;) consider(to[*--it]);
    if (best == std::numeric_limits<double>::infinity()) continue;
    const std::uint32_t u = base_from + a.rank, v = base_to + best_rank;
    out.push_back(from_is_lower ? MstEdge{best, u, v} : MstEdge{best, v, u});
  }
}

// Kruskal over edges in (weight, u, v) order (the caller sorts them), so
// ties break the same way whatever order the file lists contours in.
std::vector<MstEdge> spanning_forest(const std::vector<MstEdge>& edges, std::size_t vertices) {
  UnionFind uf(vertices);
  std::vector<MstEdge> tree;
  for (const auto& e : edges)
    if (uf.find(e.u) != uf.find(e.v)) uf.unite(e.u, e.v), tree.push_back(e);
  return tree;
}

// What an mst link's comment says.
std::string mst_why(const CorrLink& l, const std::vector<std::vector<ContourShape>>& shapes) {
  const auto &a = shapes[l.section][l.lower].fit, &b = shapes[l.section + 1][l.upper].fit;
  const double span = centre_distance(a, b) / std::max(a.size(), b.size());
  return fmt::format("mst cost {:.4g}, centres {:.2f} diameters apart", l.cost, span);
}

// Sorted runs into one sorted vector, merged two by two: each section
// pair's edges sort on its worker, and the merges cost less than sorting
// them all at once on one thread.
std::vector<MstEdge> merge_runs(std::vector<std::vector<MstEdge>> runs) {
  while (runs.size() > 1) {
    std::vector<std::vector<MstEdge>> next((runs.size() + 1) / 2);
    for (std::size_t i = 0; i < runs.size(); i += 2) {
      if (i + 1 == runs.size()) {
        next[i / 2] = std::move(runs[i]);
        continue;
      }
      next[i / 2].resize(runs[i].size() + runs[i + 1].size());
      std::merge(runs[i].begin(), runs[i].end(), runs[i + 1].begin(), runs[i + 1].end(), next[i / 2].begin());
    }
    runs = std::move(next);
  }
  return runs.empty() ? std::vector<MstEdge>{} : std::move(runs.front());
}

}  // namespace

namespace {

// infer_mst, and without `rejected` its links alone (what --infer=auto
// weighs): no absurd edges, no wider tree, no rejected links.
CorrResult mst(const CorrStack& stack, const CorrGeometry& g, bool explain, bool rejected) {
  const auto& shapes = g.shapes;
  const std::size_t nsec = shapes.size();
  // Vertices numbered in canonical order (section, rank).
  std::vector<std::uint32_t> base(nsec + 1, 0);
  for (std::size_t k = 0; k < nsec; ++k) base[k + 1] = base[k] + static_cast<std::uint32_t>(shapes[k].size());
  std::vector<std::vector<MstEdge>> plausible(nsec ? nsec - 1 : 0), absurd_edges(plausible.size());
  parallel_for(plausible.size(), threads_for(plausible.size(), 16, g.threads), [&](std::size_t k) {
    plausible_edges(shapes[k], shapes[k + 1], base[k], base[k + 1], plausible[k]);
    if (rejected) {
      cheapest_absurd_edges(shapes[k], shapes[k + 1], base[k], base[k + 1], true, absurd_edges[k]);
      cheapest_absurd_edges(shapes[k + 1], shapes[k], base[k + 1], base[k], false, absurd_edges[k]);
    }
    std::sort(plausible[k].begin(), plausible[k].end());
  });
  const auto links = spanning_forest(merge_runs(std::move(plausible)), base[nsec]);
  std::vector<MstEdge> wider;
  if (rejected) {
    // The absurd edges a tree over the links and the cheapest absurd edges takes.
    std::vector<MstEdge> candidates = links;
    for (auto& v : absurd_edges) candidates.insert(candidates.end(), v.begin(), v.end());
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    wider = spanning_forest(candidates, base[nsec]);
  }

  // Back from canonical vertex numbers to (section, contour).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> where(base[nsec]);
  for (std::uint32_t k = 0; k < nsec; ++k)
    for (std::uint32_t i = 0; i < shapes[k].size(); ++i) where[base[k] + shapes[k][i].rank] = {k, i};
  CorrResult r;
  auto collect = [&](const std::vector<MstEdge>& tree, bool only_absurd, std::vector<CorrLink>& out) {
    if (!only_absurd) out.reserve(out.size() + tree.size());
    for (const auto& e : tree) {
      const auto u = where[e.u], v = where[e.v];
      const auto &a = shapes[u.first][u.second], &b = shapes[v.first][v.second];
      if (only_absurd && !absurd(a.fit, b.fit)) continue;
      CorrLink l;
      l.section = u.first;
      l.lower = u.second;
      l.upper = v.second;
      l.cost = e.w;
      l.overlap = only_absurd ? overlap_ratio(stack.rings[u.first][u.second], a, stack.rings[v.first][v.second], b)
                              : g.overlap(u.first, u.second, v.second);
      // A diagnostic quotes the rejected links' reasons; the links' only a comment.
      if (only_absurd || explain) l.why = mst_why(l, shapes);
      out.push_back(std::move(l));
    }
  };
  collect(links, false, r.links);
  collect(wider, true, r.rejected);
  if (auto n = split_many_to_many(r.links, shapes))
    r.notes.push_back(fmt::format("{} link{} dropped to split many-to-many junctions", n, n == 1 ? "" : "s"));
  if (auto n = drop_untouching_branches(r.links, shapes))
    r.notes.push_back(fmt::format("{} link{} dropped that would branch into a contour not overlapping its partner",
                                  n, n == 1 ? "" : "s"));
  finish(r);
  if (auto n = drop_loose_branches(r.links, shapes))
    r.notes.push_back(fmt::format("{} link{} dropped between contours that do not overlap at a branch whose others do",
                                  n, n == 1 ? "" : "s"));
  return r;
}

}  // namespace

CorrResult infer_mst(const CorrStack& stack, const CorrGeometry& g, bool explain) {
  return mst(stack, g, explain, true);
}

CorrResult infer_mst(const CorrStack& stack) { return infer_mst(stack, analyse(stack)); }

void explain_mst(CorrResult& r, const CorrGeometry& geometry) {
  for (auto& l : r.links) l.why = mst_why(l, geometry.shapes);
}

// ---------------------------------------------------------------- overlap

CorrResult infer_overlap(const CorrStack& stack, const CorrGeometry& g, bool explain) {
  const auto& shapes = g.shapes;
  CorrResult r;
  for (std::uint32_t k = 0; k + 1 < shapes.size(); ++k) {
    const auto &ra = stack.rings[k], &rb = stack.rings[k + 1];
    std::vector<char> up(ra.size(), 0), down(rb.size(), 0);
    for (const auto& o : g.overlaps[k]) {
      if (o.ratio < kMinOverlap) continue;
      up[o.lower] = down[o.upper] = 1;
      r.links.push_back(
          {k, o.lower, o.upper, 1 - o.ratio, o.ratio, explain ? fmt::format("overlap {:.2f}", o.ratio) : std::string()});
    }
    link_grown(stack, shapes, k, up, down, r.links, explain);
  }
  finish(r);
  return r;
}

CorrResult infer_overlap(const CorrStack& stack) { return infer_overlap(stack, analyse(stack)); }

AutoChoice choose_method(const CorrStack& stack, const CorrGeometry& g, bool explain) {
  AutoChoice c;
  // The links alone decide; their rejected ones only matter when mst is chosen.
  const CorrResult links = mst(stack, g, false, false);
  std::size_t overlapping = 0;
  for (const auto& l : links.links) overlapping += l.overlap >= kMinOverlap;
  c.mst_links = links.links.size();
  c.share = links.links.empty() ? 0.0 : static_cast<double>(overlapping) / static_cast<double>(links.links.size());
  c.overlap = c.share >= kAutoOverlapShare;
  if (!c.overlap) {
    c.mst = infer_mst(stack, g, false);
    if (explain) explain_mst(c.mst, g);
  }
  return c;
}

AutoChoice choose_method(const CorrStack& stack) { return choose_method(stack, analyse(stack)); }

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

using Shapes = std::vector<std::vector<ContourShape>>;

// The stack's elements: each contour, or the pieces of a complex one, with
// its ellipse; in each section by rank.
struct Elements {
  std::vector<std::vector<int>> at;  // element ids per section
  std::vector<Element> el;
  std::size_t complex_count = 0, pieces = 0;
};

Elements split_into_elements(const CorrStack& stack, const Shapes& shapes) {
  Elements E;
  auto& at = E.at;
  auto& el = E.el;
  auto& complex_count = E.complex_count;
  auto& pieces = E.pieces;
  at.resize(shapes.size());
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
  return E;
}

// Growth, section by section: every open cylinder bids for the elements of
// the next section; the closest bids win.
std::vector<Cylinder> grow_cylinders(const CorrStack& stack, Elements& E) {
  const auto& H = stack.heights;
  const auto& at = E.at;
  auto& el = E.el;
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
  return cyl;
}

// The link between two elements' contours, with its overlap and cost.
CorrLink link_between(const CorrStack& stack, const Shapes& shapes, const Element& a, const Element& b,
                      std::string why) {
  CorrLink l;
  l.section = a.section;
  l.lower = a.contour;
  l.upper = b.contour;
  l.overlap = overlap_ratio(stack.rings[a.section][a.contour], shapes[a.section][a.contour],
                            stack.rings[b.section][b.contour], shapes[b.section][b.contour]);
  l.cost = centre_distance(a.shape.fit, b.shape.fit) / std::max(a.shape.fit.size(), b.shape.fit.size());
  l.why = std::move(why);
  return l;
}

// What the assembly found: junctions by kind, and the objects.
struct Junctions {
  std::size_t three = 0, two = 0, straight = 0, objects = 0;
};

// Assembly: a cylinder that starts at k+1 joins what it best meets at k (an
// ending cylinder or one passing through); an ending cylinder still alone
// joins what it best meets at k+1. Adds a link per join to r.
Junctions join_cylinders(const CorrStack& stack, const Shapes& shapes, const Elements& E,
                         const std::vector<Cylinder>& cyl, CorrResult& r) {
  const auto& at = E.at;
  const auto& el = E.el;
  std::vector<std::uint32_t> object(cyl.size());
  std::iota(object.begin(), object.end(), 0u);
  auto find = [&](std::uint32_t c) {
    while (object[c] != c) c = object[c] = object[object[c]];
    return c;
  };
  auto add_link = [&](int lo, int hi, std::string why) {
    r.links.push_back(link_between(stack, shapes, el[lo], el[hi], std::move(why)));
  };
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
  return {three, two, straight, objects};
}

}  // namespace

CorrResult infer_cylinders(const CorrStack& stack) {
  const auto shapes = describe(stack);
  Elements E = split_into_elements(stack, shapes);
  const std::vector<Cylinder> cyl = grow_cylinders(stack, E);
  CorrResult r;
  for (std::size_t c = 0; c < cyl.size(); ++c)
    for (std::size_t i = 0; i + 1 < cyl[c].elements.size(); ++i)
      r.links.push_back(link_between(stack, shapes, E.el[cyl[c].elements[i]], E.el[cyl[c].elements[i + 1]],
                                     fmt::format("cylinder {}", c)));
  const Junctions j = join_cylinders(stack, shapes, E, cyl, r);
  r.notes.push_back(fmt::format("{} cylinders in {} objects from {} elements ({} complex contours, {} split)",
                                cyl.size(), j.objects, E.el.size(), E.complex_count, E.pieces));
  r.notes.push_back(fmt::format("branch points: {} 3-cylinder, {} 2-cylinder, {} straight connections", j.three,
                                j.two, j.straight));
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
