// Tiling search on the toroidal graph. The torus is cut open along the
// smaller contour X (M points) into a grid doubled in that direction:
// columns a in [0, 2M), rows r in [0, N] over the other contour Y. A tiling is
// a monotone path from (k, 0) to (k + M, N) for some start k < M. Exact runs
// Fuchs-Kedem-Uselton: optimal paths for different starts can be chosen not
// to cross, so the path for the middle start of (lo, hi) is searched only
// between the paths of lo and hi, and each level of the recursion costs O(MN).
#include "runtime/tiling.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define SDL_TILING_AVX2 1
#endif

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

// Square roots in place. SSE2 by hand: std::sqrt does not vectorise while it
// may set errno.
void sqrt_in_place(double* v, int n) {
  int i = 0;
#if defined(__SSE2__)
  for (; i + 2 <= n; i += 2) _mm_storeu_pd(v + i, _mm_sqrt_pd(_mm_loadu_pd(v + i)));
#endif
  for (; i < n; ++i) v[i] = std::sqrt(v[i]);
}

// Area table rows (see Grid::build_area): twice-area squared, quartered,
// then the square root. The arithmetic is written once (always inlined) and
// compiled again for AVX2; no FMA, so both give bitwise the same tables.
[[gnu::always_inline]] inline void area_col_body(const double* b, int M, Vec3 y, double* c) {
  const double *ex = b, *ey = b + M, *ez = b + 2 * M, *cx = b + 3 * M, *cy = b + 4 * M, *cz = b + 5 * M;
  for (int t = 0; t < M; ++t) {
    const double vx = ey[t] * y.z - ez[t] * y.y - cx[t];
    const double vy = ez[t] * y.x - ex[t] * y.z - cy[t];
    const double vz = ex[t] * y.y - ey[t] * y.x - cz[t];
    c[t] = 0.25 * (vx * vx + vy * vy + vz * vz);
  }
}

[[gnu::always_inline]] inline void area_row_body(const double* b, int M, Vec3 f, Vec3 g, double* rc) {
  const double *px = b + 6 * M, *py = b + 7 * M, *pz = b + 8 * M;
  for (int a = 0; a < M; ++a) {
    const double vx = g.x - (py[a] * f.z - pz[a] * f.y);
    const double vy = g.y - (pz[a] * f.x - px[a] * f.z);
    const double vz = g.z - (px[a] * f.y - py[a] * f.x);
    rc[a] = 0.25 * (vx * vx + vy * vy + vz * vz);
  }
}

void area_col_default(const double* b, int M, Vec3 y, double* c) {
  area_col_body(b, M, y, c);
  sqrt_in_place(c, M);
}
void area_row_default(const double* b, int M, Vec3 f, Vec3 g, double* rc) {
  area_row_body(b, M, f, g, rc);
  sqrt_in_place(rc, M);
}

#if SDL_TILING_AVX2
__attribute__((target("avx2"))) void sqrt_in_place_avx2(double* v, int n) {
  int i = 0;
  for (; i + 4 <= n; i += 4) _mm256_storeu_pd(v + i, _mm256_sqrt_pd(_mm256_loadu_pd(v + i)));
  for (; i < n; ++i) v[i] = _mm_cvtsd_f64(_mm_sqrt_sd(_mm_setzero_pd(), _mm_set_sd(v[i])));
}
__attribute__((target("avx2"))) void area_col_avx2(const double* b, int M, Vec3 y, double* c) {
  area_col_body(b, M, y, c);
  sqrt_in_place_avx2(c, M);
}
__attribute__((target("avx2"))) void area_row_avx2(const double* b, int M, Vec3 f, Vec3 g, double* rc) {
  area_row_body(b, M, f, g, rc);
  sqrt_in_place_avx2(rc, M);
}
#endif

struct AreaKernels {
  void (*col)(const double*, int, Vec3, double*);
  void (*row)(const double*, int, Vec3, Vec3, double*);
};

AreaKernels pick_area_kernels() {
#if SDL_TILING_AVX2
  if (__builtin_cpu_supports("avx2")) return {area_col_avx2, area_row_avx2};
#endif
  return {area_col_default, area_row_default};
}

const AreaKernels area_kernels = pick_area_kernels();

