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

enum class TilingMetric : std::uint8_t {
  Area,        // minimum total triangle area (default, as in the paper)
  SpanLength,  // minimum total length of the spans
  Volume,      // maximum enclosed volume
};

enum class TilingSearch : std::uint8_t {
  Exact,       // the global optimum over all tilings, O(mn log m)
  FixedStart,  // one DP from the best starting span (closest pair), O(mn)
};

struct TilingOptions {
  TilingMetric metric = TilingMetric::Area;
  TilingSearch search = TilingSearch::Exact;
  // Normalise both contours for translation and scale (not rotation) before
  // costing, as the paper does. Triangles always use the original points.
  bool normalize = true;
};

// Local triangle indices: 0..m-1 are points of P, m..m+n-1 points of Q.
struct Tiling {
  std::vector<Triangle> triangles;  // m + n triangles
  double cost = 0;                  // in the metric (normalised coordinates)
};

// P and Q are closed rings with the same orientation (counter-clockwise seen
// from the side Q lies on, i.e. P below, Q above). The triangles then face
// outward: counter-clockwise seen from outside the tube.
Tiling tile_contours(std::span<const Vec3> P, std::span<const Vec3> Q,
                     const TilingOptions& options = {});

std::string_view metric_name(TilingMetric);
std::string_view search_name(TilingSearch);

}  // namespace sdl
