// The tiling search's grid (runtime/tiling/tiling.cpp cuts the torus open
// into it): the pair in its costing frame, the buffers each thread reuses,
// and Grid, which holds one search's arc costs and runs its sweeps. Its
// small members are here, the costs and sweeps in grid.cpp, the Area
// metric's bounds and pruned search in grid_bounds.cpp.
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "runtime/geometry/vec.hpp"
#include "runtime/mesh/mesh.hpp"
#include "runtime/tiling/kernels.hpp"
#include "runtime/tiling/tiling.hpp"

namespace sdl::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// The pair as the search costs it: P and Q, centred and scaled when normalising.
struct Frame {
  std::vector<Vec3> p, q;
  Vec3 reference;  // for the volume metric
  Vec3 axis;       // unit: the stacking direction (see TilingOptions::normalize)
};

// P and Q in the costing frame (see TilingOptions::normalize).
Frame make_frame(std::span<const Vec3> P, std::span<const Vec3> Q, bool normalize);

// Buffers reused by every search on this thread: the tables are large and
// would otherwise be allocated and faulted in on each call.
struct Workspace {
  std::vector<double> soa;   // per-column precomputations, structure of arrays
  std::vector<double> S;     // (N + 1) rows of M + 1: running sums of column-arc costs
  std::vector<double> R;     // N rows of M: row-arc costs
  std::vector<double> tmp;   // one row
  std::vector<double> D;     // distances in the current row, 2M + 1
  std::vector<std::uint8_t> bp;  // (N + 1) rows of 2M + 1: 1 = reached from the left
  std::vector<int> paths;
  std::vector<double> costs;
  // The plain DP (Grid::pruned_search).
  std::vector<double> lbx, lby, lenx, leny, hp, hr, cc, rc;
  std::vector<std::uint8_t> pbp;
  std::vector<int> row_first;
  std::vector<std::size_t> row_at;
};

// The grid for one search. Columns a in [0, 2M] walk X (index a mod M), rows
// r in [0, N] walk Y (index (r + shift) mod N). The arc (a, r) -> (a + 1, r)
// costs S_r(a + 1) - S_r(a), the arc (a, r) -> (a, r + 1) costs R_r(a).
// Exact tabulates the costs (it reads each about log M times), fused with
// its first sweep; FixedStart computes each row just before its sweep needs
// it, in one row's worth of buffers.
class Grid {
 public:
  // `transposed`: X is Q, so each arc's triangle has the other orientation.
  Grid(Workspace& ws, const Kernels& kernels, const Frame& f, TilingMetric metric, bool transposed,
       std::size_t shift);

  // Exact: tabulates every row's costs and, on the way, runs the sweep of
  // start k (see sweep_from).
  double tabulate_and_sweep(int k, int* right);

  // FixedStart: the sweep of start k with each row's costs computed in place.
  double stream_sweep(int k, int* right);

  // A monotone path: its start column and its last column in each row.
  struct Path {
    int start = 0;
    const int* right = nullptr;  // null: no bound
    int left(int r) const { return r == 0 ? start : right[r - 1]; }
  };
  struct Vertex {
    int a = 0, r = 0;
  };

  // Lower bounds on every arc's cost for the pruned search (Area only):
  // ws.lbx[t] for the triangles on edge t of X, ws.lby[j] for those on edge
  // j of Y (unshifted). A triangle with its edge e on one contour and its
  // apex on the other, v from the edge's first point to the apex, has twice
  // its area |e x v| >= |e| |u.v| - |u.e| |v| for the unit axis u (project
  // on u x e), and |u.v| >= the gap along u between the contours, |v| <=
  // dmax (also the edge lengths, ws.lenx and ws.leny). Shrunk by 1e-9 for
  // rounding. All 0 when the contours are not apart along u. Returns a bound
  // on any sum of arc costs along a row or a path (for rounding margins), and
  // in `apart` whether they are.
  double area_bounds(Vec3 u, bool& apart);

  // Area cost of the column arc (a, r) -> (a + 1, r) and of the row arc
  // (a, r - 1) -> (a, r), in scalar form (step_bound's path).
  double column_arc(int a, int r) const {
    const Vec3 x0 = x_[static_cast<std::size_t>(a % M_)], x1 = x_[static_cast<std::size_t>((a + 1) % M_)];
    return 0.5 * norm(cross(x1 - x0, Y(r) - x0));
  }
  double row_arc(int a, int r) const {
    const Vec3 x = x_[static_cast<std::size_t>(a % M_)];
    return 0.5 * norm(cross(Y(r - 1) - x, Y(r) - x));
  }

  // The potential of starts klo..khi for a relaxed pruned_search: phi(klo)
  // = 0, each step the seam row's own arc cost inside columns [wlo, wlo +
  // wn), the arc's lower bound outside.
  std::vector<double> seam_potential(int klo, int khi, int wlo, int wn);

  // Area of the path from start k with last columns right[0..N].
  double path_area(int k, const int* right) const;

  // An upper bound on the cost of the best path from start k (after
  // area_bounds, whose edge lengths it reads): the cost, rounded up, of the
  // path that keeps the fractions of both contours' lengths walked in step.
  // Near the optimum for similar contours, so the pruning is tight.
  double step_bound(int k) const;

  // The gap's lower bound on every tiling: the sum of all arcs' lower bounds
  // (after area_bounds).
  double gap_bound() const {
    double s = 0;
    for (double b : ws_.lbx) s += b;
    for (double b : ws_.lby) s += b;
    return s;
  }

