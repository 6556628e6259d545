// Optimal tiling of two closed contours: a band of triangles, each with one
// edge on a contour and two spans to the other, found as a minimum-cost
// cycle on the toroidal graph (Keppel; Fuchs, Kedem & Uselton).
#pragma once
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "runtime/mesh/mesh.hpp"
#include "runtime/geometry/vec.hpp"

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
  // The global optimum over all tilings. Area (TilingPlan::Pruned): the
  // FixedStart tiling, then a lower bound on every cycle from any other start
  // (the relaxation of Fuchs, Kedem & Uselton's divide and conquer, between
  // the first path and its copy one turn on, with the seam row's costs as
  // potential), pruned like FixedStart's DP; a cycle cheaper by more than
  // rounding (about 1e-9 relative) is taken when the relaxed optimum is one,
  // otherwise the tabulated search decides; sections very unlike in shape
  // (see Tiling::tabulated) go to it at once. Similar contours: about 3x
  // FixedStart's vertices (~0.2 ms for 400 x 400 on one core of the dev
  // machine). Other metrics, or TilingPlan::Tables: Fuchs-Kedem-Uselton with
  // branch and bound (TilingOptions::bound) over tabulated arc costs,
  // O(mn log min(m, n)) in the worst case, similar contours 2-4 band sweeps
  // (~0.9 ms for 400 x 400), about 18 bytes per grid cell (2.9 MB at
  // 400 x 400) kept per thread.
  Exact,
  // One DP from the span joining the closest pair of points (in the costing
  // frame; the first such pair by P index, then Q index). Area
  // (TilingPlan::Pruned): only the grid vertices that lower bounds on the
  // arcs still to take cannot rule out, against the cost of a path that keeps
  // both contours' arc length in step; similar contours visit ~6% of the
  // grid (~0.1 ms for 400 x 400). O(mn) time in the worst case; memory about
  // 1 byte per visited vertex. Other metrics or TilingPlan::Tables: every
  // vertex, costs computed a row at a time (~0.5 ms for 400 x 400).
  FixedStart,
};

// How the Area metric's searches run; the other metrics, and contours that
// are not apart along the stacking axis (no lower bounds), always use Tables.
enum class TilingPlan : std::uint8_t {
  // Plain DP (each vertex the cheaper of its two arcs, ties to the arc from
  // the other contour's side) over the vertices that can still lie on a
  // path within the bound; each arc costed only there.
  Pruned,
  // The same DP over every vertex: bitwise the same tiling as Pruned. For
  // tests, and to measure what pruning saves.
  Full,
  // Tabulated prefix-sum searches: the optimum up to rounding ties, which
  // they may break differently from the plain DP.
  Tables,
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
  // Exact over tables only: branch and bound over the ranges of starts (see tiling.cpp).
  // The same optimum either way (up to ties within rounding); off only to
  // test that, or to measure it.
  bool bound = true;
  TilingPlan plan = TilingPlan::Pruned;
  // The highest kernel level to use (capped by the CPU): for tests only.
  TilingIsa isa = TilingIsa::Best;
};

// Local triangle indices: 0..m-1 are points of P, m..m+n-1 points of Q.
struct Tiling {
  std::vector<Triangle> triangles;  // m + n triangles
  double cost = 0;                  // in the metric (normalised coordinates)
  // Found by the tabulated search: TilingPlan::Tables, the other metrics,
  // contours not apart along the axis, an Exact whose relaxed bound did not
  // settle it, or an Exact on large sections so unlike in shape that the
  // gap's bounds could not prune (the in-step path costs over 4x their sum).
  bool tabulated = false;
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
