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
#include "runtime/tiling/kernels.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace sdl {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Vec3 centroid(std::span<const Vec3> pts) {
  Vec3 c;
  for (Vec3 p : pts) c += p;
  return (1.0 / static_cast<double>(pts.size())) * c;
}

double mean_radius(std::span<const Vec3> pts, Vec3 c) {
  double s = 0;
  for (Vec3 p : pts) s += norm(p - c);
  s /= static_cast<double>(pts.size());
  return std::isfinite(s) && s > 0 ? s : 1.0;
}

// Twice the vector area of a ring (Newell): normal direction times 2 * area.
Vec3 area_vector(std::span<const Vec3> pts) {
  Vec3 v;
  for (std::size_t i = 0; i < pts.size(); ++i) v += cross(pts[i], pts[(i + 1) % pts.size()]);
  return v;
}

struct Frame {
  std::vector<Vec3> p, q;
  Vec3 reference;  // for the volume metric
  Vec3 axis;       // unit: the stacking direction (see TilingOptions::normalize)
};

Frame make_frame(std::span<const Vec3> P, std::span<const Vec3> Q, bool normalize) {
  Frame f{{P.begin(), P.end()}, {Q.begin(), Q.end()}, {}, {}};
  const Vec3 cp = centroid(P), cq = centroid(Q);
  Vec3 axis = normalized(area_vector(P) + area_vector(Q));
  if (norm(axis) == 0) axis = normalized(cq - cp);
  if (norm(axis) == 0) axis = {0, 0, 1};
  f.axis = axis;
  if (normalize) {
    const double sp = mean_radius(P, cp), sq = mean_radius(Q, cq);
    const double lift = dot(cq - cp, axis) / (0.5 * (sp + sq));
    for (Vec3& x : f.p) x = (1.0 / sp) * (x - cp);
    for (Vec3& x : f.q) x = (1.0 / sq) * (x - cq) + lift * axis;
  }
  Vec3 c;
  for (Vec3 x : f.p) c += x;
  for (Vec3 x : f.q) c += x;
  f.reference = (1.0 / static_cast<double>(f.p.size() + f.q.size())) * c;
  return f;
}
using detail::Kernels;
using detail::kernels;
using detail::prefix_sum;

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

// Costs: each metric's tables per column of X, and the arc costs of one row.

Grid::Grid(Workspace& ws, const Kernels& kernels, const Frame& f, TilingMetric metric, bool transposed,
           std::size_t shift)
    : ws_(ws),
      k_(kernels),
      x_(transposed ? f.q : f.p),
      y_(transposed ? f.p : f.q),
      M_(static_cast<int>(x_.size())),
      N_(static_cast<int>(y_.size())),
      metric_(metric),
      transposed_(transposed),
      shift_(shift),
      reference_(f.reference) {
  const std::size_t M = static_cast<std::size_t>(M_);
  ws.tmp.resize(M);
  ws.D.resize(2 * M + 1);
  switch (metric) {
    case TilingMetric::Area: prepare_area(); break;
    case TilingMetric::SpanLength: prepare_span(); break;
    case TilingMetric::Volume: prepare_volume(f.reference, transposed ? -1.0 : 1.0); break;
  }
}

void Grid::prepare_area() {
  const int M = M_;
  double* b = soa(9);
  double *ex = b, *ey = b + M, *ez = b + 2 * M, *cx = b + 3 * M, *cy = b + 4 * M, *cz = b + 5 * M;
  double *px = b + 6 * M, *py = b + 7 * M, *pz = b + 8 * M;
  for (int t = 0; t < M; ++t) {
    const Vec3 x0 = x_[static_cast<std::size_t>(t)], e = x_[static_cast<std::size_t>((t + 1) % M)] - x0;
    const Vec3 c = cross(e, x0);
    ex[t] = e.x, ey[t] = e.y, ez[t] = e.z, cx[t] = c.x, cy[t] = c.y, cz[t] = c.z;
    px[t] = x0.x, py[t] = x0.y, pz[t] = x0.z;
  }
}

void Grid::prepare_span() {
  const int M = M_;
  double* b = soa(3);
  double *px = b, *py = b + M, *pz = b + 2 * M;
  for (int t = 0; t < M; ++t) px[t] = x_[t].x, py[t] = x_[t].y, pz[t] = x_[t].z;
}

