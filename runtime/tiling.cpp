// Tiling search on the toroidal graph. The torus is cut open along the
// smaller contour X (M points) into a grid doubled in that direction:
// columns a in [0, 2M), rows r in [0, N] over the other contour Y. A tiling is
// a monotone path from (k, 0) to (k + M, N) for some start k < M. Exact runs
// Fuchs-Kedem-Uselton: optimal paths for different starts can be chosen not
// to cross, so the path for the middle start of (lo, hi) is searched only
// between the paths of lo and hi, and each level of the recursion costs O(MN).
#include "runtime/tiling.hpp"

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <limits>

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
};

Frame make_frame(std::span<const Vec3> P, std::span<const Vec3> Q, bool normalize) {
  Frame f{{P.begin(), P.end()}, {Q.begin(), Q.end()}, {}};
  if (normalize) {
    const Vec3 cp = centroid(P), cq = centroid(Q);
    const double sp = mean_radius(P, cp), sq = mean_radius(Q, cq);
    Vec3 axis = normalized(area_vector(P) + area_vector(Q));
    if (norm(axis) == 0) axis = normalized(cq - cp);
    if (norm(axis) == 0) axis = {0, 0, 1};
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

double area(Vec3 a, Vec3 b, Vec3 c) { return 0.5 * norm(cross(b - a, c - a)); }
// Signed volume of the tetrahedron (o, a, b, c): positive when a, b, c turn
// counter-clockwise seen from outside, o inside.
double volume(Vec3 o, Vec3 a, Vec3 b, Vec3 c) { return dot(a - o, cross(b - o, c - o)) / 6.0; }

// One search: the grid, its arc costs and the DP buffers. Arc costs are
// tabulated once (each is read about log M times by Exact), doubled along
// the columns so no band ever wraps; column index is shifted by one so the
// cell left of column 0 exists.
class Grid {
 public:
  // X runs along the columns (doubled), Y along the rows, starting at Y
  // index `shift`. `transposed`: X is Q (so the arcs' triangles swap roles).
  Grid(const Frame& f, TilingMetric metric, bool transposed, std::size_t shift)
      : x_(transposed ? f.q : f.p),
        y_(transposed ? f.p : f.q),
        M_(static_cast<int>(x_.size())),
        N_(static_cast<int>(y_.size())),
        W_(2 * M_ + 2),
        transposed_(transposed),
        shift_(shift) {
    col_.assign(static_cast<std::size_t>(N_ + 1) * W_, 0.0);
    row_.assign(static_cast<std::size_t>(N_) * W_, 0.0);
    const double sgn = transposed ? -1.0 : 1.0;
    const Vec3 o = f.reference;
    for (int r = 0; r <= N_; ++r) {
      const Vec3 y0 = Y(r), y1 = Y(r + 1);
      double* col = &col_[static_cast<std::size_t>(r) * W_ + 1];
      double* row = r < N_ ? &row_[static_cast<std::size_t>(r) * W_ + 1] : nullptr;
      for (int a = 0; a < M_; ++a) {
        const Vec3 x0 = x_[a], x1 = x_[(a + 1) % M_];
        switch (metric) {
          case TilingMetric::Area:
            col[a] = area(x0, x1, y0);
            if (row) row[a] = area(x0, y0, y1);
            break;
          case TilingMetric::SpanLength:
            col[a] = norm(x1 - y0);
            if (row) row[a] = norm(x0 - y1);
            break;
          case TilingMetric::Volume:
            col[a] = -sgn * volume(o, x0, x1, y0);
            if (row) row[a] = -sgn * volume(o, x0, y1, y0);
            break;
        }
      }
      std::copy(col, col + M_, col + M_);
      if (row) {
        std::copy(row, row + M_, row + M_);
        row[2 * M_] = row[0];
      }
    }
    D_.assign(W_, kInf);
    bp_.assign(static_cast<std::size_t>(N_ + 1) * W_, 0);
  }

  int M() const { return M_; }
  int N() const { return N_; }

  // Shortest path from (k, 0) to (k + M, N) through cells with
  // lo[r] <= a <= hi[r] in row r (both nondecreasing, lo[0] == k,
  // hi[N] == k + M, lo[r] <= hi[r - 1]). Writes the path's last column in
  // each row to right[0..N]. O(sum of band widths).
  double shortest(int k, const int* lo, const int* hi, int* right) {
    double* D = D_.data() + 1;
    std::fill(D + k, D + k + M_ + 1, kInf);
    std::uint8_t* bp0 = bp_.data() + 1;
    {
      const double* col = &col_[1];
      double x = 0;
      D[k] = 0;
      for (int a = k + 1; a <= hi[0]; ++a) {
        x += col[a - 1];
        D[a] = x;
        bp0[a] = 1;
      }
    }
    for (int r = 1; r <= N_; ++r) {
      const double* col = &col_[static_cast<std::size_t>(r) * W_ + 1];
      const double* row = &row_[static_cast<std::size_t>(r - 1) * W_ + 1];
      std::uint8_t* bp = bp0 + static_cast<std::size_t>(r) * W_;
      double x = kInf;
      const int e = hi[r];
      for (int a = lo[r]; a <= e; ++a) {
        const double v = D[a] + row[a];
        const double h = x + col[a - 1];
        const bool left = h < v;
        x = left ? h : v;
        D[a] = x;
        bp[a] = left;
      }
    }
    // Trace back: in each row walk left over horizontal arcs, then go down.
    int a = k + M_;
    right[N_] = a;
    for (int r = N_; r >= 1; --r) {
      const std::uint8_t* bp = bp0 + static_cast<std::size_t>(r) * W_;
      while (a > lo[r] && bp[a]) --a;
      right[r - 1] = a;
    }
    return D[k + M_];
  }

  // The path's triangles in local P/Q indices, in path order.
  std::vector<Triangle> triangles(int k, const int* right) const {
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
    // Column arc at (a, r) advances X; row arc advances Y.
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
    // Canonical start, so the same cycle reads the same from any start.
    const auto first = std::find_if(out.begin(), out.end(), [&](const Triangle& t) {
      return m >= 2 ? t[0] == 0 && t[1] == 1 : t[2] == m;
    });
    if (first != out.end()) std::rotate(out.begin(), first, out.end());
    return out;
  }

 private:
  Vec3 Y(int r) const { return y_[(static_cast<std::size_t>(r) + shift_) % y_.size()]; }

  const std::vector<Vec3>& x_;
  const std::vector<Vec3>& y_;
  int M_, N_, W_;
  bool transposed_;
  std::size_t shift_;
  std::vector<double> col_;  // (N + 1) rows: cost of arc (a, r) -> (a + 1, r)
  std::vector<double> row_;  // N rows: cost of arc (a, r) -> (a, r + 1)
  std::vector<double> D_;
  std::vector<std::uint8_t> bp_;  // 1: reached from the left, 0: from below
};

// Fuchs-Kedem-Uselton over starts 0..M-1.
class Exact {
 public:
  explicit Exact(Grid& g) : g_(g), M_(g.M()), N_(g.N()) {
    const std::size_t rows = static_cast<std::size_t>(N_) + 1;
    int depth = 2;
    while ((1 << (depth - 2)) < M_) ++depth;
    paths_.assign(static_cast<std::size_t>(depth + 1) * rows, 0);
    lo_.resize(rows);
    hi_.resize(rows);
    best_right_.resize(rows);
  }

  double run() {
    const std::size_t rows = static_cast<std::size_t>(N_) + 1;
    int* p0 = &paths_[0];
    int* pM = &paths_[rows];
    for (int r = 0; r <= N_; ++r) {
      lo_[r] = 0;
      hi_[r] = M_;
    }
    consider(0, g_.shortest(0, lo_.data(), hi_.data(), p0), p0);
    for (int r = 0; r <= N_; ++r) pM[r] = p0[r] + M_;
    solve(0, p0, M_, pM, 2);
    return best_cost_;
  }

  int best_start() const { return best_k_; }
  const int* best_right() const { return best_right_.data(); }

 private:
  // Starts strictly between lo and hi, given their paths.
  void solve(int lo, const int* plo, int hi, const int* phi, int depth) {
    if (hi - lo < 2) return;
    const int k = lo + (hi - lo) / 2;
    int* pk = &paths_[static_cast<std::size_t>(depth) * (N_ + 1)];
    for (int r = 0; r <= N_; ++r) {
      const int left_lo = r == 0 ? lo : plo[r - 1];
      lo_[r] = std::max(left_lo, k);
      hi_[r] = std::min(phi[r], k + M_);
    }
    consider(k, g_.shortest(k, lo_.data(), hi_.data(), pk), pk);
    solve(lo, plo, k, pk, depth + 1);
    solve(k, pk, hi, phi, depth + 1);
  }

  void consider(int k, double cost, const int* right) {
    if (cost < best_cost_ || (cost == best_cost_ && k < best_k_)) {
      best_cost_ = cost;
      best_k_ = k;
      std::copy(right, right + N_ + 1, best_right_.begin());
    }
  }

  Grid& g_;
  int M_, N_;
  std::vector<int> paths_;  // one path per recursion depth
  std::vector<int> lo_, hi_, best_right_;
  double best_cost_ = kInf;
  int best_k_ = 0;
};

}  // namespace

Tiling tile_contours(std::span<const Vec3> P, std::span<const Vec3> Q, const TilingOptions& options) {
  Tiling out;
  if (P.empty() || Q.empty()) return out;
  const Frame f = make_frame(P, Q, options.normalize);
  const bool transposed = Q.size() < P.size();

  if (options.search == TilingSearch::Exact) {
    Grid g(f, options.metric, transposed, 0);
    Exact e(g);
    out.cost = e.run();
    out.triangles = g.triangles(e.best_start(), e.best_right());
    return out;
  }

  // FixedStart: the closest pair of points in the normalised frame.
  std::size_t bi = 0, bj = 0;
  double bd = kInf;
  for (std::size_t i = 0; i < f.p.size(); ++i)
    for (std::size_t j = 0; j < f.q.size(); ++j) {
      const Vec3 d = f.p[i] - f.q[j];
      const double d2 = dot(d, d);
      if (d2 < bd) {
        bd = d2;
        bi = i;
        bj = j;
      }
    }
  const std::size_t start_x = transposed ? bj : bi;
  const std::size_t shift = transposed ? bi : bj;
  Grid g(f, options.metric, transposed, shift);
  const int k = static_cast<int>(start_x);
  std::vector<int> lo(static_cast<std::size_t>(g.N()) + 1, k), hi(lo.size(), k + g.M()), right(lo.size());
  out.cost = g.shortest(k, lo.data(), hi.data(), right.data());
  out.triangles = g.triangles(k, right.data());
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