  // The region of a pruned search (see pruned_search): starts klo..khi
  // (columns of row 0, khi - klo < M), each with potential phi[b - klo];
  // paths weakly right of `lo` and weakly left of `hi` when those are set.
  struct Region {
    int klo = 0, khi = 0;
    const double* phi = nullptr;
    Path lo, hi;
  };

  // Shortest path (Area only) from some (a, 0), a in [klo, khi], reached at
  // cost phi(a), to some (b + M, N), b in [klo, khi], less phi(b): one start
  // with phi = 0 is the best path from it; a range of starts with a
  // potential is a relaxation whose optimum bounds every cycle with a start
  // in the range from below (a cycle has a == b). Plain DP, each vertex the
  // cheaper of its two arcs (ties to the one from below), but only vertices
  // that can lie on a path of cost <= limit are visited: with g the cost to a
  // vertex and h the sum of the arcs' lower bounds (area_bounds) any path
  // from it still takes, less the best phi at an end, a vertex with g + h >
  // limit is dropped (h is consistent, so whatever is reached only through
  // it is too). Row r's live vertices form one run, from the first live one
  // of row r - 1 to where a run along the row stops being live; each arc's
  // cost is computed only there. Dropping vertices changes nothing else: on
  // the optimal path every value and choice is what the full DP computes.
  // Returns +inf when no end is within the limit; else writes the path's
  // last column of rows 0..N to right[] and its start to *start.
  double pruned_search(const Region& rg, double limit, int* right, int* start);

  int M() const { return M_; }
  int N() const { return N_; }


  // Shortest path from src (reached at cost d0) to dst among the paths with a
  // start in [klo, khi] weakly right of `lo` and left of `hi`. Writes the
  // path's last column of rows src.r .. dst.r - 1 to right[]. With `open_end`
  // the path may end anywhere in row dst.r (a column in [klo + M, khi + M]):
  // returns the minimum of D - S(dst.r, .) + S(dst.r, M) there and writes the
  // chosen end column to right[dst.r]. O(cells in the band).
  double sweep(int klo, int khi, Vertex src, double d0, Vertex dst, bool open_end, Path lo, Path hi, int* right);

  struct Row {
    const double* s;   // running sums S_r(0..M)
    const double* rc;  // row arcs into row r: R_{r-1}(0..M-1); null for r = 0
  };

  // The sweep of start k alone, unbounded: from (k, 0) to (k + M, N), the
  // same operations as sweep(k, ...) with no bounds, row(r) giving row r's
  // costs just before they are needed. Back-pointers in rows of M + 1 from
  // column k. Writes right[0..N-1]; returns the path's cost.
  template <class RowCosts>
  double sweep_from(int k, int* right, RowCosts&& row);

  double sweep(int k, Vertex src, double d0, Vertex dst, Path lo, Path hi, int* right) {
    return sweep(k, k, src, d0, dst, false, lo, hi, right);
  }

  // C[r] = cost of the path from its start to (right[r], r). O(N).
  void path_costs(Path p, double* C);

  // Running sum of row r at column a in [0, 2M].
  double S(int r, int a) {
    const double* s = row_sums(r);
    return a <= M_ ? s[a] : s[a - M_] + s[M_];
  }

  // An upper bound on the sum of |arc cost| along any path: for the rounding
  // margin of the bounds.
  double magnitude() const { return magnitude_; }

  // Cost of path p from its start to its vertex (a, r), given its costs C.
  double cost_at(Path p, const double* C, Vertex v) { return C[v.r] - S(v.r, p.right[v.r]) + S(v.r, v.a); }

  // The path's triangles in local P/Q indices, in path order from the one on
  // edge P_0 P_1 (so one cycle reads the same from any start).
  std::vector<Triangle> triangles(int k, const int* right) const;

 private:
  Vec3 Y(int r) const { return y_[(static_cast<std::size_t>(r) + shift_) % y_.size()]; }
  double* row_sums(int r) { return &ws_.S[static_cast<std::size_t>(r) * (M_ + 1)]; }
  double* row_costs(int r) { return &ws_.R[static_cast<std::size_t>(r) * M_]; }
  int wrap(int a) const { return a < M_ ? a : a < 2 * M_ ? a - M_ : a - 2 * M_; }
  // k arrays of M doubles in ws.soa.
  double* soa(int k) {
    ws_.soa.resize(static_cast<std::size_t>(k) * M_);
    return ws_.soa.data();
  }

  // Area: the column arc at (t, r) is the triangle (X_t, X_t+1, Y_r), twice
  // its area |e x (Y - X_t)| = |e x Y - e x X_t| with e the edge; the row arc
  // (X_a, Y_r, Y_r+1) has |(Y_r - X_a) x (Y_r+1 - X_a)| = |Y_r x Y_r+1 - X_a x f|.
  void prepare_area();

  void prepare_span();

  // Volume: minus the signed volume with the reference point o, a linear
  // function of the third vertex once the other two are fixed.
  void prepare_volume(Vec3 o, double sign);

  // Row r's running sums s[0..M] and, with rc (r > 0), the row arcs from row
  // r - 1 into it, rc[0..M-1]. Returns the row's share of magnitude().
  double cost_row(int r, double* s, double* rc);

  Workspace& ws_;
  const Kernels& k_;
  const std::vector<Vec3>& x_;
  const std::vector<Vec3>& y_;
  int M_, N_;
  TilingMetric metric_;
  bool transposed_;
  std::size_t shift_;
  Vec3 reference_;
  double magnitude_ = 0;
};

}  // namespace sdl::detail