// S[0] = 0, S[i + 1] = c[0] + ... + c[i]: four interleaved running sums, so
// the adds do not wait on each other.
void prefix_sum(const double* c, double* S, int n) {
  S[0] = 0;
  const int q = n / 4;
  if (q < 8) {
    for (int i = 0; i < n; ++i) S[i + 1] = S[i] + c[i];
    return;
  }
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  for (int i = 0; i < q; ++i) {
    s0 += c[i];
    S[i + 1] = s0;
    s1 += c[q + i];
    S[q + i + 1] = s1;
    s2 += c[2 * q + i];
    S[2 * q + i + 1] = s2;
    s3 += c[3 * q + i];
    S[3 * q + i + 1] = s3;
  }
  for (int i = 4 * q; i < n; ++i) {
    s3 += c[i];
    S[i + 1] = s3;
  }
  for (int part = 1; part < 4; ++part) {
    const double base = S[part * q];
    const int e = part == 3 ? n : (part + 1) * q;
    for (int i = part * q + 1; i <= e; ++i) S[i] += base;
  }
}

// One row of the DP over columns [a, e]: w = D + rc - s (the cell reached
// from below, minus the running sum), y = prefix minimum of w (from y on
// entry), D = y + s, bp = 1 where the minimum came from the left (y < w).
// Returns y. A prefix-minimum scan: the SIMD versions take the minimum
// inside a register in log steps and carry it between registers, so the
// critical path is one min per register, not per cell. Same operations in the
// same order on every path: bitwise the same results.
double row_scan_scalar(double* D, const double* rc, const double* s, std::uint8_t* bp, int a, int e, double y) {
  for (; a <= e; ++a) {
    const double w = D[a] + rc[a] - s[a];
    const bool left = y < w;
    y = left ? y : w;
    D[a] = y + s[a];
    bp[a] = left;
  }
  return y;
}

#if defined(__SSE2__)
double row_scan_sse2(double* D, const double* rc, const double* s, std::uint8_t* bp, int a, int e, double y) {
  const __m128d inf = _mm_set1_pd(kInf);
  __m128d carry = _mm_set1_pd(y);
  for (; a + 1 <= e; a += 2) {
    const __m128d sv = _mm_loadu_pd(s + a);
    const __m128d w = _mm_sub_pd(_mm_add_pd(_mm_loadu_pd(D + a), _mm_loadu_pd(rc + a)), sv);
    const __m128d p = _mm_min_pd(w, _mm_unpacklo_pd(inf, w));  // [w0, min(w0, w1)]
    const __m128d P = _mm_min_pd(p, carry);
    carry = _mm_min_pd(carry, _mm_unpackhi_pd(p, p));
    const int m = _mm_movemask_pd(_mm_cmplt_pd(P, w));
    bp[a] = static_cast<std::uint8_t>(m & 1);
    bp[a + 1] = static_cast<std::uint8_t>(m >> 1);
    _mm_storeu_pd(D + a, _mm_add_pd(P, sv));
  }
  return row_scan_scalar(D, rc, s, bp, a, e, _mm_cvtsd_f64(carry));
}
#endif

#if SDL_TILING_AVX2
// Byte i of kSpread[m] is bit i of m.
constexpr std::uint32_t spread(unsigned m) {
  return (m & 1u) | (m & 2u) << 7 | (m & 4u) << 14 | (m & 8u) << 21;
}
constexpr std::uint32_t kSpread[16] = {spread(0),  spread(1),  spread(2),  spread(3), spread(4),  spread(5),
                                       spread(6),  spread(7),  spread(8),  spread(9), spread(10), spread(11),
                                       spread(12), spread(13), spread(14), spread(15)};

__attribute__((target("avx2"))) double row_scan_avx2(double* D, const double* rc, const double* s,
                                                     std::uint8_t* bp, int a, int e, double y) {
  const __m256d inf = _mm256_set1_pd(kInf);
  __m256d carry = _mm256_set1_pd(y);
  for (; a + 3 <= e; a += 4) {
    const __m256d sv = _mm256_loadu_pd(s + a);
    const __m256d w = _mm256_sub_pd(_mm256_add_pd(_mm256_loadu_pd(D + a), _mm256_loadu_pd(rc + a)), sv);
    // [w0, w1, w2, w3] -> [w0, min w0..1, min w0..2, min w0..3]
    __m256d p = _mm256_min_pd(w, _mm256_blend_pd(_mm256_permute4x64_pd(w, 0x90), inf, 0x1));
    p = _mm256_min_pd(p, _mm256_blend_pd(_mm256_permute4x64_pd(p, 0x40), inf, 0x3));
    const __m256d P = _mm256_min_pd(p, carry);
    carry = _mm256_min_pd(carry, _mm256_permute4x64_pd(p, 0xFF));
    const std::uint32_t bits = kSpread[_mm256_movemask_pd(_mm256_cmp_pd(P, w, _CMP_LT_OQ))];
    std::memcpy(bp + a, &bits, 4);
    _mm256_storeu_pd(D + a, _mm256_add_pd(P, sv));
  }
  return row_scan_scalar(D, rc, s, bp, a, e, _mm_cvtsd_f64(_mm256_castpd256_pd128(carry)));
}
#endif

