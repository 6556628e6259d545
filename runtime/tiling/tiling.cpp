// Tiling search on the toroidal graph. The torus is cut open along the
// smaller contour X (M points) into a grid doubled in that direction:
// columns a in [0, 2M), rows r in [0, N] over the other contour Y. A tiling is
// a monotone path from (k, 0) to (k + M, N) for some start k < M. The
// tabulated Exact runs Fuchs-Kedem-Uselton: optimal paths for different starts
// can be chosen not to cross, so the path for the middle start of (lo, hi) is
// searched only between the paths of lo and hi, and each level of the
// recursion costs O(MN). The Area metric's default searches
// (Grid::pruned_search) visit only the vertices that lower bounds on the
// remaining arcs cannot rule out, and bound all other starts at once by the
// same non-crossing argument.
#include "runtime/tiling/tiling.hpp"
#include "runtime/tiling/grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace sdl {
namespace {

using detail::Frame;
using detail::Grid;
using detail::kernels;
using detail::Kernels;
using detail::kInf;
using detail::make_frame;
using detail::Workspace;

// Exact goes to the tabulated search at once when the in-step path costs
// more than kWeakGapBound times the gap's lower bound on every tiling and
// the grid has at least kWeakGapCells vertices. The ratio is about 1 for
// neighbouring sections of one shape (1.0-1.1 on the wavy tube and the
// RT body outline, at most 2.5 on the Reconstruct bunny), 3.7 where a
// circle grows a bump, 4-18 for a circle against a star or an ellipse
// turned 90 degrees, whose pruned searches the tables then decide anyway.
// Small grids stay pruned: there both ways cost the same (the bundle's 100 x
// 100 pairs, ratio 2.7-5.8: 55-57 us a pair either way).
constexpr double kWeakGapBound = 4;
constexpr double kWeakGapCells = 200.0 * 200.0;

// Fuchs-Kedem-Uselton over starts 0..M-1. Every path between the paths of
// lo and hi passes through every vertex those two share, and between the
// first and the last shared vertex may follow lo (optimal between them), so
// only the parts before and after are searched.
//
// Branch and bound (`bound`): before a range (lo, hi) of starts is split, one
// sweep over its band finds a lower bound on every cycle in it, the shortest
// path from any start in the range to any end, relaxed with the potential of
// the seam row: a path from (a, 0) to (b + M, N) costs its arcs plus
// S_0(a) - S_0(b), which is its cycle cost when a == b. A range whose bound
// exceeds the best cycle so far (plus a rounding margin) holds no better
// cycle and is skipped; when the relaxed optimum closes into a cycle (its
// stretches along the seam row overlap) that cycle is optimal for the whole
// range, which is then done. Similar contours usually end the search at the
// first bound: two sweeps in all.
class Exact {
 public:
  Exact(Workspace& ws, Grid& g, bool bound)
      : g_(g),
        M_(g.M()),
        N_(g.N()),
        rows_(static_cast<std::size_t>(N_) + 1),
        paths_(ws.paths),
        costs_(ws.costs),
        bound_(bound) {
    int depth = kFirstDepth;
    while ((1 << (depth - kFirstDepth)) < M_) ++depth;
    paths_.resize(static_cast<std::size_t>(depth + 2) * rows_);
    costs_.resize(paths_.size());
  }

  double run() {
    int* p0 = path(0);
    int* pM = path(1);
    p0[N_] = M_;
    consider(0, g_.tabulate_and_sweep(0, p0), p0);
    // Rounding: every figure compared is a sum along a path of at most
    // 2M + N arcs, each step a few operations on values within 4x magnitude.
    margin_ = 32.0 * (2.0 * M_ + N_ + 2) * std::numeric_limits<double>::epsilon() * g_.magnitude();
    for (std::size_t r = 0; r < rows_; ++r) pM[r] = p0[r] + M_;
    g_.path_costs({0, p0}, cost(0));  // slot 1 is only ever an upper bound: no costs
    if (examine(0, M_, 0, 1).open) solve(0, M_, 0, 1, kFirstDepth);
    return best_cost_;
  }

