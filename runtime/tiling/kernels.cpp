// The tiling kernels (runtime/tiling/kernels.hpp), compiled with
// -ffp-contract=off like tiling.cpp (CMakeLists.txt).
#include "runtime/tiling/kernels.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__GNUC__) && defined(__x86_64__)
// GCC 12's AVX-512 intrinsics warn on their own deliberately undefined
// pass-through values (GCC bug 105593).
#if !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#define SDL_TILING_AVX2 1
#endif

namespace sdl::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();


// Every kernel below exists per instruction set: the arithmetic is the same
// operations in the same order on every path and this file is compiled with
// -ffp-contract=off (AVX-512 implies FMA), so all paths give bitwise the same
// results.
#if SDL_TILING_AVX2
#define SDL_AVX2 __attribute__((target("avx2")))
#if defined(__clang__)  // clang's target attribute knows no prefer-vector-width
#define SDL_AVX512 __attribute__((target("avx2,avx512f,avx512dq,avx512vl")))
#else
#define SDL_AVX512 __attribute__((target("avx2,avx512f,avx512dq,avx512vl,prefer-vector-width=512")))
#endif
#endif

// Square roots in place. SSE2 by hand: std::sqrt does not vectorise while it
// may set errno.
void sqrt_in_place(double* v, int n) {
  int i = 0;
#if defined(__SSE2__)
  for (; i + 2 <= n; i += 2) _mm_storeu_pd(v + i, _mm_sqrt_pd(_mm_loadu_pd(v + i)));
#endif
  for (; i < n; ++i) v[i] = std::sqrt(v[i]);
}

// Area costs of one row (see Grid::prepare_area): c[t] for the column arcs at
// Y = y and, with rc, rc[a] for the row arcs (f, g). Twice-area squared,
// quartered, then the square root.
// Columns t0 .. t0 + n - 1 of arrays of `stride` doubles, written to c[0..n).
[[gnu::always_inline]] inline void area_col_body(const double* b, int M, int t0, int n, Vec3 y, double* c) {
  const double *ex = b + t0, *ey = b + M + t0, *ez = b + 2 * M + t0;
  const double *cx = b + 3 * M + t0, *cy = b + 4 * M + t0, *cz = b + 5 * M + t0;
  for (int t = 0; t < n; ++t) {
    const double vx = ey[t] * y.z - ez[t] * y.y - cx[t];
    const double vy = ez[t] * y.x - ex[t] * y.z - cy[t];
    const double vz = ex[t] * y.y - ey[t] * y.x - cz[t];
    c[t] = 0.25 * (vx * vx + vy * vy + vz * vz);
  }
}

[[gnu::always_inline]] inline void area_row_body(const double* b, int M, int t0, int n, Vec3 f, Vec3 g, double* rc) {
  const double *px = b + 6 * M + t0, *py = b + 7 * M + t0, *pz = b + 8 * M + t0;
  for (int a = 0; a < n; ++a) {
    const double vx = g.x - (py[a] * f.z - pz[a] * f.y);
    const double vy = g.y - (pz[a] * f.x - px[a] * f.z);
    const double vz = g.z - (px[a] * f.y - py[a] * f.x);
    rc[a] = 0.25 * (vx * vx + vy * vy + vz * vz);
  }
}

void area_baseline(const double* b, int M, int t0, int n, Vec3 y, Vec3 f, Vec3 g, double* c, double* rc) {
  area_col_body(b, M, t0, n, y, c);
  sqrt_in_place(c, n);
  if (!rc) return;
  area_row_body(b, M, t0, n, f, g, rc);
  sqrt_in_place(rc, n);
}

// Span length: distances from X_a to y.
[[gnu::always_inline]] inline void span_body(const double* b, int M, Vec3 y, double* d) {
  const double *px = b, *py = b + M, *pz = b + 2 * M;
  for (int a = 0; a < M; ++a) {
    const double dx = px[a] - y.x, dy = py[a] - y.y, dz = pz[a] - y.z;
    d[a] = dx * dx + dy * dy + dz * dz;
  }
}