using RowScan = double (*)(double*, const double*, const double*, std::uint8_t*, int, int, double);

RowScan pick_row_scan() {
#if SDL_TILING_AVX2
  if (__builtin_cpu_supports("avx2")) return row_scan_avx2;
#endif
#if defined(__SSE2__)
  return row_scan_sse2;
#else
  return row_scan_scalar;
#endif
}

const RowScan row_scan = pick_row_scan();

double max_abs(const double* v, int n) {
  double m = 0;
  for (int i = 0; i < n; ++i) m = std::max(m, std::abs(v[i]));
  return m;
}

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
};

// The grid for one search. Columns a in [0, 2M] walk X (index a mod M), rows
// r in [0, N] walk Y (index (r + shift) mod N). The arc (a, r) -> (a + 1, r)
// costs S_r(a + 1) - S_r(a), the arc (a, r) -> (a, r + 1) costs R_r(a).
// Costs are tabulated once: Exact reads each about log M times.
class Grid {
 public:
  // `transposed`: X is Q, so each arc's triangle has the other orientation.
  Grid(Workspace& ws, const Frame& f, TilingMetric metric, bool transposed, std::size_t shift)
      : ws_(ws),
        x_(transposed ? f.q : f.p),
        y_(transposed ? f.p : f.q),
        M_(static_cast<int>(x_.size())),
        N_(static_cast<int>(y_.size())),
        transposed_(transposed),
        shift_(shift) {
    const std::size_t M = static_cast<std::size_t>(M_), N = static_cast<std::size_t>(N_);
    ws.S.resize((N + 1) * (M + 1));
    ws.R.resize(N * M);
    ws.tmp.resize(M);
    ws.D.resize(2 * M + 1);
    ws.bp.resize((N + 1) * (2 * M + 1));
    switch (metric) {
      case TilingMetric::Area: build_area(); break;
      case TilingMetric::SpanLength: build_span(); break;
      case TilingMetric::Volume: build_volume(f.reference, transposed ? -1.0 : 1.0); break;
    }
  }

  int M() const { return M_; }
  int N() const { return N_; }

  // A monotone path: its start column and its last column in each row.
  struct Path {
    int start = 0;
    const int* right = nullptr;  // null: no bound
    int left(int r) const { return r == 0 ? start : right[r - 1]; }
  };
  struct Vertex {
    int a = 0, r = 0;
  };

