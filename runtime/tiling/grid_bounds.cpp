// Grid's bounds (runtime/tiling/grid.hpp) for the Area metric: lower bounds
// on every arc, an upper bound on a start's best path, and the pruned search
// that visits only what they cannot rule out. Compiled with -ffp-contract=off
// (CMakeLists.txt).
#include <algorithm>
#include <cmath>
#include <limits>

#include "runtime/tiling/grid.hpp"

namespace sdl::detail {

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

}  // namespace sdl::detail