void span_baseline(const double* b, int M, Vec3 y, double* d) {
  span_body(b, M, y, d);
  sqrt_in_place(d, M);
}

double max_abs_baseline(const double* v, int n) {
  double m = 0;
  for (int i = 0; i < n; ++i) m = std::max(m, std::abs(v[i]));
  return m;
}

#if SDL_TILING_AVX2
SDL_AVX2 void sqrt_in_place_avx2(double* v, int n) {
  int i = 0;
  for (; i + 4 <= n; i += 4) _mm256_storeu_pd(v + i, _mm256_sqrt_pd(_mm256_loadu_pd(v + i)));
  for (; i < n; ++i) v[i] = _mm_cvtsd_f64(_mm_sqrt_sd(_mm_setzero_pd(), _mm_set_sd(v[i])));
}
SDL_AVX2 void area_avx2(const double* b, int M, int t0, int n, Vec3 y, Vec3 f, Vec3 g, double* c, double* rc) {
  area_col_body(b, M, t0, n, y, c);
  sqrt_in_place_avx2(c, n);
  if (!rc) return;
  area_row_body(b, M, t0, n, f, g, rc);
  sqrt_in_place_avx2(rc, n);
}
SDL_AVX2 void span_avx2(const double* b, int M, Vec3 y, double* d) {
  span_body(b, M, y, d);
  sqrt_in_place_avx2(d, M);
}
// max(|v|, m) keeps m when v is NaN, as std::max(m, |v|) does; the maximum
// of the lanes is then exact in any order.
SDL_AVX2 double max_abs_avx2(const double* v, int n) {
  const __m256d sign = _mm256_set1_pd(-0.0);
  __m256d m = _mm256_setzero_pd();
  int i = 0;
  for (; i + 4 <= n; i += 4) m = _mm256_max_pd(_mm256_andnot_pd(sign, _mm256_loadu_pd(v + i)), m);
  double l[4];
  _mm256_storeu_pd(l, m);
  double r = std::max(std::max(l[0], l[1]), std::max(l[2], l[3]));
  for (; i < n; ++i) r = std::max(r, std::abs(v[i]));
  return r;
}

// Lanes 0..n-1 of 8 (n < 8 only in a row's last block).
SDL_AVX512 inline __mmask8 lanes(int n) { return n >= 8 ? __mmask8(0xFF) : __mmask8((1u << n) - 1); }

SDL_AVX512 inline __m512d quarter_sqrt(__m512d vx, __m512d vy, __m512d vz) {
  const __m512d s = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(vx, vx), _mm512_mul_pd(vy, vy)), _mm512_mul_pd(vz, vz));
  return _mm512_sqrt_pd(_mm512_mul_pd(_mm512_set1_pd(0.25), s));
}