void Grid::prepare_volume(Vec3 o, double sign) {
  const int M = M_;
  const double w = -sign / 6.0;
  double* b = soa(6);
  double *hx = b, *hy = b + M, *hz = b + 2 * M, *px = b + 3 * M, *py = b + 4 * M, *pz = b + 5 * M;
  for (int t = 0; t < M; ++t) {
    const Vec3 x0 = x_[t] - o, h = cross(x0, x_[(t + 1) % M] - o);
    hx[t] = w * h.x, hy[t] = w * h.y, hz[t] = w * h.z;
    px[t] = w * x0.x, py[t] = w * x0.y, pz[t] = w * x0.z;
  }
}

double Grid::cost_row(int r, double* s, double* rc) {
  const int M = M_;
  const double* b = ws_.soa.data();
  double* c = ws_.tmp.data();
  switch (metric_) {
    case TilingMetric::Area: {
      const Vec3 y = Y(r);
      Vec3 f, g;
      if (rc) {
        const Vec3 y0 = Y(r - 1);
        f = y - y0, g = cross(y0, y);
      }
      k_.area(b, M, 0, M, y, f, g, c, rc);
      prefix_sum(c, s, M);
      return s[M];
    }
    case TilingMetric::SpanLength: {
      // An arc costs the span it ends on, |X_a - Y_r|: one row of
      // distances serves the column arcs of row r and the row arcs into it.
      double* d = rc ? rc : c;
      k_.span(b, M, Y(r), d);
      s[0] = 0;
      for (int t = 0; t + 1 < M; ++t) s[t + 1] = d[t + 1];
      s[M] = d[0];
      prefix_sum(s + 1, s, M);  // in place: reads s[i + 1] before writing it
      return s[M];
    }
    case TilingMetric::Volume: {
      const double *hx = b, *hy = b + M, *hz = b + 2 * M, *px = b + 3 * M, *py = b + 4 * M, *pz = b + 5 * M;
      const Vec3 y = Y(r) - reference_;
      double abs_sum = 0;
      for (int t = 0; t < M; ++t) {
        c[t] = hx[t] * y.x + hy[t] * y.y + hz[t] * y.z;
        abs_sum += std::abs(c[t]);
      }
      prefix_sum(c, s, M);
      if (rc) {
        const Vec3 kk = cross(y, Y(r - 1) - reference_);
        for (int a = 0; a < M; ++a) rc[a] = px[a] * kk.x + py[a] * kk.y + pz[a] * kk.z;
      }
      return abs_sum;
    }
  }
  return 0;
}

// The search: sweeps of the DP over the grid or a band of it, and the path they find.

template <class RowCosts>
double Grid::sweep_from(int k, int* right, RowCosts&& row) {
  const int M = M_;
  const std::size_t bstride = static_cast<std::size_t>(M) + 1;
  double* D = ws_.D.data();
  std::uint8_t* bp = ws_.bp.data();
  {
    const Row c = row(0);
    const double base = 0 - c.s[k];
    D[k] = 0;
    for (int a = k + 1; a <= M; ++a) D[a] = base + c.s[a];
    for (int a = M + 1; a <= k + M; ++a) D[a] = base + (c.s[a - M] + c.s[M]);
  }
  for (int r = 1; r <= N_; ++r) {
    const Row c = row(r);
    std::uint8_t* b = bp + static_cast<std::size_t>(r) * bstride - k;  // b[a]: column a
    // Columns k .. M - 1, then past the seam M .. M + k (tables one turn back).
    double y = k_.row_scan(D + k, c.rc + k, c.s + k, b + k, M - k, kInf);
    y += c.s[M];
    k_.row_scan(D + M, c.rc, c.s, b + M, k + 1, y);
  }
  int a = k + M;
  for (int r = N_; r > 0; --r) {
    const std::uint8_t* b = bp + static_cast<std::size_t>(r) * bstride - k;
    while (a > k && b[a]) --a;
    right[r - 1] = a;
  }
  return D[k + M];
}

