// Optimal tiling of two closed contours: a band of triangles, each with one
// edge on a contour and two spans to the other, found as a minimum-cost
// cycle on the toroidal graph (Keppel; Fuchs, Kedem & Uselton).
#pragma once
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "runtime/mesh.hpp"
#include "runtime/vec.hpp"

namespace sdl {

// Every metric is a sum of per-triangle costs, computed in the costing frame
// (see TilingOptions::normalize) and minimised.
enum class TilingMetric : std::uint8_t {
  Area,        // total 3D triangle area (default, as in the paper)
  SpanLength,  // total length of the m + n spans the tiling uses
  // Maximum enclosed volume: each triangle costs minus the signed volume of
  // the tetrahedron it makes with a reference point (the vertex centroid of
  // both contours in the costing frame), positive for an outward triangle
  // seen from a point inside. The band plus the two contour faces is closed,
  // so the choice of reference point shifts every tiling's cost by the same
  // amount: it changes Tiling::cost, never the tiling.
  Volume,
};

// Instruction sets the cost and search kernels may use (chosen at run time
// from what the CPU has). Every level gives bitwise the same results.
enum class TilingIsa : std::uint8_t { Baseline, Avx2, Avx512, Best };

enum class TilingSearch : std::uint8_t {
  // The global optimum over all tilings (Fuchs, Kedem & Uselton divide and
  // conquer over the starts along the smaller contour, with branch and bound,
  // see TilingOptions::bound): O(mn log min(m, n)) time in the worst case;
  // similar contours usually take 2-4 band sweeps after the arc-cost tables,
  // the first sweep fused with building them (~0.9 ms CPU for 400 x 400 on
  // one core of the dev machine with AVX-512, about half the tables' square
  // roots and half the later sweeps, which read the tables from L3). Memory
  // about 18 bytes per grid cell (tabulated arc costs and 1-byte
  // back-pointers), e.g. 2.9 MB for 400 x 400, kept per thread between calls
  // and freed when the thread ends.
  Exact,
  // One DP from the span joining the closest pair of points (in the costing
  // frame; the first such pair by P index, then Q index): O(mn) time, each
  // row's costs computed just before the sweep needs them (~0.5 ms for
  // 400 x 400, mostly the two square roots per cell). Memory about 1 byte
  // per cell (back-pointers), e.g. 0.16 MB for 400 x 400.
  FixedStart,
};

struct TilingOptions {
  TilingMetric metric = TilingMetric::Area;
  TilingSearch search = TilingSearch::Exact;
  // Normalise both contours for translation and scale (not rotation) before
  // costing, as the paper does. Triangles always use the original points.
  // The costing frame is then: each contour translated so its vertex
  // centroid c is at the origin and divided by its mean radius (mean distance
  // of its points to c; 1 when that is 0), and Q lifted by h * axis, where
  // axis is the unit sum of both contours' vector areas (Newell; falling back
  // to c_Q - c_P, then +z) and h = dot(c_Q - c_P, axis) / mean of the two radii.
  // So the lateral offset and the sizes drop out, the stack spacing relative
  // to size stays. Without it the costing frame is the input itself.
  bool normalize = true;
  // Exact only: branch and bound over the ranges of starts (see tiling.cpp).
  // The same optimum either way (up to ties within rounding); off only to
  // test that, or to measure it.
  bool bound = true;
  // The highest kernel level to use (capped by the CPU): for tests only.
  TilingIsa isa = TilingIsa::Best;
};

// Local triangle indices: 0..m-1 are points of P, m..m+n-1 points of Q.
struct Tiling {
  std::vector<Triangle> triangles;  // m + n triangles
  double cost = 0;                  // in the metric (normalised coordinates)
};

// P and Q are closed rings with the same orientation (counter-clockwise seen
// from the side Q lies on, i.e. P below, Q above). The triangles then face
// outward: counter-clockwise seen from outside the tube.
//
// Each triangle has one contour edge: (P_i, P_i+1, Q_j) or (P_i, Q_j+1, Q_j);
// every edge of P and of Q is used exactly once, and the triangles come in
// order around the band, starting with the one on edge P_0 P_1. Coordinates must be finite. Degenerate sizes: when
// m or n is 0 the tiling is empty (cost 0); when m (or n) is 1 the band is a
// fan of n (or m) triangles around the single point (the degenerate triangle
// over the one-point "edge" is left out; its cost, 0 for Area and Volume,
// stays in Tiling::cost); m or n == 2 gives m + n triangles as usual.
// Deterministic: same input, same output. Thread-safe (no shared state).
Tiling tile_contours(std::span<const Vec3> P, std::span<const Vec3> Q,
                     const TilingOptions& options = {});

std::string_view metric_name(TilingMetric);
std::string_view search_name(TilingSearch);

}  // namespace sdl
