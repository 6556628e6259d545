// The tiling search's inner loops, each in one version per instruction set
// (baseline, AVX2, AVX-512) giving bitwise the same results: a row's arc
// costs under each metric, the DP's row scan, the closest pair of points.
// A search picks its set once, as a table of function pointers.
#pragma once
#include <cstddef>
#include <cstdint>

#include "runtime/geometry/vec.hpp"
#include "runtime/tiling/tiling.hpp"

namespace sdl::detail {

using RowScan = double (*)(double*, const double*, const double*, std::uint8_t*, int, double);

struct Kernels {
  void (*area)(const double* b, int M, int t0, int n, Vec3 y, Vec3 f, Vec3 g, double* c, double* rc);
  void (*span)(const double* b, int M, Vec3 y, double* d);
  double (*max_abs)(const double*, int);
  RowScan row_scan;
  std::size_t (*closest)(const Vec3* p, std::size_t m, const double* q, std::size_t n);
};

// The kernels for `wanted`, or the best below it that this CPU has.
const Kernels& kernels(TilingIsa wanted);

// S[0] = 0, S[i + 1] = c[0] + ... + c[i]: four interleaved running sums, so
// the adds do not wait on each other.
void prefix_sum(const double* c, double* S, int n);

}  // namespace sdl::detail
