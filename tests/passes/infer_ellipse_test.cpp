// runtime/geometry/ellipse.hpp: the principal-axis fit recovers exact ellipses (centre,
// diameters A and B, angle θ) and tells elliptical contours from complex ones.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "runtime/geometry/ellipse.hpp"
#include "runtime/geometry/overlap.hpp"

using namespace sdl;

namespace {

std::vector<Vec2> ellipse(Vec2 c, double a, double b, double th, int n) {
  std::vector<Vec2> r;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n;
    const double x = a * std::cos(t), y = b * std::sin(t);
    r.push_back({c.x + std::cos(th) * x - std::sin(th) * y, c.y + std::sin(th) * x + std::cos(th) * y});
  }
  return r;
}

double angle_gap(double a, double b) {
  double d = std::fmod(std::abs(a - b), std::numbers::pi);
  return std::min(d, std::numbers::pi - d);
}

}  // namespace

TEST_CASE("the fit recovers an exact ellipse", "[ellipse]") {
  struct Case {
    Vec2 c;
    double a, b, th;
  };
  for (const auto& k : {Case{{0, 0}, 3, 1, 0.3}, Case{{12.5, -4}, 2, 1.5, 2.0}, Case{{1e5, 2e5}, 40, 10, 1.1},
                        Case{{-3, 7}, 0.02, 0.01, 0.0}}) {
    // Many points: the polygon's moments are the ellipse's to ~1e-5.
    const auto fit = fit_ellipse(ellipse(k.c, k.a, k.b, k.th, 720));
    CHECK(fit.centre.x == Approx(k.c.x).margin(1e-6 * k.a));
    CHECK(fit.centre.y == Approx(k.c.y).margin(1e-6 * k.a));
    CHECK(fit.major == Approx(2 * k.a).epsilon(1e-4));
    CHECK(fit.minor == Approx(2 * k.b).epsilon(1e-4));
    CHECK(angle_gap(fit.angle, k.th) < 1e-6);
    CHECK(fit.angle >= 0);
    CHECK(fit.angle < std::numbers::pi);
    CHECK(fit.ellipticity > 0.99);
    CHECK(fit.elliptical());
  }
}

TEST_CASE("orientation and starting point do not change the fit", "[ellipse]") {
  auto r = ellipse({2, 3}, 4, 2, 0.7, 64);
  const auto a = fit_ellipse(r);
  std::reverse(r.begin(), r.end());
  std::rotate(r.begin(), r.begin() + 17, r.end());
  const auto b = fit_ellipse(r);
  CHECK(a.major == Approx(b.major));
  CHECK(a.minor == Approx(b.minor));
  CHECK(angle_gap(a.angle, b.angle) < 1e-9);
  CHECK(a.area == Approx(b.area));
}

TEST_CASE("complex contours are not elliptical", "[ellipse]") {
  // An L, a peanut of two discs joined by a neck, a five-pointed star.
  const std::vector<Vec2> ell{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}};
  std::vector<Vec2> peanut, star;
  for (int i = 0; i < 80; ++i) {
    const double t = 2 * std::numbers::pi * i / 80;
    const double r = 1 + 0.8 * std::cos(2 * t);  // a waist across the y axis
    peanut.push_back({r * std::cos(t), 0.6 * r * std::sin(t)});
    const double s = i % 16 < 8 ? 1.0 : 0.4;
    star.push_back({s * std::cos(t), s * std::sin(t)});
  }
  for (const std::vector<Vec2>* ring : {&ell, static_cast<const std::vector<Vec2>*>(&peanut), static_cast<const std::vector<Vec2>*>(&star)}) {
    const auto fit = fit_ellipse(*ring);
    INFO("ellipticity " << fit.ellipticity);
    CHECK_FALSE(fit.elliptical());
    CHECK(fit.area > 0);
  }
  // A square is close to its ellipse: elliptical, but less than an ellipse.
  const std::vector<Vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const auto sq = fit_ellipse(square);
  CHECK(sq.major == Approx(sq.minor));
  CHECK(sq.ellipticity < 0.95);
  CHECK(sq.centre.x == Approx(0.5));
}

TEST_CASE("intersection areas of polygons", "[overlap]") {
  const std::vector<Vec2> a{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const std::vector<Vec2> b{{1, 1}, {3, 1}, {3, 3}, {1, 3}};
  const std::vector<Vec2> far{{10, 10}, {11, 10}, {11, 11}};
  CHECK(intersection_area(a, b) == Approx(1));
  std::vector<Vec2> rb(b.rbegin(), b.rend());  // either orientation
  CHECK(intersection_area(a, rb) == Approx(1));
  CHECK(intersection_area(a, far) == 0);
  CHECK(intersection_area(a, a) == Approx(4));
  // Far from the origin, as DICOM coordinates are.
  std::vector<Vec2> a2, b2;
  for (auto p : a) a2.push_back({p.x + 1e6, p.y - 1e6});
  for (auto p : b) b2.push_back({p.x + 1e6, p.y - 1e6});
  CHECK(intersection_area(a2, b2) == Approx(1).epsilon(1e-6));
  const auto halves = clip_left(a, {1, 0}, {0, 1});  // keeps x < 1
  REQUIRE(halves.size() == 1);
  double area = 0;
  for (std::size_t i = 0; i < halves[0].size(); ++i)
    area += cross(halves[0][i], halves[0][(i + 1) % halves[0].size()]) / 2;
  CHECK(area == Approx(2));
}
