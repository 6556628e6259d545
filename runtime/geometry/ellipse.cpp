#include "runtime/geometry/ellipse.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "runtime/geometry/overlap.hpp"

namespace sdl {

EllipseFit fit_ellipse(std::span<const Vec2> ring, bool with_ellipticity) {
  EllipseFit e;
  const std::size_t n = ring.size();
  if (n < 3) return e;
  // Green's theorem moments relative to the first point, against cancellation.
  const Vec2 o = ring[0];
  double a2 = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = ring[i] - o, q = ring[(i + 1) % n] - o;
    const double c = p.x * q.y - q.x * p.y;
    a2 += c;
    sx += (p.x + q.x) * c;
    sy += (p.y + q.y) * c;
    sxx += (p.x * p.x + p.x * q.x + q.x * q.x) * c;
    syy += (p.y * p.y + p.y * q.y + q.y * q.y) * c;
    sxy += (p.x * q.y + 2 * p.x * p.y + 2 * q.x * q.y + q.x * p.y) * c;
  }
  const double area = 0.5 * a2;
  if (area == 0) return e;
  const double cx = sx / (3 * a2), cy = sy / (3 * a2);
  // Central second moments per unit area (the covariance of the region).
  const double cxx = sxx / (12 * area) - cx * cx;
  const double cyy = syy / (12 * area) - cy * cy;
  const double cxy = sxy / (24 * area) - cx * cy;
  const double mean = 0.5 * (cxx + cyy);
  const double diff = std::hypot(0.5 * (cxx - cyy), cxy);
  const double l1 = std::max(mean + diff, 0.0), l2 = std::max(mean - diff, 0.0);
  // A solid ellipse with semi-axes a, b has covariance eigenvalues a²/4, b²/4.
  e.centre = {cx + o.x, cy + o.y};
  e.major = 4 * std::sqrt(l1);
  e.minor = 4 * std::sqrt(l2);
  double th = 0.5 * std::atan2(2 * cxy, cxx - cyy);
  if (th < 0) th += std::numbers::pi;
  if (th >= std::numbers::pi) th -= std::numbers::pi;
  e.angle = th;
  e.area = std::abs(area);
  const double ellipse_area = std::numbers::pi * e.major * e.minor / 4;
  if (with_ellipticity && ellipse_area > 0) {
    const auto er = ellipse_ring(e, 96);
    const double inter = intersection_area(ring, er);
    const double uni = e.area + ellipse_area - inter;
    e.ellipticity = uni > 0 ? std::clamp(inter / uni, 0.0, 1.0) : 0;
  }
  return e;
}

std::vector<Vec2> ellipse_ring(const EllipseFit& e, std::size_t n) {
  std::vector<Vec2> r;
  r.reserve(n);
  const double c = std::cos(e.angle), s = std::sin(e.angle);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    const double x = 0.5 * e.major * std::cos(t), y = 0.5 * e.minor * std::sin(t);
    r.push_back({e.centre.x + c * x - s * y, e.centre.y + s * x + c * y});
  }
  return r;
}

}  // namespace sdl