SDL_AVX512 void area_avx512(const double* b, int M, int t0, int n, Vec3 y, Vec3 f, Vec3 g, double* c, double* rc) {
  const double *ex = b + t0, *ey = b + M + t0, *ez = b + 2 * M + t0;
  const double *cx = b + 3 * M + t0, *cy = b + 4 * M + t0, *cz = b + 5 * M + t0;
  const double *px = b + 6 * M + t0, *py = b + 7 * M + t0, *pz = b + 8 * M + t0;
  const __m512d yx = _mm512_set1_pd(y.x), yy = _mm512_set1_pd(y.y), yz = _mm512_set1_pd(y.z);
  const __m512d fx = _mm512_set1_pd(f.x), fy = _mm512_set1_pd(f.y), fz = _mm512_set1_pd(f.z);
  const __m512d gx = _mm512_set1_pd(g.x), gy = _mm512_set1_pd(g.y), gz = _mm512_set1_pd(g.z);
  for (int t = 0; t < n; t += 8) {
    const __mmask8 k = lanes(n - t);
    const __m512d exv = _mm512_maskz_loadu_pd(k, ex + t), eyv = _mm512_maskz_loadu_pd(k, ey + t);
    const __m512d ezv = _mm512_maskz_loadu_pd(k, ez + t);
    const __m512d vx = _mm512_sub_pd(_mm512_sub_pd(_mm512_mul_pd(eyv, yz), _mm512_mul_pd(ezv, yy)),
                                     _mm512_maskz_loadu_pd(k, cx + t));
    const __m512d vy = _mm512_sub_pd(_mm512_sub_pd(_mm512_mul_pd(ezv, yx), _mm512_mul_pd(exv, yz)),
                                     _mm512_maskz_loadu_pd(k, cy + t));
    const __m512d vz = _mm512_sub_pd(_mm512_sub_pd(_mm512_mul_pd(exv, yy), _mm512_mul_pd(eyv, yx)),
                                     _mm512_maskz_loadu_pd(k, cz + t));
    _mm512_mask_storeu_pd(c + t, k, quarter_sqrt(vx, vy, vz));
    if (rc) {
      const __m512d pxv = _mm512_maskz_loadu_pd(k, px + t), pyv = _mm512_maskz_loadu_pd(k, py + t);
      const __m512d pzv = _mm512_maskz_loadu_pd(k, pz + t);
      const __m512d wx = _mm512_sub_pd(gx, _mm512_sub_pd(_mm512_mul_pd(pyv, fz), _mm512_mul_pd(pzv, fy)));
      const __m512d wy = _mm512_sub_pd(gy, _mm512_sub_pd(_mm512_mul_pd(pzv, fx), _mm512_mul_pd(pxv, fz)));
      const __m512d wz = _mm512_sub_pd(gz, _mm512_sub_pd(_mm512_mul_pd(pxv, fy), _mm512_mul_pd(pyv, fx)));
      _mm512_mask_storeu_pd(rc + t, k, quarter_sqrt(wx, wy, wz));
    }
  }
}

SDL_AVX512 void span_avx512(const double* b, int M, Vec3 y, double* d) {
  const double *px = b, *py = b + M, *pz = b + 2 * M;
  const __m512d yx = _mm512_set1_pd(y.x), yy = _mm512_set1_pd(y.y), yz = _mm512_set1_pd(y.z);
  for (int a = 0; a < M; a += 8) {
    const __mmask8 k = lanes(M - a);
    const __m512d dx = _mm512_sub_pd(_mm512_maskz_loadu_pd(k, px + a), yx);
    const __m512d dy = _mm512_sub_pd(_mm512_maskz_loadu_pd(k, py + a), yy);
    const __m512d dz = _mm512_sub_pd(_mm512_maskz_loadu_pd(k, pz + a), yz);
    const __m512d s = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
    _mm512_mask_storeu_pd(d + a, k, _mm512_sqrt_pd(s));
  }
}

SDL_AVX512 double max_abs_avx512(const double* v, int n) {
  __m512d m = _mm512_setzero_pd();
  for (int i = 0; i < n; i += 8) m = _mm512_max_pd(_mm512_abs_pd(_mm512_maskz_loadu_pd(lanes(n - i), v + i)), m);
  return _mm512_reduce_max_pd(m);
}
#endif

}  // namespace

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