  int best_start() const { return best_k_; }
  const int* best_right() { return path(2); }

 private:
  // Slots: 0 start 0, 1 start M, 2 best so far, 3 scratch, then one per depth.
  static constexpr int kScratch = 3, kFirstDepth = 4;

  int* path(int slot) { return &paths_[static_cast<std::size_t>(slot) * rows_]; }
  double* cost(int slot) { return &costs_[static_cast<std::size_t>(slot) * rows_]; }

  // Rows r1..r2 where the paths of lo and hi share vertices; r1 > N: none.
  void shared(Grid::Path plo, Grid::Path phi, int& r1, int& r2) const {
    r1 = 0;
    while (r1 <= N_ && phi.left(r1) > plo.right[r1]) ++r1;
    r2 = N_;
    if (r1 <= N_)
      while (phi.left(r2) > plo.right[r2]) --r2;
  }

  struct Range {
    bool open = true;  // neither skipped nor solved by its bound
    double bound = -kInf;
  };

  // The bound of the starts strictly between lo and hi (paths in slots slo,
  // shi); records the cycle when the relaxed optimum is one.
  Range examine(int lo, int hi, int slo, int shi) {
    Range out;
    if (!bound_ || hi - lo < 3) return out;  // one start: bounding costs as much as solving
    const Grid::Path plo{lo, path(slo)}, phi{hi, path(shi)};
    int* pk = path(kScratch);
    int r1, r2;
    shared(plo, phi, r1, r2);
    const int klo = lo + 1, khi = hi - 1;
    const Grid::Vertex src{klo, 0};
    const double d0 = g_.S(0, klo);  // the potential of the start
    double c;
    if (r1 > N_) {
      c = g_.sweep(klo, khi, src, d0, {0, N_}, true, plo, phi, pk);
    } else {
      const Grid::Vertex v1{phi.left(r1), r1}, v2{plo.right[r2], r2};
      c = g_.sweep(klo, khi, src, d0, v1, false, plo, phi, pk);
      std::copy(plo.right + r1, plo.right + r2, pk + r1);
      c += g_.cost_at(plo, cost(slo), v2) - g_.cost_at(plo, cost(slo), v1);
      c = g_.sweep(klo, khi, v2, c, {0, N_}, true, plo, phi, pk);
    }
    out.bound = c;
    if (c > best_cost_ + margin_) {
      out.open = false;
      ++stats_.pruned;
      return out;
    }
    // The relaxed path leaves the seam row at column pk[0] and reaches it
    // again at pk[N - 1] - M: a cycle if some start in range lies between.
    const int s = std::max(klo, pk[N_ - 1] - M_);
    if (s <= std::min(khi, pk[0])) {
      pk[N_] = s + M_;
      g_.path_costs({s, pk}, cost(kScratch));
      consider(s, cost(kScratch)[N_], pk);
      out.open = false;
      ++stats_.closed;
    }
    return out;
  }

  // Starts strictly between lo and hi, whose paths are in slots slo, shi.
  void solve(int lo, int hi, int slo, int shi, int depth) {
    if (hi - lo < 2) return;
    const int k = lo + (hi - lo) / 2;
    const Grid::Path plo{lo, path(slo)}, phi{hi, path(shi)};
    int* pk = path(depth);
    pk[N_] = k + M_;
    // Shared vertices: in row r the paths overlap on [left of hi, right of lo].
    int r1, r2;
    shared(plo, phi, r1, r2);
    double c;
    if (r1 > N_) {
      c = g_.sweep(k, {k, 0}, 0, {k + M_, N_}, plo, phi, pk);
    } else {
      const Grid::Vertex v1{phi.left(r1), r1}, v2{plo.right[r2], r2};
      c = g_.sweep(k, {k, 0}, 0, v1, plo, phi, pk);
      std::copy(plo.right + r1, plo.right + r2, pk + r1);
      c += g_.cost_at(plo, cost(slo), v2) - g_.cost_at(plo, cost(slo), v1);
      c = g_.sweep(k, v2, c, {k + M_, N_}, plo, phi, pk);
    }
    g_.path_costs({k, pk}, cost(depth));
    consider(k, c, pk);
    ++stats_.solved;
    // Both halves bounded first, the more promising searched first.
    Range left = examine(lo, k, slo, depth), right = examine(k, hi, depth, shi);
    if (right.open && right.bound < left.bound) {
      solve(k, hi, depth, shi, depth + 1);
      if (left.open && left.bound <= best_cost_ + margin_) solve(lo, k, slo, depth, depth + 1);
    } else {
      if (left.open) solve(lo, k, slo, depth, depth + 1);
      if (right.open && right.bound <= best_cost_ + margin_) solve(k, hi, depth, shi, depth + 1);
    }
  }

