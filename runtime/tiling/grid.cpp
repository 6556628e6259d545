// Grid (runtime/tiling/grid.hpp): the pair's costing frame, each metric's
// arc costs, and the sweeps of the DP. Compiled with -ffp-contract=off like
// the kernels (CMakeLists.txt), so every instruction set agrees bitwise.
#include "runtime/tiling/grid.hpp"

#include <algorithm>
#include <cmath>

namespace sdl::detail {
namespace {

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

}  // namespace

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

}  // namespace sdl::detail