double Grid::tabulate_and_sweep(int k, int* right) {
  const std::size_t M = static_cast<std::size_t>(M_), N = static_cast<std::size_t>(N_);
  ws_.S.resize((N + 1) * (M + 1));
  ws_.R.resize(N * M);
  ws_.bp.resize((N + 1) * (2 * M + 1));
  double row_max = 0, arc_max = 0;
  const double c = sweep_from(k, right, [&](int r) {
    double* rc = r > 0 ? row_costs(r - 1) : nullptr;
    row_max = std::max(row_max, cost_row(r, row_sums(r), rc));
    if (rc) arc_max += k_.max_abs(rc, M_);
    return Row{row_sums(r), rc};
  });
  magnitude_ = row_max + arc_max;
  return c;
}

double Grid::stream_sweep(int k, int* right) {
  const std::size_t M = static_cast<std::size_t>(M_), N = static_cast<std::size_t>(N_);
  ws_.S.resize(M + 1);
  ws_.R.resize(M);
  ws_.bp.resize((N + 1) * (M + 1));
  return sweep_from(k, right, [&](int r) {
    double* rc = r > 0 ? ws_.R.data() : nullptr;
    cost_row(r, ws_.S.data(), rc);
    return Row{ws_.S.data(), rc};
  });
}

double Grid::sweep(int klo, int khi, Vertex src, double d0, Vertex dst, bool open_end, Path lo, Path hi, int* right) {
  const int M = M_;
  const std::size_t bstride = 2 * static_cast<std::size_t>(M) + 1;
  auto first = [&](int r) { return lo.right ? std::max(klo, lo.left(r)) : klo; };
  auto last = [&](int r) {
    return r == dst.r && !open_end ? dst.a : hi.right ? std::min(khi + M, hi.right[r]) : khi + M;
  };
  double* D = ws_.D.data();
  std::fill(D + src.a, D + last(dst.r) + 1, kInf);
  {
    std::uint8_t* bp = &ws_.bp[static_cast<std::size_t>(src.r) * bstride];
    const double base = d0 - S(src.r, src.a);
    D[src.a] = d0;
    for (int a = src.a + 1, e = last(src.r); a <= e; ++a) {
      D[a] = base + S(src.r, a);
      bp[a] = 1;
    }
  }
  for (int r = src.r + 1; r <= dst.r; ++r) {
    const double* s = row_sums(r);
    const double* rc = row_costs(r - 1);
    std::uint8_t* bp = &ws_.bp[static_cast<std::size_t>(r) * bstride];
    // y is D minus the running sum: one min per cell on the critical path.
    double y = kInf;
    int a = first(r);
    const int e = last(r);
    const int seam = std::min(e, M - 1);
    if (a <= seam) y = k_.row_scan(D + a, rc + a, s + a, bp + a, seam - a + 1, y), a = seam + 1;
    if (a <= e) {  // past the seam: the same tables, one turn back
      y += s[M];
      k_.row_scan(D + a, rc + a - M, s + a - M, bp + a, e - a + 1, y);
    }
  }
  int a = dst.a;
  double result = D[dst.a];
  if (open_end) {
    result = kInf;
    for (int b = std::max(first(dst.r), klo + M), e = last(dst.r); b <= e; ++b) {
      const double v = D[b] - S(dst.r, b);
      if (v < result) result = v, a = b;
    }
    result += S(dst.r, M);
    right[dst.r] = a;
  }
  for (int r = dst.r; r > src.r; --r) {
    const std::uint8_t* bp = &ws_.bp[static_cast<std::size_t>(r) * bstride];
    const int l = first(r);
    while (a > l && bp[a]) --a;
    right[r - 1] = a;
  }
  return result;
}

void Grid::path_costs(Path p, double* C) {
  double c = -S(0, p.start);
  for (int r = 0; r <= N_; ++r) {
    if (r > 0) c += row_costs(r - 1)[wrap(p.right[r - 1])] - S(r, p.right[r - 1]);
    c += S(r, p.right[r]);
    C[r] = c;
  }
}