  void consider(int k, double c, const int* right) {
    if (c < best_cost_ || (c == best_cost_ && k < best_k_)) {
      best_cost_ = c;
      best_k_ = k;
      std::copy(right, right + rows_, path(2));
    }
  }

  Grid& g_;
  int M_, N_;
  std::size_t rows_;
  std::vector<int>& paths_;
  std::vector<double>& costs_;  // per slot: Grid::path_costs
  bool bound_;
  double margin_ = 0;
  double best_cost_ = kInf;
  int best_k_ = 0;

 public:
  struct Stats {
    int solved = 0, pruned = 0, closed = 0;
  } stats_;
};

}  // namespace

Tiling tile_contours(std::span<const Vec3> P, std::span<const Vec3> Q, const TilingOptions& options) {
  Tiling out;
  if (P.empty() || Q.empty()) return out;
  thread_local Workspace ws;
  const Frame f = make_frame(P, Q, options.normalize);
  const bool transposed = Q.size() < P.size();

  const Kernels& k = kernels(options.isa);

  auto full_exact = [&] {
    Grid g(ws, k, f, options.metric, transposed, 0);
    Exact e(ws, g, options.bound);
    out.cost = e.run();
    out.triangles = g.triangles(e.best_start(), e.best_right());
    out.tabulated = true;
    return out;
  };
  const bool pruned = options.plan != TilingPlan::Tables && options.metric == TilingMetric::Area;
  if (options.search == TilingSearch::Exact && !pruned) return full_exact();

  // The closest pair of points in the costing frame: FixedStart's start.
  ws.tmp.resize(3 * f.q.size() + 6 * ((f.q.size() + 63) / 64 * 8));  // points, then boxes (closest_avx512)
  double* q = ws.tmp.data();
  for (std::size_t j = 0, n = f.q.size(); j < n; ++j) q[j] = f.q[j].x, q[n + j] = f.q[j].y, q[2 * n + j] = f.q[j].z;
  const std::size_t best = k.closest(f.p.data(), f.p.size(), q, f.q.size());
  const std::size_t bi = best / f.q.size(), bj = best % f.q.size();
  const std::size_t start_x = transposed ? bj : bi;
  const std::size_t shift = transposed ? bi : bj;
  Grid g(ws, k, f, options.metric, transposed, shift);
  const int k0 = static_cast<int>(start_x), M = g.M(), N = g.N();
  std::vector<int> right(static_cast<std::size_t>(N) + 1);
  right.back() = k0 + M;
  bool apart = false;
  const double mag = pruned ? g.area_bounds(f.axis, apart) : 0;
  // Contours not apart along the axis give no bounds: the plain DP would
  // visit nearly every vertex, the tabulated searches do that faster.
  auto full_fixed = [&] {
    out.cost = g.stream_sweep(k0, right.data());
    out.triangles = g.triangles(k0, right.data());
    out.tabulated = true;
    return out;
  };
  if (!pruned || !apart) return options.search == TilingSearch::Exact ? full_exact() : full_fixed();

  double limit = g.step_bound(k0);
  // Sections that differ in shape: the gap explains a small part of the cost
  // (most of it is the lateral area between the outlines, which the bounds
  // cannot see), so the pruned searches visit most of the grid, and Exact's
  // bound on the other starts rarely settles them: the tabulated search
  // alone then takes about half the instructions (tiling_bench's dissimilar
  // rows; 24% more on the 300 x 800 star, which the pruned search settled).
  // Decided on the in-step path before any search, so Full decides alike.
  if (options.search == TilingSearch::Exact && double(M) * N >= kWeakGapCells && limit > kWeakGapBound * g.gap_bound())
    return full_exact();
  // Every figure compared is a sum along a path of at most 2M + N arcs
  // (potentials included), each term below mag.
  const double tol = 64.0 * (2.0 * M + N + 2) * std::numeric_limits<double>::epsilon() * (mag + limit);
  if (!std::isfinite(tol) && options.search == TilingSearch::Exact) return full_exact();
  if (options.plan == TilingPlan::Full) limit = kInf;
  const double zero = 0;
  int s = k0;
  double c = g.pruned_search({k0, k0, &zero, {}, {}}, limit + tol, right.data(), &s);
  if (!(c < kInf))  // only if step_bound was wrong: never expected
    return options.search == TilingSearch::Exact ? full_exact() : full_fixed();
  if (options.search == TilingSearch::Exact) {
    // Every other start's best cycle lies between the path of k0 and its copy
    // one turn on (Fuchs, Kedem & Uselton); bound the starts just after k0
    // and those just before k0 + M by the relaxation, each with the seam row's
    // own costs as potential near k0 (so a relaxed path that is a cycle costs
    // what the cycle does) and the lower bounds further out (so h stays
    // tight). A cycle cheaper than k0's by more than rounding is taken when
    // the relaxed optimum is one; else the full search decides.
    std::vector<int> lo_right(right), hi_right(right), pk(right.size());
    for (int& x : hi_right) x += M;
    const Grid::Path lo{k0, lo_right.data()}, hi{k0 + M, hi_right.data()};
    std::vector<int> best_right(right);
    int best_start = k0;
    const int half = (M - 1) / 2;
    for (int part = 0; part < 2; ++part) {
      const int klo = part == 0 ? k0 + 1 : k0 + half + 1, khi = part == 0 ? k0 + half : k0 + M - 1;
      if (klo > khi) continue;
      const int window = std::min(khi - klo, 32);
      std::vector<double> phi = g.seam_potential(klo, khi, part == 0 ? klo : khi - window, window);
      int a = klo;
      const double bound = g.pruned_search({klo, khi, phi.data(), lo, hi},
                                           options.plan == TilingPlan::Full ? kInf : c + tol, pk.data(), &a);
      if (!(bound < c - tol)) continue;
      // A cycle: the relaxed path leaves row 0 at pk[0] and reaches row N at
      // pk[N - 1], so any start between pk[N - 1] - M and pk[0] closes it.
      const int cs = std::max(klo, pk[static_cast<std::size_t>(N) - 1] - M);
      if (cs > std::min(khi, pk[0])) return full_exact();
      pk.back() = cs + M;
      const double cycle = g.path_area(cs, pk.data());
      if (!(cycle <= bound + tol)) return full_exact();
      if (cycle < c - tol) c = cycle, best_start = cs, best_right = pk;
    }
    out.cost = c;
    out.triangles = g.triangles(best_start, best_right.data());
    return out;
  }
  out.cost = c;
  out.triangles = g.triangles(k0, right.data());
  return out;
}

std::string_view metric_name(TilingMetric m) {
  switch (m) {
    case TilingMetric::Area: return "area";
    case TilingMetric::SpanLength: return "span-length";
    case TilingMetric::Volume: return "volume";
  }
  return "?";
}

std::string_view search_name(TilingSearch s) {
  switch (s) {
    case TilingSearch::Exact: return "exact";
    case TilingSearch::FixedStart: return "fixed-start";
  }
  return "?";
}

}  // namespace sdl