  // Shortest path from src (reached at cost d0) to dst among the paths with a
  // start in [klo, khi] weakly right of `lo` and left of `hi`. Writes the
  // path's last column of rows src.r .. dst.r - 1 to right[]. With `open_end`
  // the path may end anywhere in row dst.r (a column in [klo + M, khi + M]):
  // returns the minimum of D - S(dst.r, .) + S(dst.r, M) there and writes the
  // chosen end column to right[dst.r]. O(cells in the band).
  double sweep(int klo, int khi, Vertex src, double d0, Vertex dst, bool open_end, Path lo, Path hi, int* right) {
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
      if (a <= seam) y = row_scan(D, rc, s, bp, a, seam, y), a = seam + 1;
      if (a <= e) {  // past the seam: the same tables, one turn back
        y += s[M];
        // Shifted views: D and bp from column M, costs from column 0.
        row_scan(D + M, rc, s, bp + M, a - M, e - M, y);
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

  double sweep(int k, Vertex src, double d0, Vertex dst, Path lo, Path hi, int* right) {
    return sweep(k, k, src, d0, dst, false, lo, hi, right);
  }

  // C[r] = cost of the path from its start to (right[r], r). O(N).
  void path_costs(Path p, double* C) {
    double c = -S(0, p.start);
    for (int r = 0; r <= N_; ++r) {
      if (r > 0) c += row_costs(r - 1)[wrap(p.right[r - 1])] - S(r, p.right[r - 1]);
      c += S(r, p.right[r]);
      C[r] = c;
    }
  }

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
  void build_area() {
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
    double* c = ws_.tmp.data();
    double row_max = 0, arc_max = 0;
    for (int r = 0; r <= N_; ++r) {
      const Vec3 y = Y(r);
      area_kernels.col(b, M, y, c);
      prefix_sum(c, row_sums(r), M);
      row_max = std::max(row_max, row_sums(r)[M]);
      if (r == N_) break;
      const Vec3 y1 = Y(r + 1), f = y1 - y, g = cross(y, y1);
      double* rc = row_costs(r);
      area_kernels.row(b, M, f, g, rc);
      arc_max += max_abs(rc, M);
    }
    magnitude_ = row_max + arc_max;
  }

  // Span length: an arc costs the span it ends on, |X_a - Y_r|; one row of
  // distances serves the column arcs of row r and the row arcs into it.
  void build_span() {
    const int M = M_;
    double* b = soa(3);
    double *px = b, *py = b + M, *pz = b + 2 * M;
    for (int t = 0; t < M; ++t) px[t] = x_[t].x, py[t] = x_[t].y, pz[t] = x_[t].z;
    double row_max = 0, arc_max = 0;
    for (int r = 0; r <= N_; ++r) {
      const Vec3 y = Y(r);
      double* d = r == 0 ? ws_.tmp.data() : row_costs(r - 1);
      for (int a = 0; a < M; ++a) {
        const double dx = px[a] - y.x, dy = py[a] - y.y, dz = pz[a] - y.z;
        d[a] = dx * dx + dy * dy + dz * dz;
      }
      sqrt_in_place(d, M);
      double* s = row_sums(r);
      s[0] = 0;
      for (int t = 0; t + 1 < M; ++t) s[t + 1] = d[t + 1];
      s[M] = d[0];
      prefix_sum(s + 1, s, M);  // in place: reads s[i + 1] before writing it
      row_max = std::max(row_max, s[M]);
      if (r > 0) arc_max += max_abs(d, M);
    }
    magnitude_ = row_max + arc_max;
  }

  // Volume: minus the signed volume with the reference point o, a linear
  // function of the third vertex once the other two are fixed.
  void build_volume(Vec3 o, double sign) {
    const int M = M_;
    const double w = -sign / 6.0;
    double* b = soa(6);
    double *hx = b, *hy = b + M, *hz = b + 2 * M, *px = b + 3 * M, *py = b + 4 * M, *pz = b + 5 * M;
    for (int t = 0; t < M; ++t) {
      const Vec3 x0 = x_[t] - o, h = cross(x0, x_[(t + 1) % M] - o);
      hx[t] = w * h.x, hy[t] = w * h.y, hz[t] = w * h.z;
      px[t] = w * x0.x, py[t] = w * x0.y, pz[t] = w * x0.z;
    }
    double* c = ws_.tmp.data();
    double row_max = 0, arc_max = 0;
    for (int r = 0; r <= N_; ++r) {
      const Vec3 y = Y(r) - o;
      double abs_sum = 0;
      for (int t = 0; t < M; ++t) {
        c[t] = hx[t] * y.x + hy[t] * y.y + hz[t] * y.z;
        abs_sum += std::abs(c[t]);
      }
      row_max = std::max(row_max, abs_sum);
      prefix_sum(c, row_sums(r), M);
      if (r == N_) break;
      const Vec3 kk = cross(Y(r + 1) - o, y);
      double* rc = row_costs(r);
      for (int a = 0; a < M; ++a) rc[a] = px[a] * kk.x + py[a] * kk.y + pz[a] * kk.z;
      arc_max += max_abs(rc, M);
    }
    magnitude_ = row_max + arc_max;
  }

  Workspace& ws_;
  const std::vector<Vec3>& x_;
  const std::vector<Vec3>& y_;
  int M_, N_;
  bool transposed_;
  std::size_t shift_;
  double magnitude_ = 0;
};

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
    // Rounding: every figure compared is a sum along a path of at most
    // 2M + N arcs, each step a few operations on values within 4x magnitude.
    margin_ = 32.0 * (2.0 * M_ + N_ + 2) * std::numeric_limits<double>::epsilon() * g.magnitude();
  }

  double run() {
    int* p0 = path(0);
    int* pM = path(1);
    const Grid::Path none;
    p0[N_] = M_;
    consider(0, g_.sweep(0, {0, 0}, 0, {M_, N_}, none, none, p0), p0);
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

  if (options.search == TilingSearch::Exact) {
    Grid g(ws, f, options.metric, transposed, 0);
    Exact e(ws, g, options.bound);
    out.cost = e.run();
    out.triangles = g.triangles(e.best_start(), e.best_right());
    return out;
  }

  // FixedStart: the closest pair of points in the costing frame.
  std::size_t bi = 0, bj = 0;
  double bd = kInf;
  for (std::size_t i = 0; i < f.p.size(); ++i) {
    const Vec3 p = f.p[i];
    for (std::size_t j = 0; j < f.q.size(); ++j) {
      const Vec3 d = p - f.q[j];
      const double d2 = dot(d, d);
      if (d2 < bd) {
        bd = d2;
        bi = i;
        bj = j;
      }
    }
  }
  const std::size_t start_x = transposed ? bj : bi;
  const std::size_t shift = transposed ? bi : bj;
  Grid g(ws, f, options.metric, transposed, shift);
  const int k = static_cast<int>(start_x);
  std::vector<int> right(static_cast<std::size_t>(g.N()) + 1);
  right.back() = k + g.M();
  out.cost = g.sweep(k, {k, 0}, 0, {k + g.M(), g.N()}, {}, {}, right.data());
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