namespace {

// One row of the DP over n cells: w = D + rc - s (the cell reached from
// below, minus the running sum), y = prefix minimum of w (from y on entry),
// D = y + s, bp = 1 where the minimum came from the left (y < w). Returns y.
// A prefix-minimum scan: the SIMD versions take the minimum inside a register
// in log steps and carry it between registers, so the critical path is one
// min per register, not per cell. Minima are exact, so the grouping does not
// change the results.
double row_scan_scalar(double* D, const double* rc, const double* s, std::uint8_t* bp, int n, double y) {
  for (int a = 0; a < n; ++a) {
    const double w = D[a] + rc[a] - s[a];
    const bool left = y < w;
    y = left ? y : w;
    D[a] = y + s[a];
    bp[a] = left;
  }
  return y;
}

#if defined(__SSE2__)
double row_scan_sse2(double* D, const double* rc, const double* s, std::uint8_t* bp, int n, double y) {
  const __m128d inf = _mm_set1_pd(kInf);
  __m128d carry = _mm_set1_pd(y);
  int a = 0;
  for (; a + 2 <= n; a += 2) {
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
  return row_scan_scalar(D + a, rc + a, s + a, bp + a, n - a, _mm_cvtsd_f64(carry));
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

SDL_AVX2 double row_scan_avx2(double* D, const double* rc, const double* s, std::uint8_t* bp, int n, double y) {
  const __m256d inf = _mm256_set1_pd(kInf);
  __m256d carry = _mm256_set1_pd(y);
  int a = 0;
  for (; a + 4 <= n; a += 4) {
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
  return row_scan_scalar(D + a, rc + a, s + a, bp + a, n - a, _mm_cvtsd_f64(_mm256_castpd256_pd128(carry)));
}

// Byte i of kSpread8[m] is bit i of m.
constexpr std::uint64_t spread8(unsigned m) { return spread(m & 15) | std::uint64_t{spread(m >> 4)} << 32; }
constexpr auto kSpread8 = [] {
  std::array<std::uint64_t, 256> t{};
  for (unsigned m = 0; m < 256; ++m) t[m] = spread8(m);
  return t;
}();

// Eight cells a register; the last, partial register masked.
SDL_AVX512 inline __m512d prefix_min8(__m512d w) {
  const __m512d inf = _mm512_set1_pd(kInf);
  const __m512i up1 = _mm512_set_epi64(6, 5, 4, 3, 2, 1, 0, 0), up2 = _mm512_set_epi64(5, 4, 3, 2, 1, 0, 0, 0);
  const __m512i up4 = _mm512_set_epi64(3, 2, 1, 0, 0, 0, 0, 0);
  __m512d p = _mm512_min_pd(w, _mm512_mask_permutexvar_pd(inf, 0xFE, up1, w));
  p = _mm512_min_pd(p, _mm512_mask_permutexvar_pd(inf, 0xFC, up2, p));
  return _mm512_min_pd(p, _mm512_mask_permutexvar_pd(inf, 0xF0, up4, p));
}

SDL_AVX512 double row_scan_avx512(double* D, const double* rc, const double* s, std::uint8_t* bp, int n, double y) {
  __m512d carry = _mm512_set1_pd(y);
  const __m512i last = _mm512_set1_epi64(7);
  int a = 0;
  for (; a + 8 <= n; a += 8) {
    const __m512d sv = _mm512_loadu_pd(s + a);
    const __m512d w = _mm512_sub_pd(_mm512_add_pd(_mm512_loadu_pd(D + a), _mm512_loadu_pd(rc + a)), sv);
    const __m512d p = prefix_min8(w);
    const __m512d P = _mm512_min_pd(p, carry);
    carry = _mm512_min_pd(carry, _mm512_permutexvar_pd(last, p));
    const std::uint64_t bits = kSpread8[_mm512_cmp_pd_mask(P, w, _CMP_LT_OQ)];
    std::memcpy(bp + a, &bits, 8);
    _mm512_storeu_pd(D + a, _mm512_add_pd(P, sv));
  }
  if (a == n) return _mm512_cvtsd_f64(carry);
  const __mmask8 k = lanes(n - a);
  const __m512d sv = _mm512_maskz_loadu_pd(k, s + a);
  const __m512d w = _mm512_sub_pd(_mm512_add_pd(_mm512_maskz_loadu_pd(k, D + a), _mm512_maskz_loadu_pd(k, rc + a)), sv);
  const __m512d P = _mm512_min_pd(prefix_min8(w), carry);
  const std::uint64_t bits = kSpread8[_mm512_cmp_pd_mask(P, w, _CMP_LT_OQ)];
  std::memcpy(bp + a, &bits, static_cast<std::size_t>(n - a));
  _mm512_mask_storeu_pd(D + a, k, _mm512_add_pd(P, sv));
  return _mm512_cvtsd_f64(_mm512_permutexvar_pd(_mm512_set1_epi64(n - a - 1), P));
}
#endif

// The closest pair of points: index i * n + j of the first pair with the
// least squared distance, by i then j. SIMD lanes each keep the first
// minimum of their own pairs (the lowest index), so the least (distance,
// index) over the lanes is the scalar loop's answer.
std::size_t closest_baseline(const Vec3* p, std::size_t m, const double* q, std::size_t n) {
  const double *qx = q, *qy = q + n, *qz = q + 2 * n;
  std::size_t best = 0;
  double bd = kInf;
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = p[i].x - qx[j], dy = p[i].y - qy[j], dz = p[i].z - qz[j];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 < bd) bd = d2, best = i * n + j;
    }
  return best;
}

#if SDL_TILING_AVX2
SDL_AVX2 std::size_t closest_avx2(const Vec3* p, std::size_t m, const double* q, std::size_t n) {
  const double *qx = q, *qy = q + n, *qz = q + 2 * n;
  const std::size_t n4 = n / 4 * 4;
  __m256d bd = _mm256_set1_pd(kInf);
  __m256i bi = _mm256_setzero_si256();
  const __m256i iota = _mm256_set_epi64x(3, 2, 1, 0);
  std::size_t tail = 0;  // the pairs j >= n4: one more "lane"
  double tail_d = kInf;
  for (std::size_t i = 0; i < m; ++i) {
    const __m256d x = _mm256_set1_pd(p[i].x), y = _mm256_set1_pd(p[i].y), z = _mm256_set1_pd(p[i].z);
    for (std::size_t j = 0; j < n4; j += 4) {
      const __m256d dx = _mm256_sub_pd(x, _mm256_loadu_pd(qx + j));
      const __m256d dy = _mm256_sub_pd(y, _mm256_loadu_pd(qy + j));
      const __m256d dz = _mm256_sub_pd(z, _mm256_loadu_pd(qz + j));
      const __m256d d2 =
          _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz));
      const __m256d lt = _mm256_cmp_pd(d2, bd, _CMP_LT_OQ);
      bd = _mm256_blendv_pd(bd, d2, lt);
      const __m256i idx = _mm256_add_epi64(_mm256_set1_epi64x(static_cast<long long>(i * n + j)), iota);
      bi = _mm256_castpd_si256(_mm256_blendv_pd(_mm256_castsi256_pd(bi), _mm256_castsi256_pd(idx), lt));
    }
    for (std::size_t j = n4; j < n; ++j) {
      const double dx = p[i].x - qx[j], dy = p[i].y - qy[j], dz = p[i].z - qz[j];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 < tail_d) tail_d = d2, tail = i * n + j;
    }
  }
  double d[4];
  long long id[4];
  _mm256_storeu_pd(d, bd);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(id), bi);
  std::size_t best = tail;
  double best_d = tail_d;
  for (int l = 0; l < 4; ++l) {
    const std::size_t il = static_cast<std::size_t>(id[l]);
    if (d[l] < best_d || (d[l] == best_d && il < best)) best_d = d[l], best = il;
  }
  return best_d < kInf ? best : 0;
}