std::vector<Triangle> Grid::triangles(int k, const int* right) const {
  const std::size_t m = transposed_ ? y_.size() : x_.size();
  const std::size_t n = transposed_ ? x_.size() : y_.size();
  std::vector<Triangle> out;
  out.reserve(m + n);
  auto emit = [&](std::size_t i, std::size_t j, bool along_p) {
    const auto P = [&](std::size_t t) { return static_cast<std::uint32_t>(t % m); };
    const auto Q = [&](std::size_t t) { return static_cast<std::uint32_t>(m + t % n); };
    Triangle t = along_p ? Triangle{P(i), P(i + 1), Q(j)} : Triangle{P(i), Q(j + 1), Q(j)};
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) out.push_back(t);
  };
  auto arc = [&](int a, int r, bool along_x) {
    const std::size_t xi = static_cast<std::size_t>(a);
    const std::size_t yi = static_cast<std::size_t>(r) + shift_;
    if (!transposed_) emit(xi, yi, along_x);
    else emit(yi, xi, !along_x);
  };
  int a = k;
  for (int r = 0; r <= N_; ++r) {
    for (; a < right[r]; ++a) arc(a, r, true);
    if (r < N_) arc(a, r, false);
  }
  const auto first = std::find_if(out.begin(), out.end(), [&](const Triangle& t) {
    return m >= 2 ? t[0] == 0 && t[1] == 1 : t[2] == m;
  });
  if (first != out.end()) std::rotate(out.begin(), first, out.end());
  return out;
}

// Bounds (Area): lower bounds on the arcs, an upper bound on a start's best path, and the
// pruned search that uses them.

double Grid::area_bounds(Vec3 u, bool& apart) {
  const int M = M_, N = N_;
  double xlo = kInf, xhi = -kInf, ylo = kInf, yhi = -kInf;
  Vec3 blo{kInf, kInf, kInf}, bhi{-kInf, -kInf, -kInf}, clo = blo, chi = bhi;
  for (Vec3 x : x_) {
    const double z = dot(u, x);
    xlo = std::min(xlo, z), xhi = std::max(xhi, z);
    blo = {std::min(blo.x, x.x), std::min(blo.y, x.y), std::min(blo.z, x.z)};
    bhi = {std::max(bhi.x, x.x), std::max(bhi.y, x.y), std::max(bhi.z, x.z)};
  }
  for (Vec3 y : y_) {
    const double z = dot(u, y);
    ylo = std::min(ylo, z), yhi = std::max(yhi, z);
    clo = {std::min(clo.x, y.x), std::min(clo.y, y.y), std::min(clo.z, y.z)};
    chi = {std::max(chi.x, y.x), std::max(chi.y, y.y), std::max(chi.z, y.z)};
  }
  // Apart along u: which side Y is on; else no bound from the gap (0).
  const double sign = ylo > xhi ? 1 : xlo > yhi ? -1 : 0;
  apart = sign != 0;
  const Vec3 span{std::max(chi.x - blo.x, bhi.x - clo.x), std::max(chi.y - blo.y, bhi.y - clo.y),
                  std::max(chi.z - blo.z, bhi.z - clo.z)};
  const double dmax = norm(span) * (1 + 1e-9);
  const double yend = sign > 0 ? ylo : yhi, xend = sign > 0 ? xhi : xlo;
  constexpr double shrink = 1 - 1e-9;
  double px = 0, py = 0;
  ws_.lbx.resize(static_cast<std::size_t>(M));
  ws_.lby.resize(static_cast<std::size_t>(N));
  ws_.lenx.resize(static_cast<std::size_t>(M));
  ws_.leny.resize(static_cast<std::size_t>(N));
  for (int t = 0; t < M; ++t) {
    const Vec3 x0 = x_[static_cast<std::size_t>(t)], e = x_[static_cast<std::size_t>((t + 1) % M)] - x0;
    const double gap = sign * (yend - dot(u, x0)), len = norm(e);
    px += len;
    ws_.lenx[static_cast<std::size_t>(t)] = len;
    ws_.lbx[static_cast<std::size_t>(t)] = std::max(0.0, 0.5 * shrink * (len * gap - std::abs(dot(u, e)) * dmax));
  }
  for (int j = 0; j < N; ++j) {
    const Vec3 y0 = y_[static_cast<std::size_t>(j)], f = y_[static_cast<std::size_t>((j + 1) % N)] - y0;
    const double gap = sign * (dot(u, y0) - xend), len = norm(f);
    py += len;
    ws_.leny[static_cast<std::size_t>(j)] = len;
    ws_.lby[static_cast<std::size_t>(j)] = std::max(0.0, 0.5 * shrink * (len * gap - std::abs(dot(u, f)) * dmax));
  }
  return 0.5 * dmax * (2 * px + py);
}

