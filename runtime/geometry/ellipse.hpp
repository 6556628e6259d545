// The principal-axis ellipse of a polygon: the ellipse with the polygon's
// area centroid and second area moments (Meyers, Skinner & Sloan §2.1; Soroka).
// Diameters follow the paper: A the major, B the minor, both full lengths.
#pragma once
#include <cstddef>
#include <span>
#include <vector>

#include "runtime/geometry/vec.hpp"

namespace sdl {

// Contours whose fitted ellipse covers them at least this well
// (intersection over union) are elliptical; the others are complex.
// A square scores 0.91, two touching discs about 0.7.
inline constexpr double kEllipticalFit = 0.9;

struct EllipseFit {
  Vec2 centre;
  double major = 0;  // A: major diameter
  double minor = 0;  // B: minor diameter
  double angle = 0;  // θ: direction of the major axis, radians in [0, π)
  double area = 0;   // the polygon's area (unsigned)
  // Intersection over union of the polygon and the fitted ellipse: 1 for an
  // exact ellipse, lower the less elliptical the contour is.
  double ellipticity = 0;
  bool elliptical() const { return ellipticity >= kEllipticalFit; }
  double size() const { return 0.5 * (major + minor); }  // mean diameter
};

// O(n log n) (the ellipticity overlay), O(n) without it (ellipticity left
// 0); degenerate rings give zero diameters.
EllipseFit fit_ellipse(std::span<const Vec2> ring, bool with_ellipticity = true);

// The fitted ellipse as a counter-clockwise polygon of n points.
std::vector<Vec2> ellipse_ring(const EllipseFit& e, std::size_t n = 64);

}  // namespace sdl