// By chunks of 8 consecutive points of Q, skipping a chunk whose bounding
// box is farther than the row's best so far: the box distance takes the same
// roundings, which are monotone, so it never exceeds a point's computed
// distance, and a skipped chunk holds no pair that would have been taken.
// Chunks and lanes are visited in index order, so the first least pair wins.
// q + 3n: room for the boxes, 6 * ceil(n / 8) doubles.
SDL_AVX512 std::size_t closest_avx512(const Vec3* p, std::size_t m, const double* q, std::size_t n) {
  const double *qx = q, *qy = q + n, *qz = q + 2 * n;
  const std::size_t nc = (n + 7) / 8, ng = (nc + 7) / 8;
  double* box = const_cast<double*>(q) + 3 * n;  // lo x, y, z, hi x, y, z: ng * 8 each
  for (std::size_t c = 0; c < ng * 8; ++c) {
    double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};  // empty: never near
    for (std::size_t j = c * 8; j < std::min(n, c * 8 + 8); ++j) {
      const double v[3] = {qx[j], qy[j], qz[j]};
      for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], v[d]), hi[d] = std::max(hi[d], v[d]);
    }
    for (int d = 0; d < 3; ++d) box[d * ng * 8 + c] = lo[d], box[(3 + d) * ng * 8 + c] = hi[d];
  }
  const double* lo[3] = {box, box + ng * 8, box + 2 * ng * 8};
  const double* hi[3] = {box + 3 * ng * 8, box + 4 * ng * 8, box + 5 * ng * 8};
  const __m512d zero = _mm512_setzero_pd(), inf = _mm512_set1_pd(kInf);
  double bd = kInf;
  std::size_t best = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const __m512d pv[3] = {_mm512_set1_pd(p[i].x), _mm512_set1_pd(p[i].y), _mm512_set1_pd(p[i].z)};
    double rm = bd;
    std::size_t rj = n;
    for (std::size_t g = 0; g < ng; ++g) {
      __m512d gap[3];
      for (int d = 0; d < 3; ++d) {
        const __m512d below = _mm512_sub_pd(_mm512_loadu_pd(lo[d] + g * 8), pv[d]);
        const __m512d above = _mm512_sub_pd(pv[d], _mm512_loadu_pd(hi[d] + g * 8));
        gap[d] = _mm512_max_pd(_mm512_max_pd(below, above), zero);
      }
      const __m512d lb = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(gap[0], gap[0]), _mm512_mul_pd(gap[1], gap[1])),
                                       _mm512_mul_pd(gap[2], gap[2]));
      const __mmask8 real = lanes(static_cast<int>(std::min<std::size_t>(nc - g * 8, 8)));  // not padding
      unsigned near = _mm512_mask_cmp_pd_mask(real, lb, _mm512_set1_pd(rm), _CMP_LE_OQ);
      while (near) {
        const std::size_t j = (g * 8 + static_cast<std::size_t>(__builtin_ctz(near))) * 8;
        near &= near - 1;
        const __mmask8 k = lanes(static_cast<int>(std::min<std::size_t>(n - j, 8)));
        const __m512d dx = _mm512_sub_pd(pv[0], _mm512_maskz_loadu_pd(k, qx + j));
        const __m512d dy = _mm512_sub_pd(pv[1], _mm512_maskz_loadu_pd(k, qy + j));
        const __m512d dz = _mm512_sub_pd(pv[2], _mm512_maskz_loadu_pd(k, qz + j));
        const __m512d d2 = _mm512_mask_blend_pd(
            k, inf, _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz)));
        const double cm = _mm512_reduce_min_pd(d2);
        if (cm < rm) {
          rm = cm;
          rj = j + static_cast<std::size_t>(__builtin_ctz(_mm512_cmp_pd_mask(d2, _mm512_set1_pd(cm), _CMP_EQ_OQ)));
        }
      }
    }
    if (rj < n) bd = rm, best = i * n + rj;
  }
  return best;
}
#endif