std::vector<double> Grid::seam_potential(int klo, int khi, int wlo, int wn) {
  std::vector<double> row(static_cast<std::size_t>(wn)), phi(static_cast<std::size_t>(khi - klo + 1));
  const double* b = ws_.soa.data();
  for (int c = 0; c < wn;) {
    const int t0 = (wlo + c) % M_, n = std::min(wn - c, M_ - t0);
    k_.area(b, M_, t0, n, Y(0), {}, {}, row.data() + c, nullptr);
    c += n;
  }
  phi[0] = 0;
  for (int a = klo; a < khi; ++a) {
    const double step = a >= wlo && a < wlo + wn ? row[static_cast<std::size_t>(a - wlo)]
                                                 : ws_.lbx[static_cast<std::size_t>(a % M_)];
    phi[static_cast<std::size_t>(a - klo + 1)] = phi[static_cast<std::size_t>(a - klo)] + step;
  }
  return phi;
}

double Grid::path_area(int k, const int* right) const {
  double c = 0;
  int a = k;
  for (int r = 0; r <= N_; ++r) {
    if (r > 0) c += row_arc(a, r);
    for (; a < right[r]; ++a) c += column_arc(a, r);
  }
  return c;
}

double Grid::step_bound(int k) const {
  double c = 0;
  int a = k, r = 0;
  double px = 0, py = 0, lx = 0, ly = 0;
  for (double l : ws_.lenx) px += l;
  for (double l : ws_.leny) py += l;
  // Fractions of each contour walked; by point count when one has no length.
  const bool by_length = px > 0 && py > 0 && std::isfinite(px + py);
  while (a < k + M_ || r < N_) {
    bool along = r == N_;
    if (a < k + M_ && r < N_) {
      const double ex = ws_.lenx[static_cast<std::size_t>(a % M_)];
      const double ey = ws_.leny[(static_cast<std::size_t>(r) + shift_) % static_cast<std::size_t>(N_)];
      const double fx = by_length ? lx / px : double(a - k) / M_, fy = by_length ? ly / py : double(r) / N_;
      const double nx = by_length ? (lx + ex) / px : double(a + 1 - k) / M_;
      const double ny = by_length ? (ly + ey) / py : double(r + 1) / N_;
      along = nx - fy <= ny - fx;
      if (along) lx += ex;
      else ly += ey;
    }
    if (along) c += column_arc(a, r), ++a;
    else c += row_arc(a, r + 1), ++r;
  }
  return c * (1 + 1e-9 + 4.0 * (M_ + N_) * std::numeric_limits<double>::epsilon());
}

double Grid::pruned_search(const Region& rg, double limit, int* right, int* start) {
  const int M = M_, N = N_, klo = rg.klo, khi = rg.khi;
  const int W = khi - klo + M + 1;  // columns klo .. khi + M, at index c - klo
  const std::size_t w = static_cast<std::size_t>(W);
  ws_.hp.resize(w + 1);
  ws_.hr.resize(static_cast<std::size_t>(N) + 1);
  ws_.cc.resize(w);
  ws_.rc.resize(w);
  ws_.row_first.resize(static_cast<std::size_t>(N) + 1);
  ws_.row_at.resize(static_cast<std::size_t>(N) + 1);
  ws_.D.resize(std::max(ws_.D.size(), w));
  double* hp = ws_.hp.data();  // lower bounds summed from klo: hp[c - klo]
  double* hr = ws_.hr.data();
  // Indexed by column less klo; bp rows by column less the row's first.
  double* D = ws_.D.data();
  double* cc = ws_.cc.data();
  double* rc = ws_.rc.data();
  const double* lbx = ws_.lbx.data();
  hp[0] = 0;
  for (int i = 0; i + 1 < W; ++i) hp[i + 1] = hp[i] + lbx[(klo + i) % M];
  hr[N] = 0;
  for (int r = N - 1; r >= 0; --r)
    hr[r] = hr[r + 1] + ws_.lby[(static_cast<std::size_t>(r) + shift_) % static_cast<std::size_t>(N)];
  double fmin = kInf;
  for (int b = klo; b <= khi; ++b) fmin = std::min(fmin, hp[b + M - klo] - rg.phi[b - klo]);
  // h(c, r) = hr[r] + fmin - hp[c - klo]
  auto live = [&](double g, int c, double h) { return g + (h - hp[c - klo]) <= limit; };
  auto lo_bound = [&](int r) { return rg.lo.right ? std::max(klo, rg.lo.left(r)) : klo; };
  auto hi_bound = [&](int r) { return rg.hi.right ? std::min(khi + M, rg.hi.right[r]) : khi + M; };
  const double* b = ws_.soa.data();
  // Costs of columns [c0, c1) in row r: cc[c - klo] the arcs along the row,
  // and with `rows` rc[c - klo] the arcs into row r from below.
  auto costs = [&](int r, int c0, int c1, bool rows) {
    const Vec3 y = Y(r);
    Vec3 f, g;
    if (rows) {
      const Vec3 y0 = Y(r - 1);
      f = y - y0, g = cross(y0, y);
    }
    while (c0 < c1) {
      const int t0 = c0 % M, n = std::min(c1 - c0, M - t0);
      k_.area(b, M, t0, n, y, f, g, cc + (c0 - klo), rows ? rc + (c0 - klo) : nullptr);
      c0 += n;
    }
  };
  constexpr int kChunk = 16;
  std::vector<std::uint8_t>& bp = ws_.pbp;  // 1: reached along the row
  bp.clear();
  int lo = 0, hi = -1;  // the live run of the row before
  for (int r = 0; r <= N; ++r) {
    const double h = hr[r] + fmin;
    const int first = r == 0 ? klo : std::max(lo, lo_bound(r)), last = hi_bound(r);
    const int below_end = r == 0 ? std::min(khi, last) : std::min(hi, last);
    if (first > below_end) return kInf;
    const std::size_t at = bp.size();
    ws_.row_at[static_cast<std::size_t>(r)] = at;
    bp.resize(at + static_cast<std::size_t>(last - first + 1));
    std::uint8_t* rb = bp.data() + at;
    int have = std::min(last, below_end + 1);
    costs(r, first, have, r > 0);
    if (r > 0 && below_end >= have) costs(r, have, below_end + 1, true), have = below_end + 1;
    double cur = kInf;
    int c = first;
    for (; c <= below_end; ++c) {
      const double entry = r == 0 ? rg.phi[c - klo] : D[c - klo] + rc[c - klo];
      const double left = c > first ? cur + cc[c - 1 - klo] : kInf;
      const bool from_left = left < entry;
      cur = from_left ? left : entry;
      D[c - klo] = cur;
      rb[c - first] = from_left;
    }
    for (; c <= last; ++c) {  // along the row past the last entry from below
      if (c - 1 >= have) {
        const int e = std::min(last, have + kChunk);
        costs(r, have, e, false), have = e;
      }
      const double v = cur + cc[c - 1 - klo];
      if (!live(v, c, h)) break;
      cur = v;
      D[c - klo] = v;
      rb[c - first] = 1;
    }
    const int end = c - 1;
    ws_.row_first[static_cast<std::size_t>(r)] = first;
    bp.resize(at + static_cast<std::size_t>(end - first + 1));
    lo = first, hi = end;
    while (lo <= hi && !live(D[lo - klo], lo, h)) ++lo;
    while (hi >= lo && !live(D[hi - klo], hi, h)) --hi;
    if (lo > hi) return kInf;
  }
  double best = kInf;
  int c = 0;
  for (int e = std::max(lo, klo + M), stop = std::min(hi, khi + M); e <= stop; ++e) {
    const double v = D[e - klo] - rg.phi[e - M - klo];
    if (v < best) best = v, c = e;
  }
  if (!(best < kInf)) return kInf;
  right[N] = c;
  for (int r = N; r >= 0; --r) {
    const int first = ws_.row_first[static_cast<std::size_t>(r)];
    const std::uint8_t* rb = bp.data() + ws_.row_at[static_cast<std::size_t>(r)];
    while (c > first && rb[c - first]) --c;
    if (r > 0) right[r - 1] = c;
  }
  *start = c;
  return best;
}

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