#if defined(__SSE2__)
constexpr Kernels kBaseline{area_baseline, span_baseline, max_abs_baseline, row_scan_sse2, closest_baseline};
#else
constexpr Kernels kBaseline{area_baseline, span_baseline, max_abs_baseline, row_scan_scalar, closest_baseline};
#endif
#if SDL_TILING_AVX2
constexpr Kernels kAvx2{area_avx2, span_avx2, max_abs_avx2, row_scan_avx2, closest_avx2};
constexpr Kernels kAvx512{area_avx512, span_avx512, max_abs_avx512, row_scan_avx512, closest_avx512};
#endif

TilingIsa best_isa() {
#if SDL_TILING_AVX2
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl"))
    return TilingIsa::Avx512;
  if (__builtin_cpu_supports("avx2")) return TilingIsa::Avx2;
#endif
  return TilingIsa::Baseline;
}

const TilingIsa cpu_isa = best_isa();

}  // namespace

const Kernels& kernels(TilingIsa wanted) {
  const TilingIsa isa = std::min(wanted, cpu_isa);
#if SDL_TILING_AVX2
  if (isa == TilingIsa::Avx512) return kAvx512;
  if (isa == TilingIsa::Avx2) return kAvx2;
#endif
  return kBaseline;
}

}  // namespace sdl::detail
